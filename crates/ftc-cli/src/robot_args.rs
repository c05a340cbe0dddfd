//! The robot-loading flags every command shares (`--lock`, `--strict`, `--verbose`) and
//! `ftc robot show`, which prints any model (built-in or file) as DH TOML, URDF or MJCF.

use std::path::PathBuf;

use ftc_core::scenario::ROBOTS;

use crate::robots;

/// How files are read: shared by every command that loads a robot.
#[derive(clap::Args)]
pub struct LoadFlags {
    /// Lock joints (1-based) at angles, e.g. 4=0,5=0,6=0.
    #[arg(long, value_parser = robots::parse_locks)]
    pub lock: Option<robots::Locks>,
    /// Physical inertia checks: refuse point masses, rods, plates and massless links with inertia
    /// (by default they load, as in Pinocchio).
    #[arg(long)]
    pub strict: bool,
    /// Print the loader's notes (degenerate links, ignored meshes and extension elements) to stderr.
    #[arg(long)]
    pub verbose: bool,
}

impl LoadFlags {
    /// The source's robot with these flags; notes to stderr with `--verbose`.
    pub fn resolve(&self, src: robots::Source) -> Result<robots::Robot, String> {
        let src = robots::Source { strict: self.strict, ..src };
        let (robot, notes) = robots::resolve(&src, self.lock.as_ref().map_or(&[][..], |l| &l.0[..]))?;
        if self.verbose {
            for n in &notes {
                eprintln!("note: {n}");
            }
        }
        Ok(robot)
    }
}

#[derive(clap::Args)]
pub struct ShowArgs {
    /// Built-in robot.
    #[arg(value_parser = clap::builder::PossibleValuesParser::new(&ROBOTS[1..]), required_unless_present_any = ["urdf_file", "dh", "mjcf_file"], conflicts_with_all = ["urdf_file", "dh", "mjcf_file"])]
    name: Option<String>,
    /// Read the model from a URDF file.
    #[arg(long, conflicts_with_all = ["dh", "mjcf_file"])]
    urdf_file: Option<PathBuf>,
    /// Link ending the URDF chain.
    #[arg(long, requires = "urdf_file")]
    tip: Option<String>,
    /// Read the model from a DH table (TOML).
    #[arg(long, conflicts_with_all = ["urdf_file", "mjcf_file"])]
    dh: Option<PathBuf>,
    /// Read the model from an MJCF file.
    #[arg(long, conflicts_with_all = ["urdf_file", "dh"])]
    mjcf_file: Option<PathBuf>,
    #[command(flatten)]
    load: LoadFlags,
    /// Print URDF.
    #[arg(long, conflicts_with = "mjcf")]
    urdf: bool,
    /// Print MJCF (MuJoCo XML): bodies, inertials, joints with range and armature, a motor per joint.
    #[arg(long)]
    mjcf: bool,
    /// MJCF integrator: Euler (MuJoCo's default), RK4, implicit, implicitfast.
    #[arg(long, requires = "mjcf", value_parser = parse_integrator)]
    integrator: Option<ftc_dynamics::Integrator>,
    /// MJCF time step, s (default: MuJoCo's 0.002).
    #[arg(long, requires = "mjcf")]
    timestep: Option<f64>,
    /// MJCF joint damping: one value for every joint or one per joint (comma-separated).
    #[arg(long, requires = "mjcf", value_parser = parse_values)]
    damping: Option<Values>,
    /// MJCF joint frictionloss, like --damping.
    #[arg(long, requires = "mjcf", value_parser = parse_values)]
    frictionloss: Option<Values>,
    /// Torque (force) limits: the motors' ctrlrange is [-limit, limit]; like --damping.
    #[arg(long, requires = "mjcf", value_parser = parse_values)]
    torque_limits: Option<Values>,
}

/// Comma-separated numbers (a newtype so clap takes the list as one value).
#[derive(Clone, Debug)]
struct Values(Vec<f64>);

fn parse_values(s: &str) -> Result<Values, String> {
    s.split(',').map(|v| v.trim().parse::<f64>().map_err(|_| format!("'{v}' is not a number; give one value or one per joint, comma-separated"))).collect::<Result<_, _>>().map(Values)
}

fn parse_integrator(s: &str) -> Result<ftc_dynamics::Integrator, String> {
    ftc_dynamics::Integrator::parse(s).ok_or_else(|| format!("'{s}': one of {}", ftc_dynamics::Integrator::NAMES.join(", ")))
}

/// One value for all `n` joints, or one per joint as given.
fn per_joint(v: &Option<Values>, n: usize) -> Option<Vec<f64>> {
    v.as_ref().map(|v| if v.0.len() == 1 { vec![v.0[0]; n] } else { v.0.clone() })
}

/// `ftc robot show`: the model as a DH table (TOML), URDF or MJCF on stdout.
pub fn show(a: ShowArgs) -> Result<(), String> {
    let plain = a.name.is_some() && a.load.lock.is_none();
    if !a.urdf && !a.mjcf {
        // A DH table exists only for built-ins and DH files, without locks.
        let table = match (&a.name, &a.dh) {
            (Some(name), _) if plain => ftc_core::scenario::engine_name(name).and_then(ftc_dynamics::builtin_table),
            (None, Some(f)) if a.load.lock.is_none() => Some(toml::from_str(&crate::scenario_file::read_text(f, "DH table")?).map_err(|e| format!("{}: {e}", f.display()))?),
            _ => None,
        };
        let t: ftc_dynamics::DhTable = table.ok_or_else(|| "this model has no DH table (a URDF or MJCF file, or joints locked): add --urdf or --mjcf".to_string())?;
        print!("{}", toml::to_string(&t).map_err(|e| e.to_string())?);
        return Ok(());
    }
    let src = robots::Source { builtin: a.name.as_deref(), dh: a.dh.as_deref(), urdf: a.urdf_file.as_deref(), mjcf: a.mjcf_file.as_deref(), tip: a.tip.as_deref(), strict: false };
    let model = match a.load.resolve(src)? {
        robots::Robot::Engine(m) => m,
        robots::Robot::Akb => return Err("the closed-form puma560-akb is no rigid-body model; show puma560-akb-links".into()),
    };
    if a.urdf {
        print!("{}", ftc_dynamics::to_urdf(&model));
        return Ok(());
    }
    let n = model.dof();
    let opts = ftc_dynamics::MjcfOptions {
        integrator: a.integrator.unwrap_or_default(),
        timestep: a.timestep,
        damping: per_joint(&a.damping, n),
        frictionloss: per_joint(&a.frictionloss, n),
        torque_limits: per_joint(&a.torque_limits, n),
    };
    print!("{}", ftc_dynamics::to_mjcf(&model, &opts).map_err(|e| e.to_string())?);
    Ok(())
}

