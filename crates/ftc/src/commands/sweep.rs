//! `ftc sweep`: every case of a sweep file, in parallel, with a progress bar.

use std::path::PathBuf;

use ftc_run::sweep::{self, Shard};

use crate::failure::Failure;
use crate::progress::Bar;

#[derive(clap::Args)]
pub struct Args {
    file: PathBuf,
    #[arg(long)]
    out: PathBuf,
    /// Complete an interrupted sweep in OUT, keeping the cases it finished.
    #[arg(long)]
    resume: bool,
    /// Run only cases with index % N == I (e.g. a cluster job array), then `sweep-merge`.
    #[arg(long, value_parser = parse_shard)]
    shard: Option<Shard>,
    /// Column to plot (default: tracking_rms_mean of the last window).
    #[arg(long)]
    metric: Option<String>,
}

fn parse_shard(s: &str) -> Result<Shard, String> {
    s.parse().map_err(|e: ftc_run::Error| e.to_string())
}

pub fn run(a: Args) -> Result<(), Failure> {
    let bar = Bar::new("{bar:40} {pos}/{len} cases, {per_sec}, ETA {eta}");
    let options = sweep::Options { file: &a.file, out: &a.out, resume: a.resume, shard: a.shard, metric: a.metric };
    let done = sweep::run(options, &bar, &ftc_figures::Plotters).map_err(Failure::input)?;
    println!("{}", done.summary);
    Ok(())
}
