//! `ftc run`: one run of a scenario file or a built-in scenario, with the command line's
//! choices on top of its `[run]`.

use std::path::{Path, PathBuf};

use ftc_core::scenario::{RobotSpec, CONTROLLERS, OBSERVERS, ROBOTS, SCENARIOS};
use ftc_run::jobs::{self, Job};
use ftc_run::scenario_file::load_scenario;

use crate::args::{parse_locks, Locks};
use crate::failure::Failure;

#[derive(clap::Args)]
pub struct Args {
    /// Scenario file (TOML); see `ftc scenario show paper-fault` for the format.
    file: Option<PathBuf>,
    /// Built-in scenario instead of a file.
    #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(SCENARIOS), conflicts_with = "file")]
    scenario: Option<String>,
    #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(CONTROLLERS))]
    controller: Option<String>,
    /// Observer whose compensation drives the controller (gfxtsmc, smc, stsmc, asmc; default fxtsosmo for gfxtsmc).
    #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(OBSERVERS))]
    observer: Option<String>,
    /// Observer that only watches (repeatable; replaces the scenario's monitors).
    #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(OBSERVERS))]
    monitor: Vec<String>,
    /// Run on another built-in robot (e.g. puma560 with --lock 4=0,5=0,6=0).
    #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(ROBOTS))]
    robot: Option<String>,
    /// Lock joints (1-based) at angles, e.g. 4=0,5=0,6=0; replaces the scenario's locks.
    #[arg(long, value_parser = parse_locks)]
    lock: Option<Locks>,
    #[arg(long)]
    out: PathBuf,
    #[arg(long)]
    no_figures: bool,
}

pub fn run(a: Args) -> Result<(), Failure> {
    let job = job(&a)?;
    super::paper::run_and_report(vec![job], &a.out, !a.no_figures)
}

/// The run asked for: the scenario (file or built-in) and its `[run]` table, with the command
/// line's choices on top.
fn job(a: &Args) -> Result<Job, Failure> {
    let file = a.file.as_deref();
    let mut scenario = match (file, a.scenario.as_deref()) {
        (Some(f), _) => load_scenario(f).map_err(Failure::input)?,
        (None, Some(name)) => jobs::builtin_scenario(name).map_err(Failure::input)?,
        (None, None) => return Err(Failure::input("give a scenario file or --scenario NAME (built-ins: ".to_string() + &SCENARIOS.join(", ") + ")")),
    };
    if let Some(r) = &a.robot {
        scenario.robot = RobotSpec { builtin: Some(r.clone()), dh: None, urdf: None, mjcf: None, tip_link: None, branches: None, lock: vec![] };
    }
    if let Some(l) = &a.lock {
        scenario.robot.lock = l.0.clone();
    }
    let spec = jobs::run_spec(&scenario, a.controller.clone(), a.observer.clone(), a.monitor.clone());
    let base_dir = file.and_then(Path::parent).map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    Ok(Job { spec, scenario, base_dir })
}
