//! `ftc evaluate`: a detection campaign's runs on the sweep engine, then its report.

use std::path::PathBuf;

use ftc_run::evaluate;
use ftc_run::sweep::Shard;

use crate::failure::Failure;
use crate::progress::Bar;

#[derive(clap::Args)]
pub struct Args {
    /// The campaign file (see campaigns/).
    file: PathBuf,
    #[arg(long)]
    out: PathBuf,
    /// Complete an interrupted campaign in OUT, keeping the runs it finished.
    #[arg(long)]
    resume: bool,
    /// Run only runs with index % N == I (a cluster job array); then `evaluate --merge`.
    #[arg(long, value_parser = parse_shard, conflicts_with = "merge")]
    shard: Option<Shard>,
    /// Join the runs.csv of these shards' output folders into OUT and write the report.
    #[arg(long, num_args = 1.., value_name = "SHARD_DIR")]
    merge: Vec<PathBuf>,
}

fn parse_shard(s: &str) -> Result<Shard, String> {
    s.parse().map_err(|e: ftc_run::Error| e.to_string())
}

pub fn run(a: Args) -> Result<(), Failure> {
    let done = if a.merge.is_empty() {
        let bar = Bar::new("{bar:40} {pos}/{len} runs, {per_sec}, ETA {eta}");
        evaluate::run(evaluate::Options { file: &a.file, out: &a.out, resume: a.resume, shard: a.shard }, &bar, &ftc_figures::Plotters)
    } else {
        evaluate::merge(&a.file, &a.merge, &a.out, &ftc_figures::Plotters)
    }
    .map_err(Failure::input)?;
    println!("{}", done.summary);
    Ok(())
}
