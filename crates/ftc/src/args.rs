//! Arguments several commands share: which robot (a built-in or a DH, URDF or MJCF file), the
//! loading flags (`--lock`, `--strict`, `--verbose`), and value lists.

use std::path::PathBuf;

use ftc_core::robot::Robot;
use ftc_core::run::RobotSource;
use ftc_core::scenario::ROBOTS;
use ftc_dynamics::Branches;

use crate::failure::Failure;

/// Joints to lock, `[(joint 1-based, angle rad)]` (a newtype so clap takes it as one value).
#[derive(Clone, Debug, PartialEq)]
pub struct Locks(pub Vec<(usize, f64)>);

/// `--lock 4=0,5=0,6=0` (1-based joint = angle in rad).
pub fn parse_locks(s: &str) -> Result<Locks, String> {
    s.split(',')
        .filter(|p| !p.trim().is_empty())
        .map(|p| {
            let (j, v) = p.split_once('=').ok_or_else(|| format!("--lock '{p}': expected JOINT=ANGLE, e.g. 4=0"))?;
            let j: usize = j.trim().parse().map_err(|_| format!("--lock '{p}': joint must be a number >= 1"))?;
            let v: f64 = v.trim().parse().map_err(|_| format!("--lock '{p}': angle must be a number (rad)"))?;
            if j == 0 || !v.is_finite() {
                return Err(format!("--lock '{p}': joint numbers start at 1 and the angle must be finite"));
            }
            Ok((j, v))
        })
        .collect::<Result<Vec<_>, _>>()
        .map(Locks)
}

/// How files are read: shared by every command that loads a robot.
#[derive(clap::Args)]
pub struct LoadFlags {
    /// Lock joints (1-based) at angles, e.g. 4=0,5=0,6=0.
    #[arg(long, value_parser = parse_locks)]
    pub lock: Option<Locks>,
    /// Physical inertia checks: refuse point masses, rods, plates and massless links with inertia
    /// (by default they load, as in Pinocchio).
    #[arg(long)]
    pub strict: bool,
    /// Print the loader's notes (degenerate links, ignored meshes and extension elements) to stderr.
    #[arg(long)]
    pub verbose: bool,
}

impl LoadFlags {
    /// The locks given, 1-based.
    pub fn locks(&self) -> &[(usize, f64)] {
        self.lock.as_ref().map_or(&[][..], |l| &l.0[..])
    }

    /// The source with `--strict` applied.
    pub fn source(&self, src: RobotSource) -> RobotSource {
        RobotSource { strict: self.strict, ..src }
    }

    /// The loader's notes to stderr, with `--verbose`.
    pub fn print_notes(&self, notes: &[String]) {
        if self.verbose {
            for n in notes {
                eprintln!("note: {n}");
            }
        }
    }

    /// The source's robot with these flags; notes to stderr with `--verbose`.
    pub fn resolve(&self, src: RobotSource) -> Result<Robot, Failure> {
        let (robot, notes) = self.source(src).resolve(self.locks()).map_err(Failure::input)?;
        self.print_notes(&notes);
        Ok(robot)
    }
}

/// Which model: a built-in name, or a DH / URDF / MJCF file; optionally with joints locked.
#[derive(clap::Args)]
pub struct RobotArgs {
    #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(ROBOTS), required_unless_present_any = ["urdf", "dh", "mjcf"])]
    robot: Option<String>,
    /// URDF file of a serial chain.
    #[arg(long, conflicts_with_all = ["robot", "dh", "mjcf"])]
    urdf: Option<PathBuf>,
    /// Link (URDF) or body (MJCF) ending the chain (default: follow the only branch with joints).
    #[arg(long, conflicts_with_all = ["robot", "dh"])]
    pub tip: Option<String>,
    /// Branches with joints beyond the tip or off the chain: lock (a rigid payload) or drop.
    #[arg(long, requires = "tip", value_parser = parse_branches)]
    pub branches: Option<Branches>,
    /// DH table (TOML, Robotics Toolbox conventions).
    #[arg(long, conflicts_with_all = ["robot", "urdf", "mjcf"])]
    pub dh: Option<PathBuf>,
    /// MJCF (MuJoCo XML) file of a serial arm (includes and default classes resolved).
    #[arg(long, conflicts_with_all = ["robot", "urdf", "dh"])]
    mjcf: Option<PathBuf>,
    #[command(flatten)]
    pub load: LoadFlags,
}

impl RobotArgs {
    /// The robot these arguments name.
    pub fn resolve(&self) -> Result<Robot, Failure> {
        self.load.resolve(RobotSource { builtin: self.robot.clone(), dh: self.dh.clone(), urdf: self.urdf.clone(), mjcf: self.mjcf.clone(), tip: self.tip.clone(), branches: self.branches.unwrap_or_default(), strict: false })
    }
}

/// `ftc robot show`'s arguments.
#[derive(clap::Args)]
pub struct ShowArgs {
    /// Built-in robot.
    #[arg(value_parser = clap::builder::PossibleValuesParser::new(&ROBOTS[1..]), required_unless_present_any = ["urdf_file", "dh", "mjcf_file"], conflicts_with_all = ["urdf_file", "dh", "mjcf_file"])]
    pub name: Option<String>,
    /// Read the model from a URDF file.
    #[arg(long, conflicts_with_all = ["dh", "mjcf_file"])]
    pub urdf_file: Option<PathBuf>,
    /// Link (URDF) or body (MJCF) ending the chain.
    #[arg(long, conflicts_with_all = ["name", "dh"])]
    pub tip: Option<String>,
    /// Branches with joints beyond the tip or off the chain: lock (a rigid payload) or drop.
    #[arg(long, requires = "tip", value_parser = parse_branches)]
    pub branches: Option<Branches>,
    /// Read the model from a DH table (TOML).
    #[arg(long, conflicts_with_all = ["urdf_file", "mjcf_file"])]
    pub dh: Option<PathBuf>,
    /// Read the model from an MJCF file.
    #[arg(long, conflicts_with_all = ["urdf_file", "dh"])]
    pub mjcf_file: Option<PathBuf>,
    #[command(flatten)]
    pub load: LoadFlags,
    /// Print URDF.
    #[arg(long, conflicts_with = "mjcf")]
    pub urdf: bool,
    /// Print MJCF (MuJoCo XML): bodies, inertials, joints with range and armature, a motor per joint.
    #[arg(long)]
    pub mjcf: bool,
    /// MJCF integrator: Euler (MuJoCo's default), RK4, implicit, implicitfast.
    #[arg(long, requires = "mjcf", value_parser = parse_integrator)]
    pub integrator: Option<ftc_dynamics::Integrator>,
    /// MJCF time step, s (default: MuJoCo's 0.002).
    #[arg(long, requires = "mjcf")]
    pub timestep: Option<f64>,
    /// MJCF joint damping: one value for every joint or one per joint (comma-separated).
    #[arg(long, requires = "mjcf", value_parser = parse_values)]
    pub damping: Option<Values>,
    /// MJCF joint frictionloss, like --damping.
    #[arg(long, requires = "mjcf", value_parser = parse_values)]
    pub frictionloss: Option<Values>,
    /// Torque (force) limits: the motors' ctrlrange is [-limit, limit]; like --damping.
    #[arg(long, requires = "mjcf", value_parser = parse_values)]
    pub torque_limits: Option<Values>,
}

/// Comma-separated numbers (a newtype so clap takes the list as one value).
#[derive(Clone, Debug)]
pub struct Values(Vec<f64>);

fn parse_values(s: &str) -> Result<Values, String> {
    s.split(',').map(|v| v.trim().parse::<f64>().map_err(|_| format!("'{v}' is not a number; give one value or one per joint, comma-separated"))).collect::<Result<_, _>>().map(Values)
}

fn parse_branches(s: &str) -> Result<Branches, String> {
    s.parse()
}

fn parse_integrator(s: &str) -> Result<ftc_dynamics::Integrator, String> {
    ftc_dynamics::Integrator::parse(s).ok_or_else(|| format!("'{s}': one of {}", ftc_dynamics::Integrator::NAMES.join(", ")))
}

/// One value for all `n` joints, or one per joint as given.
pub fn per_joint(v: &Option<Values>, n: usize) -> Option<Vec<f64>> {
    v.as_ref().map(|v| if v.0.len() == 1 { vec![v.0[0]; n] } else { v.0.clone() })
}
