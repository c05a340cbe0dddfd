//! `ftc sweep-merge`: the results of shards of one sweep joined into one table.

use std::path::PathBuf;

use ftc_run::sweep;

use crate::failure::Failure;

#[derive(clap::Args)]
pub struct Args {
    file: PathBuf,
    #[arg(long)]
    out: PathBuf,
    /// Output folders of the shards.
    #[arg(required = true)]
    inputs: Vec<PathBuf>,
    #[arg(long)]
    metric: Option<String>,
}

pub fn run(a: Args) -> Result<(), Failure> {
    let n = sweep::merge(&a.file, &a.inputs, &a.out, a.metric.as_deref(), &ftc_figures::Plotters).map_err(Failure::input)?;
    println!("merged {n} cases into {}", sweep::results_path(&a.out).display());
    Ok(())
}
