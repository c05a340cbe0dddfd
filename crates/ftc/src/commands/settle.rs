//! `ftc settle`: the settling-time study against the bounds, with its figures.

use std::path::PathBuf;
use std::time::Instant;

use ftc_run::settle::{self, Options};

use crate::failure::Failure;
use crate::progress::Bar;

#[derive(clap::Args)]
pub struct Args {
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
}

pub fn run(a: Args) -> Result<(), Failure> {
    let opt = Options { cases: a.cases, seed: a.seed, epsilon: a.epsilon, max_error: a.max_error, tolerance: 1e-9 };
    settle::check(&opt).map_err(Failure::input)?;
    let start = Instant::now();
    let figures = a.out.join("figures");
    std::fs::create_dir_all(&figures).map_err(|e| Failure::io(format!("cannot create {}: {e}. Choose a folder you can write to with --out", figures.display())))?;
    let bar = Bar::new("closed loop {bar:40} {pos}/{len} runs, {elapsed} elapsed, eta {eta}");
    let study = settle::study(&opt, &bar).map_err(Failure::io)?;
    let json = settle::write(&study, &opt, &a.out).map_err(Failure::io)?;
    let written = ftc_figures::settle::render(&figures, &study.systems, &study.rows, &study.cases, study.t_max_formula, &opt).map_err(Failure::io)?;
    print!("{}", settle::summary(&study, &opt));
    println!("\nwrote {}, comparison.csv, closed_loop.csv, {} figures in {}; {:.1} s wall", json.display(), written.len(), figures.display(), start.elapsed().as_secs_f64());
    Ok(())
}
