//! The work of `ftc paper` and `ftc run`: run the jobs, then write metrics.json, timing.json,
//! runs/*.csv and the figures. One function, so the CLI and the Python package (`ftc.paper`)
//! write exactly the same files.

use std::path::{Path, PathBuf};
use std::time::Instant;

use rayon::prelude::*;

use crate::runner::{self, RunOutput};
use crate::{output, report};

/// What went wrong: bad input (a name, a value, a robot file) or a failure while writing.
#[derive(Debug, thiserror::Error)]
pub enum ReproduceError {
    #[error("{0}")]
    Input(String),
    #[error("{0}")]
    Io(String),
}

/// The runs done and the files written.
pub struct Reproduced {
    pub runs: Vec<RunOutput>,
    pub metrics_path: PathBuf,
    /// Whether figures were drawn (asked for, and some scenario's `[outputs]` wants them).
    pub figures: bool,
    pub total_seconds: f64,
}

/// Checks `out` is writable, runs every job in parallel, writes every file.
pub fn reproduce(jobs: Vec<runner::Job>, out: &Path, figures: bool) -> Result<Reproduced, ReproduceError> {
    let start = Instant::now();
    let io = |e: output::OutputError| ReproduceError::Io(e.to_string());
    output::prepare_dir(out).map_err(io)?;
    let runs = runner::run_all(jobs).map_err(ReproduceError::Input)?;
    write_outputs(runs, out, figures, start)
}

/// The files of runs already done (e.g. with a controller written in Python); `start` is
/// when the work began, for timing.json.
pub fn write_outputs(runs: Vec<RunOutput>, out: &Path, figures: bool, start: Instant) -> Result<Reproduced, ReproduceError> {
    let io = |e: output::OutputError| ReproduceError::Io(e.to_string());
    output::prepare_dir(out).map_err(io)?;
    let metrics_path = output::write_metrics(&runs, out).map_err(io)?;
    let csv: Vec<_> = runs.par_iter().filter(|r| r.scenario.outputs.csv).map(|r| output::write_csv(&r.recording, &out.join("runs").join(format!("{}.csv", r.spec.id)))).collect();
    for c in csv {
        c.map_err(io)?;
    }
    let figures = figures && runs.iter().any(|r| r.scenario.outputs.figures);
    if figures {
        report::figures(&runs, &out.join("figures")).map_err(|e| ReproduceError::Io(e.to_string()))?;
    }
    let total_seconds = start.elapsed().as_secs_f64();
    output::write_timing(&runs, total_seconds, out).map_err(io)?;
    Ok(Reproduced { runs, metrics_path, figures, total_seconds })
}
