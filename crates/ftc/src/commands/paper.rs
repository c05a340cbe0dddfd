//! `ftc paper`: the paper's six runs, their files and the table of RMS tracking errors.

use std::path::{Path, PathBuf};

use ftc_run::jobs::{self, Job, RunOutput};
use ftc_run::run_files;

use crate::failure::Failure;

#[derive(clap::Args)]
pub struct Args {
    /// Output folder (created if missing).
    #[arg(long, default_value = "out/paper")]
    out: PathBuf,
    /// Skip the figures (metrics and CSV only).
    #[arg(long)]
    no_figures: bool,
}

pub fn run(a: Args) -> Result<(), Failure> {
    let jobs = jobs::paper_jobs().map_err(Failure::input)?;
    run_and_report(jobs, &a.out, !a.no_figures)
}

/// Runs the jobs, writes their files and prints the table (also `ftc run`).
pub fn run_and_report(jobs: Vec<Job>, out: &Path, figures: bool) -> Result<(), Failure> {
    let draw: Option<&dyn ftc_run::Figures> = figures.then_some(&ftc_figures::Plotters);
    let done = run_files::run_to_files(jobs, out, draw).map_err(Failure::of)?;
    print_table(&done.runs);
    println!("\nwrote {} ({} runs), runs/*.csv{}; {:.2} s wall", done.metrics_path.display(), done.runs.len(), if done.figures { ", figures/" } else { "" }, done.total_seconds);
    Ok(())
}

/// RMS joint tracking error per run, joint and window.
fn print_table(runs: &[RunOutput]) {
    let windows = runs.first().map(|r| r.record.metrics.windows.clone()).unwrap_or_default();
    let heads: Vec<String> = windows.iter().map(|w| format!("{}-{} s", w[0], w[1])).collect();
    println!("RMS joint tracking error [rad] per window");
    println!("{:<24} {:>5} {}", "run", "joint", heads.iter().map(|h| format!("{h:>11}")).collect::<String>());
    for r in runs {
        let m = &r.record.metrics;
        for (j, row) in m.tracking_rms.iter().enumerate() {
            let cells: String = row.iter().map(|v| v.map_or(format!("{:>11}", "-"), |x| format!("{x:>11.3e}"))).collect();
            println!("{:<24} {:>5} {}", if j == 0 { r.spec.id.as_str() } else { "" }, j + 1, cells);
        }
        if let Some(s) = &m.stop {
            println!("{:<24} stopped: {}", "", s.message);
        }
    }
}
