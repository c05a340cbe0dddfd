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
    #[arg(long, required_unless_present = "show_run")]
    out: Option<PathBuf>,
    /// Complete an interrupted campaign in OUT, keeping the runs it finished.
    #[arg(long)]
    resume: bool,
    /// Run only runs with index % N == I (a cluster job array); then `evaluate --merge`.
    #[arg(long, value_parser = parse_shard, conflicts_with = "merge")]
    shard: Option<Shard>,
    /// Join the runs.csv of these shards' output folders into OUT and write the report.
    #[arg(long, num_args = 1.., value_name = "SHARD_DIR")]
    merge: Vec<PathBuf>,
    /// Print run INDEX's drawn scenario (motion, mismatch, noise, fault) as a scenario file, to
    /// rerun it alone with `ftc run`; a `base_file`'s robot files stay relative to its folder.
    #[arg(long, value_name = "INDEX", conflicts_with_all = ["out", "resume", "shard", "merge"])]
    show_run: Option<usize>,
}

fn parse_shard(s: &str) -> Result<Shard, String> {
    s.parse().map_err(|e: ftc_run::Error| e.to_string())
}

pub fn run(a: Args) -> Result<(), Failure> {
    if let Some(index) = a.show_run {
        let plan = evaluate::load(&a.file).map_err(Failure::input)?;
        let s = plan.run_scenario(index).map_err(|e| Failure::input(format!("--show-run: {e}")))?;
        print!("{}", s.to_toml());
        return Ok(());
    }
    let Some(out) = a.out.as_deref() else {
        return Err(Failure::input("--out: missing: give the folder for the campaign's outputs"));
    };
    let done = if a.merge.is_empty() {
        let bar = Bar::new("{bar:40} {pos}/{len} runs, {per_sec}, ETA {eta}");
        evaluate::run(evaluate::Options { file: &a.file, out, resume: a.resume, shard: a.shard }, &bar, &ftc_figures::Plotters)
    } else {
        evaluate::merge(&a.file, &a.merge, out, &ftc_figures::Plotters)
    }
    .map_err(Failure::input)?;
    println!("{}", done.summary);
    Ok(())
}
