//! `ftc`: reproduce the paper, run one scenario, inspect the dynamics.

mod dynamics;
mod figures;
mod output;
mod report;
mod runner;
mod study;

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use clap::{Parser, Subcommand};
use ftc_core::scenario::{RunSpec, CONTROLLERS, OBSERVERS, SCENARIOS};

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
    /// One run of a built-in scenario.
    Run {
        #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(SCENARIOS))]
        scenario: String,
        #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(CONTROLLERS))]
        controller: String,
        /// Observer whose compensation drives the controller (gfxtsmc only; default fxtsosmo).
        #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(OBSERVERS))]
        observer: Option<String>,
        /// Observer that only watches (repeatable).
        #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(OBSERVERS))]
        monitor: Vec<String>,
        #[arg(long)]
        out: PathBuf,
        #[arg(long)]
        no_figures: bool,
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
        Command::Paper { out, no_figures } => reproduce(&RunSpec::paper_runs(), &out, !no_figures),
        Command::Run { scenario, controller, observer, monitor, out, no_figures } => {
            let observer = observer.or_else(|| (controller == "gfxtsmc").then(|| "fxtsosmo".to_string()));
            let id = format!("{scenario}-{controller}");
            let spec = RunSpec { id, scenario, controller, observer, monitors: monitor };
            reproduce(&[spec], &out, !no_figures)
        }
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

fn reproduce(specs: &[RunSpec], out: &Path, figures: bool) -> Result<(), Failure> {
    let start = Instant::now();
    output::prepare_dir(out).map_err(Failure::io)?;
    let jobs = runner::builtin_jobs(specs).map_err(Failure::input)?;
    let runs = runner::run_all(jobs).map_err(Failure::input)?;
    let metrics_path = output::write_metrics(&runs, out).map_err(Failure::io)?;
    let csv: Vec<_> = {
        use rayon::prelude::*;
        runs.par_iter().map(|r| output::write_csv(&r.result.recording, &out.join("runs").join(format!("{}.csv", r.spec.id)))).collect()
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
