//! `ftc`: reproduce the paper, run one scenario or a sweep, inspect robots and their dynamics.
//! The binary is clap, printing and one file per command over the `ftc-run` application layer.

mod args;
mod commands;
mod failure;
mod progress;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

use commands::*;

#[derive(Parser)]
#[command(name = "ftc", version, about = "Fixed-time fault-tolerant control of robot manipulators")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Reproduce the paper's section 5: six runs, metrics.json, CSV per run, Figs. 2-10.
    Paper(paper::Args),
    /// One run: a scenario file or a built-in scenario, with optional overrides of its [run].
    Run(run::Args),
    /// Robot models as files: `list`, or `show NAME [--urdf | --mjcf]` (DH table as TOML, URDF or
    /// MJCF) to copy and edit; `show --urdf-file F | --dh F | --mjcf-file F` converts files.
    Robot(robot::Args),
    /// The built-in scenarios as files: `list`, `show NAME` to print one to copy and edit, or
    /// `derive --robot ARM` for paper-fault carried to another built-in arm.
    Scenario(scenario::Args),
    /// Every case of a sweep file (base scenario + axes), in parallel; CSV, Parquet, figure.
    Sweep(sweep::Args),
    /// Join the results of shards of one sweep file into one table.
    SweepMerge(sweep_merge::Args),
    /// A detection campaign (campaigns/*.toml): healthy and faulty runs under random motions,
    /// mismatch and noise; false alarms per hour, delays, misses, ROC, isolation (report.md).
    Evaluate(evaluate::Args),
    /// The paper's future work (section 6): the three controllers on paper-fault under torque
    /// limits (100/50/25 % of GFxTSMC's peak; observers fed applied or commanded torque) and
    /// under each sensor fault kind on joint 2 at 15 s, alone and with the actuator faults.
    Robustness(robustness::Args),
    /// How the observer comparison (Fig. 2) moves with phi_f and the Euler sub-steps.
    ObserverStudy(observer_study::Args),
    /// Tune a law's gains by CMA-ES against a stated cost over scenarios, the same budget of
    /// runs for every law; tune.json and LAW-tuned.toml.
    Tune(tune::Args),
    /// Every law (paper's three and the baselines) x arms x conditions (faults, friction,
    /// payload, noise, torque limits), with the given gains and tuned at one budget; who wins where.
    Benchmark(benchmark::Args),
    /// Fixed-time settling-time bounds (SPEC section 6) of a scenario's gains, with their conditions.
    Bounds(bounds::Args),
    /// Settling-time study: comparison systems and the closed loop from many initial errors vs the bounds.
    Settle(settle::Args),
    /// Model inspection: JSON lines {"q","qd","qdd"} on stdin, {"M","cqd","G","tau"} on stdout.
    Dynamics(dynamics::Args),
    /// Nanoseconds per call of the dynamics and per control sample of each controller.
    Bench(bench::Args),
}

fn main() -> ExitCode {
    let result = match Cli::parse().command {
        Command::Paper(a) => paper::run(a),
        Command::Run(a) => run::run(a),
        Command::Robot(a) => robot::run(a),
        Command::Scenario(a) => scenario::run(a),
        Command::Sweep(a) => sweep::run(a),
        Command::SweepMerge(a) => sweep_merge::run(a),
        Command::Evaluate(a) => evaluate::run(a),
        Command::Robustness(a) => robustness::run(a),
        Command::ObserverStudy(a) => observer_study::run(a),
        Command::Tune(a) => tune::run(a),
        Command::Benchmark(a) => benchmark::run(a),
        Command::Bounds(a) => bounds::run(a),
        Command::Settle(a) => settle::run(a),
        Command::Dynamics(a) => dynamics::run(a),
        Command::Bench(a) => bench::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("error: {}", f.message);
            ExitCode::from(f.code)
        }
    }
}
