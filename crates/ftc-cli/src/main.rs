//! `ftc`: reproduce the paper, run one scenario, inspect the dynamics.

mod dynamics;
mod figures;
mod output;
mod report;
mod runner;
mod scenario_file;
mod study;
mod sweep;

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use clap::{Parser, Subcommand};
use ftc_core::scenario::{RunSpec, Scenario, CONTROLLERS, OBSERVERS, SCENARIOS};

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
        #[arg(long)]
        out: PathBuf,
        #[arg(long)]
        no_figures: bool,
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
    /// How the observer comparison (Fig. 2) moves with phi_f and the Euler sub-steps.
    ObserverStudy {
        #[arg(long, default_value = "out/observer-study")]
        out: PathBuf,
    },
    /// Model inspection: JSON lines {"q","qd","qdd"} on stdin, {"M","cqd","G","tau"} on stdout.
    Dynamics {
        #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(dynamics::ROBOTS))]
        robot: String,
    },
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
        Command::Run { file, scenario, controller, observer, monitor, out, no_figures } => {
            run_one(file.as_deref(), scenario.as_deref(), controller, observer, monitor).and_then(|job| reproduce(vec![job], &out, !no_figures))
        }
        Command::Scenario { action } => {
            scenario_cmd(action);
            Ok(())
        }
        Command::Sweep { file, out, resume, shard, metric } => sweep::run(sweep::Options { file: &file, out: &out, resume, shard, metric }).map_err(Failure::input),
        Command::SweepMerge { file, out, inputs, metric } => sweep::merge(&file, &inputs, &out, metric.as_deref()).map_err(Failure::input),
        Command::ObserverStudy { out } => study::run(&out).map_err(Failure::io),
        Command::Dynamics { robot } => dynamics::serve(&robot).map_err(Failure::input),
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
fn run_one(file: Option<&Path>, builtin: Option<&str>, controller: Option<String>, observer: Option<String>, monitors: Vec<String>) -> Result<(RunSpec, Scenario), Failure> {
    let scenario = match (file, builtin) {
        (Some(f), _) => scenario_file::load(f).map_err(Failure::input)?,
        (None, Some(name)) => runner::builtin_scenario(name).map_err(Failure::input)?,
        (None, None) => return Err(Failure::input("give a scenario file or --scenario NAME (built-ins: ".to_string() + &SCENARIOS.join(", ") + ")")),
    };
    let mut spec = RunSpec::of(&scenario);
    if let Some(c) = controller {
        if spec.controller != c {
            spec.observer = if c == "gfxtsmc" { spec.observer.or(Some("fxtsosmo".into())) } else { None };
        }
        spec.controller = c;
    }
    if observer.is_some() {
        spec.observer = observer;
    }
    if !monitors.is_empty() {
        spec.monitors = monitors;
    }
    spec.id = format!("{}-{}", scenario.name, spec.controller);
    Ok((spec, scenario))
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

fn reproduce(jobs: Vec<(RunSpec, Scenario)>, out: &Path, figures: bool) -> Result<(), Failure> {
    let start = Instant::now();
    output::prepare_dir(out).map_err(Failure::io)?;
    let runs = runner::run_all(jobs).map_err(Failure::input)?;
    let metrics_path = output::write_metrics(&runs, out).map_err(Failure::io)?;
    let csv: Vec<_> = {
        use rayon::prelude::*;
        runs.par_iter().map(|r| output::write_csv(&r.recording, &out.join("runs").join(format!("{}.csv", r.spec.id)))).collect()
    };
    for c in csv {
        c.map_err(Failure::io)?;
    }
    if figures {
        report::figures(&runs, &out.join("figures")).map_err(Failure::io)?;
    }
    let total = start.elapsed().as_secs_f64();
    output::write_timing(&runs, total, out).map_err(Failure::io)?;
    report::print_table(&runs);
    println!("\nwrote {} ({} runs), runs/*.csv{}; {:.2} s wall", metrics_path.display(), runs.len(), if figures { ", figures/" } else { "" }, total);
    Ok(())
}
