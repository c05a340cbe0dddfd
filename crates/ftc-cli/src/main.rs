//! `ftc`: reproduce the paper, run one scenario, inspect the dynamics.


use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use ftc_cli::reproduce::ReproduceError;
use ftc_cli::{bench, bounds_cmd, dynamics, report, robot_args, robots, robustness, runner, scenario_file, settle, study, sweep};
use ftc_core::scenario::{RunSpec, Scenario, CONTROLLERS, OBSERVERS, ROBOTS, SCENARIOS};

#[derive(Parser)]
#[command(name = "ftc", version, about = "Fixed-time fault-tolerant control of robot manipulators")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Reproduce the paper's section 5: six runs, metrics.json, CSV per run, Figs. 2-10.
    Paper {
        /// Output folder (created if missing).
        #[arg(long, default_value = "out/paper")]
        out: PathBuf,
        /// Skip the figures (metrics and CSV only).
        #[arg(long)]
        no_figures: bool,
    },
    /// One run: a scenario file or a built-in scenario, with optional overrides of its [run].
    Run {
        /// Scenario file (TOML); see `ftc scenario show paper-fault` for the format.
        file: Option<PathBuf>,
        /// Built-in scenario instead of a file.
        #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(SCENARIOS), conflicts_with = "file")]
        scenario: Option<String>,
        #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(CONTROLLERS))]
        controller: Option<String>,
        /// Observer whose compensation drives the controller (gfxtsmc only; default fxtsosmo).
        #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(OBSERVERS))]
        observer: Option<String>,
        /// Observer that only watches (repeatable; replaces the scenario's monitors).
        #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(OBSERVERS))]
        monitor: Vec<String>,
        /// Run on another built-in robot (e.g. puma560 with --lock 4=0,5=0,6=0).
        #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(ROBOTS))]
        robot: Option<String>,
        /// Lock joints (1-based) at angles, e.g. 4=0,5=0,6=0; replaces the scenario's locks.
        #[arg(long, value_parser = robots::parse_locks)]
        lock: Option<robots::Locks>,
        #[arg(long)]
        out: PathBuf,
        #[arg(long)]
        no_figures: bool,
    },
    /// Robot models as files: `list`, or `show NAME [--urdf | --mjcf]` (DH table as TOML, URDF or
    /// MJCF) to copy and edit; `show --urdf-file F | --dh F | --mjcf-file F` converts files.
    Robot {
        #[command(subcommand)]
        action: RobotAction,
    },
    /// The built-in scenarios as files: `list`, or `show NAME` to print one to copy and edit.
    Scenario {
        #[command(subcommand)]
        action: ScenarioAction,
    },
    /// Every case of a sweep file (base scenario + axes), in parallel; CSV, Parquet, figure.
    Sweep {
        file: PathBuf,
        #[arg(long)]
        out: PathBuf,
        /// Complete an interrupted sweep in OUT, keeping the cases it finished.
        #[arg(long)]
        resume: bool,
        /// Run only cases with index % N == I (e.g. a cluster job array), then `sweep-merge`.
        #[arg(long, value_parser = sweep::parse_shard)]
        shard: Option<sweep::Shard>,
        /// Column to plot (default: tracking_rms_mean of the last window).
        #[arg(long)]
        metric: Option<String>,
    },
    /// Join the results of shards of one sweep file into one table.
    SweepMerge {
        file: PathBuf,
        #[arg(long)]
        out: PathBuf,
        /// Output folders of the shards.
        #[arg(required = true)]
        inputs: Vec<PathBuf>,
        #[arg(long)]
        metric: Option<String>,
    },
    /// The paper's future work (section 6): the three controllers on paper-fault under torque
    /// limits (100/50/25 % of GFxTSMC's peak; observers fed applied or commanded torque) and
    /// under each sensor fault kind on joint 2 at 15 s, alone and with the actuator faults.
    Robustness {
        #[arg(long, default_value = "out/robustness")]
        out: PathBuf,
        /// Only these case groups (default both).
        #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(ftc_cli::robustness::GROUPS))]
        group: Vec<String>,
        /// Shorter runs, s (the windows are cut to it); default the scenario's 40 s.
        #[arg(long)]
        duration: Option<f64>,
        #[arg(long)]
        no_figures: bool,
    },
    /// How the observer comparison (Fig. 2) moves with phi_f and the Euler sub-steps.
    ObserverStudy {
        #[arg(long, default_value = "out/observer-study")]
        out: PathBuf,
    },
    /// Fixed-time settling-time bounds (SPEC section 6) of a scenario's gains, with their conditions.
    Bounds {
        /// Scenario file (TOML) whose gains to check.
        file: Option<PathBuf>,
        #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(SCENARIOS), conflicts_with = "file", required_unless_present = "file")]
        scenario: Option<String>,
        /// JSON (schema 1) instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Settling-time study: comparison systems and the closed loop from many initial errors vs the bounds.
    Settle {
        #[arg(long)]
        out: PathBuf,
        /// Random initial errors of the closed-loop study (each runs 2 controllers x 3 settings).
        #[arg(long, default_value_t = 60)]
        cases: usize,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// The closed loop has settled once every |e_i| < epsilon for good, rad.
        #[arg(long, default_value_t = 1e-3)]
        epsilon: f64,
        /// Largest initial joint error of the closed-loop study, rad (the smallest is 1e-3).
        #[arg(long, default_value_t = 10.0)]
        max_error: f64,
    },
    /// Model inspection: JSON lines {"q","qd","qdd"} on stdin, {"M","cqd","G","tau"} on stdout.
    Dynamics {
        #[command(flatten)]
        robot: RobotArgs,
    },
    /// Nanoseconds per call of the dynamics and per control sample of each controller.
    Bench {
        #[command(flatten)]
        robot: RobotArgs,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
        /// Online-block steps timed one by one per configuration (0 skips the latency table).
        #[arg(long, default_value_t = 1_000_000)]
        steps: usize,
    },
}

/// Which model: a built-in name, or a DH / URDF / MJCF file; optionally with joints locked.
#[derive(clap::Args)]
struct RobotArgs {
    #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(ROBOTS), required_unless_present_any = ["urdf", "dh", "mjcf"])]
    robot: Option<String>,
    /// URDF file of a serial chain.
    #[arg(long, conflicts_with_all = ["robot", "dh", "mjcf"])]
    urdf: Option<PathBuf>,
    /// Link ending the URDF chain (default: the only leaf).
    #[arg(long, requires = "urdf")]
    tip: Option<String>,
    /// DH table (TOML, Robotics Toolbox conventions).
    #[arg(long, conflicts_with_all = ["robot", "urdf", "mjcf"])]
    dh: Option<PathBuf>,
    /// MJCF (MuJoCo XML) file of a serial arm (includes and default classes resolved).
    #[arg(long, conflicts_with_all = ["robot", "urdf", "dh"])]
    mjcf: Option<PathBuf>,
    #[command(flatten)]
    load: robot_args::LoadFlags,
}

impl RobotArgs {
    fn resolve(&self) -> Result<robots::Robot, Failure> {
        self.load
            .resolve(robots::Source { builtin: self.robot.as_deref(), dh: self.dh.as_deref(), urdf: self.urdf.as_deref(), mjcf: self.mjcf.as_deref(), tip: self.tip.as_deref(), strict: false })
            .map_err(Failure::input)
    }
}

#[derive(Subcommand)]
enum RobotAction {
    /// Built-in robot names and joint counts.
    List,
    /// Print a model as a DH table (TOML, built-ins and DH files), or with --urdf / --mjcf as
    /// URDF / MJCF. The model is a built-in NAME or a file (--urdf-file, --dh, --mjcf-file),
    /// optionally with --lock; e.g. `ftc robot show panda --mjcf --integrator rk4`,
    /// `ftc robot show --urdf-file arm.urdf --lock 6=0 --mjcf`.
    Show(robot_args::ShowArgs),
}

#[derive(Subcommand)]
enum ScenarioAction {
    /// Names and descriptions of the built-in scenarios.
    List,
    /// Print a built-in scenario as TOML.
    Show {
        #[arg(value_parser = clap::builder::PossibleValuesParser::new(SCENARIOS))]
        name: String,
    },
}

/// An error for the user; exit code 2 for bad input, 1 for failures while working.
struct Failure {
    code: u8,
    message: String,
}

impl Failure {
    fn input(e: impl std::fmt::Display) -> Self {
        Self { code: 2, message: e.to_string() }
    }
    fn io(e: impl std::fmt::Display) -> Self {
        Self { code: 1, message: e.to_string() }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Paper { out, no_figures } => runner::builtin_jobs(&RunSpec::paper_runs()).map_err(Failure::input).and_then(|jobs| reproduce(jobs, &out, !no_figures)),
        Command::Run { file, scenario, controller, observer, monitor, robot, lock, out, no_figures } => {
            run_one(file.as_deref(), scenario.as_deref(), controller, observer, monitor, robot, lock).and_then(|job| reproduce(vec![job], &out, !no_figures))
        }
        Command::Robot { action } => robot_cmd(action),
        Command::Scenario { action } => {
            scenario_cmd(action);
            Ok(())
        }
        Command::Sweep { file, out, resume, shard, metric } => sweep::run(sweep::Options { file: &file, out: &out, resume, shard, metric }).map(|o| println!("{}", o.summary)).map_err(Failure::input),
        Command::SweepMerge { file, out, inputs, metric } => sweep::merge(&file, &inputs, &out, metric.as_deref()).map_err(Failure::input),
        Command::Robustness { out, group, duration, no_figures } => match duration {
            Some(d) if !(d.is_finite() && d > 0.0 && d <= 40.0) => Err(Failure::input(format!("--duration {d}: allowed 0 < duration <= 40 s (the paper-fault run)"))),
            _ => robustness::run(&out, &group, duration, !no_figures).map_err(Failure::io),
        },
        Command::ObserverStudy { out } => study::run(&out).map_err(Failure::io),
        Command::Bounds { file, scenario, json } => match (file, scenario) {
            (Some(f), _) => scenario_file::load(&f).and_then(|s| bounds_cmd::run_scenario(&s, json)).map_err(Failure::input),
            (None, Some(name)) => bounds_cmd::run(&name, json).map_err(Failure::input),
            (None, None) => Err(Failure::input("give a scenario file or --scenario NAME")),
        },
        Command::Settle { out, cases, seed, epsilon, max_error } => {
            let opt = settle::Options { out, cases, seed, epsilon, max_error, tolerance: 1e-9 };
            settle::check(&opt).map_err(Failure::input).and_then(|()| settle::run(&opt).map_err(Failure::io))
        }
        Command::Dynamics { robot } => robot.resolve().and_then(|r| dynamics::serve(r).map_err(Failure::input)),
        Command::Bench { robot, json, steps } => robot.resolve().map(|r| bench::report(r, json, steps)),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("error: {}", f.message);
            ExitCode::from(f.code)
        }
    }
}

/// The run `ftc run` asked for: the scenario (file or built-in) and its [run] table, with the
/// command line's choices on top.
fn run_one(file: Option<&Path>, builtin: Option<&str>, controller: Option<String>, observer: Option<String>, monitors: Vec<String>, robot: Option<String>, locks: Option<robots::Locks>) -> Result<runner::Job, Failure> {
    let mut scenario = match (file, builtin) {
        (Some(f), _) => scenario_file::load(f).map_err(Failure::input)?,
        (None, Some(name)) => runner::builtin_scenario(name).map_err(Failure::input)?,
        (None, None) => return Err(Failure::input("give a scenario file or --scenario NAME (built-ins: ".to_string() + &SCENARIOS.join(", ") + ")")),
    };
    if let Some(r) = robot {
        scenario.robot = ftc_core::scenario::RobotSpec { builtin: Some(r), dh: None, urdf: None, mjcf: None, tip_link: None, lock: vec![] };
    }
    if let Some(l) = locks {
        scenario.robot.lock = l.0;
    }
    let spec = runner::run_spec(&scenario, controller, observer, monitors);
    let base_dir = file.and_then(Path::parent).map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    Ok(runner::Job { spec, scenario, base_dir })
}

fn robot_cmd(action: RobotAction) -> Result<(), Failure> {
    match action {
        RobotAction::List => {
            println!("{:<20} 3 joints  explicit closed form of Armstrong, Khatib & Burdick (the paper's model)", "puma560-akb");
            for name in &ROBOTS[1..] {
                let m = ftc_core::scenario::engine_name(name).and_then(ftc_dynamics::builtin).ok_or_else(|| Failure::io(format!("built-in {name} missing")))?;
                println!("{name:<20} {} joints  rigid-body engine (`ftc robot show {name}`)", m.dof());
            }
            Ok(())
        }
        RobotAction::Show(args) => robot_args::show(args).map_err(Failure::input),
    }
}

fn scenario_cmd(action: ScenarioAction) {
    match action {
        ScenarioAction::List => {
            for name in SCENARIOS {
                let s = Scenario::builtin(name).expect("listed built-in");
                println!("{name:<22} {}", s.description);
            }
        }
        ScenarioAction::Show { name } => print!("{}", Scenario::builtin(&name).expect("clap checked the name").to_toml()),
    }
}

fn reproduce(jobs: Vec<runner::Job>, out: &Path, figures: bool) -> Result<(), Failure> {
    let done = ftc_cli::reproduce::reproduce(jobs, out, figures).map_err(|e| match e {
        ReproduceError::Input(m) => Failure::input(m),
        ReproduceError::Io(m) => Failure::io(m),
    })?;
    report::print_table(&done.runs);
    println!("\nwrote {} ({} runs), runs/*.csv{}; {:.2} s wall", done.metrics_path.display(), done.runs.len(), if done.figures { ", figures/" } else { "" }, done.total_seconds);
    Ok(())
}
