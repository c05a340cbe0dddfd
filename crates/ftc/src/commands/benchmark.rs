//! `ftc benchmark`: laws x arms x conditions with the given and the tuned gains;
//! benchmark.json, runs.csv, benchmark.md, the tuned gains as scenario files and a figure per arm.

use std::path::PathBuf;

use ftc_run::benchmark::{self, Options, CONDITIONS, DEFAULT_BUDGET, LAWS};
use ftc_run::tune::TuneScenario;

use crate::failure::Failure;
use crate::progress::Bar;
use super::tune::CostArgs;

#[derive(clap::Args)]
pub struct Args {
    #[arg(long, default_value = "out/benchmark")]
    out: PathBuf,
    /// An arm's fault scenario: a built-in or a scenario file with a harmonic reference
    /// (repeatable; default paper-fault, puma560-ranged-fault, panda-fault).
    #[arg(long)]
    arm: Vec<String>,
    /// Only these laws (repeatable; default all eight).
    #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(LAWS))]
    law: Vec<String>,
    /// Only these conditions (repeatable; default all).
    #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(CONDITIONS))]
    condition: Vec<String>,
    /// Tuning runs per law and arm, the start point's included (0: the given gains only).
    #[arg(long, default_value_t = DEFAULT_BUDGET)]
    budget: usize,
    /// CMA-ES's seed.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    #[command(flatten)]
    cost: CostArgs,
    #[arg(long)]
    no_figures: bool,
}

pub fn run(a: Args) -> Result<(), Failure> {
    let arms = a.arm.iter().map(|s| TuneScenario::named(s)).collect::<Result<Vec<_>, _>>().map_err(Failure::of)?;
    let o = Options { budget: a.budget, seed: a.seed, weights: a.cost.weights(), ..Options::default_set().map_err(Failure::of)?.restricted(arms, a.law, a.condition) };
    o.check().map_err(Failure::of)?;
    benchmark::prepare(&a.out).map_err(Failure::io)?;
    let bar = Bar::new("{elapsed_precise} [{bar:40}] {pos}/{len} tunes and runs ({eta} left)");
    let report = benchmark::benchmark(&o, &bar).map_err(Failure::of)?;
    benchmark::write(&report, &a.out).map_err(Failure::io)?;
    if !a.no_figures {
        ftc_figures::benchmark::render(&report, &a.out.join("figures")).map_err(Failure::io)?;
    }
    print!("{}", benchmark::markdown(&report));
    println!("\nwrote {}/benchmark.json, runs.csv, benchmark.md{}{}", a.out.display(), if report.tuning.is_empty() { "" } else { ", tuned/" }, if a.no_figures { "" } else { ", figures/" });
    Ok(())
}
