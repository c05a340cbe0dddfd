//! `ftc tune`: one law's gains by CMA-ES over scenarios with a budget of runs; tune.json,
//! LAW-tuned.toml and a table of start and tuned gains.

use std::path::PathBuf;

use ftc_run::tune::{self, cost::CostWeights, Options, TuneScenario};

use crate::failure::Failure;

#[derive(clap::Args)]
pub struct Args {
    /// The law whose gains to tune: ctc, nftsmc, gfxtsmc, smc, stsmc, asmc, tde, adrc.
    #[arg(long)]
    law: String,
    /// A built-in scenario or a scenario file (repeatable; the cost is the mean over them).
    #[arg(long, default_value = "paper-fault")]
    scenario: Vec<String>,
    /// Runs of one scenario allowed, the start point's included; the same for every law.
    #[arg(long, default_value_t = 200)]
    budget: usize,
    /// CMA-ES's seed.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Initial CMA-ES step size in log space.
    #[arg(long, default_value_t = 0.5)]
    sigma0: f64,
    #[command(flatten)]
    cost: CostArgs,
    #[arg(long)]
    out: PathBuf,
}

/// The cost's weights as flags, shared by `ftc tune` and `ftc benchmark`.
#[derive(clap::Args)]
pub struct CostArgs {
    /// Cost weight per N m of mean torque RMS.
    #[arg(long, default_value_t = CostWeights::default().torque)]
    w_torque: f64,
    /// Cost weight per N m of mean torque-rate RMS (chatter).
    #[arg(long, default_value_t = CostWeights::default().chatter)]
    w_chatter: f64,
    /// Cost weight of the mean fraction of samples outside the joint ranges.
    #[arg(long, default_value_t = CostWeights::default().limits)]
    w_limits: f64,
    /// Cost of a run that stops early (plus as much times the fraction not run).
    #[arg(long, default_value_t = CostWeights::default().incomplete)]
    w_incomplete: f64,
}

impl CostArgs {
    /// The weights the flags give.
    pub fn weights(&self) -> CostWeights {
        CostWeights { torque: self.w_torque, chatter: self.w_chatter, limits: self.w_limits, incomplete: self.w_incomplete }
    }
}

pub fn run(a: Args) -> Result<(), Failure> {
    let scenarios = a.scenario.iter().map(|s| TuneScenario::named(s)).collect::<Result<Vec<_>, _>>().map_err(Failure::of)?;
    let weights = a.cost.weights();
    let o = Options { seed: a.seed, weights, sigma0: a.sigma0, ..Options::new(&a.law, scenarios, a.budget) };
    let report = tune::run(&o, &a.out).map_err(Failure::of)?;
    print!("{}", tune::table(&report));
    println!("wrote {}/tune.json, {}/{}-tuned.toml", a.out.display(), a.out.display(), a.law);
    Ok(())
}
