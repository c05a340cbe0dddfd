//! The work of `ftc paper` and `ftc run`: run the jobs, then write metrics.json, runs/*.csv,
//! the figures (through the [`Figures`] hook) and timing.json. One function, so the CLI and the
//! Python package (`ftc.paper`, the MuJoCo co-simulation) write exactly the same files.

use std::path::{Path, PathBuf};
use std::time::Instant;

use rayon::prelude::*;

use crate::jobs::{self, Job, RunOutput};
use crate::{output, Error, Figures};

/// The runs done and the files written.
pub struct Written {
    /// The runs, in the order given.
    pub runs: Vec<RunOutput>,
    /// DIR/metrics.json.
    pub metrics_path: PathBuf,
    /// Whether figures were drawn (asked for, and some scenario's `[outputs]` wants them).
    pub figures: bool,
    /// Wall-clock time of all the work, s.
    pub total_seconds: f64,
}

/// Checks `out` is writable, runs every job in parallel, writes every file; `figures` draws
/// them (None: no figures).
pub fn run_to_files(jobs: Vec<Job>, out: &Path, figures: Option<&dyn Figures>) -> Result<Written, Error> {
    let start = Instant::now();
    output::prepare_dir(out)?;
    let runs = jobs::run_all(jobs)?;
    write_run_files(runs, out, figures, start)
}

/// The files of runs already done (e.g. with a controller written in Python, or on an external
/// plant); `start` is when the work began, for timing.json.
pub fn write_run_files(runs: Vec<RunOutput>, out: &Path, figures: Option<&dyn Figures>, start: Instant) -> Result<Written, Error> {
    output::prepare_dir(out)?;
    let metrics_path = output::write_metrics(&runs, out)?;
    let csv: Vec<_> = runs.par_iter().filter(|r| r.scenario.outputs.csv).map(|r| output::write_csv(&r.record.recording, &out.join("runs").join(format!("{}.csv", r.spec.id)))).collect();
    for c in csv {
        c?;
    }
    let draw = figures.filter(|_| runs.iter().any(|r| r.scenario.outputs.figures));
    if let Some(f) = draw {
        f.runs(&runs, &out.join("figures")).map_err(Error::Figure)?;
    }
    let total_seconds = start.elapsed().as_secs_f64();
    output::write_timing(&runs, total_seconds, out)?;
    Ok(Written { runs, metrics_path, figures: draw.is_some(), total_seconds })
}
