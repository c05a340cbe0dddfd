//! `ftc robot`: the built-in arms, and any model (built-in or file) printed as a DH table
//! (TOML), URDF or MJCF.

use clap::Subcommand;
use ftc_core::run::RobotSource;
use ftc_core::scenario::{engine_name, ROBOTS};
use ftc_run::robot_text;

use crate::args::{per_joint, ShowArgs};
use crate::failure::Failure;

#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    action: Action,
}

#[derive(Subcommand)]
enum Action {
    /// Built-in robot names and joint counts.
    List,
    /// Print a model as a DH table (TOML, built-ins and DH files), or with --urdf / --mjcf as
    /// URDF / MJCF. The model is a built-in NAME or a file (--urdf-file, --dh, --mjcf-file),
    /// optionally with --lock; e.g. `ftc robot show panda --mjcf --integrator rk4`,
    /// `ftc robot show --urdf-file arm.urdf --lock 6=0 --mjcf`.
    Show(ShowArgs),
}

pub fn run(a: Args) -> Result<(), Failure> {
    match a.action {
        Action::List => {
            println!("{:<20} 3 joints  explicit closed form of Armstrong, Khatib & Burdick (the paper's model)", "puma560-akb");
            for name in &ROBOTS[1..] {
                let m = engine_name(name).and_then(ftc_dynamics::builtin).ok_or_else(|| Failure::io(format!("built-in {name} missing")))?;
                println!("{name:<20} {} joints  rigid-body engine (`ftc robot show {name}`)", m.dof());
            }
            Ok(())
        }
        Action::Show(a) => show(a).map_err(Failure::input),
    }
}

/// The model on stdout as a DH table, URDF or MJCF.
fn show(a: ShowArgs) -> Result<(), ftc_run::Error> {
    if !a.urdf && !a.mjcf {
        print!("{}", robot_text::dh_table_text(a.name.as_deref(), a.dh.as_deref(), a.load.lock.is_some())?);
        return Ok(());
    }
    let src = a.load.source(RobotSource { builtin: a.name.clone(), dh: a.dh.clone(), urdf: a.urdf_file.clone(), mjcf: a.mjcf_file.clone(), tip: a.tip.clone(), branches: a.branches.unwrap_or_default(), strict: false });
    let (model, notes) = robot_text::rigid_body_model(&src, a.load.locks())?;
    a.load.print_notes(&notes);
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
    print!("{}", ftc_dynamics::to_mjcf(&model, &opts)?);
    Ok(())
}
