//! The files runs leave behind: metrics.json, timing.json, `runs/<id>.csv`; output folders made
//! and proved writable before any work starts.

use std::fs::{self, File};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use ftc_core::sim::Recording;
use serde::Serialize;

use crate::jobs::RunOutput;

/// An output folder or file that cannot be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The folder cannot be made or written to.
    #[error("cannot use output folder {path}: {source}. Choose a folder you can write to with --out")]
    Folder {
        /// The folder.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A file cannot be written.
    #[error("cannot write {path}: {source}")]
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}

fn write_err(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError::Write { path: path.to_path_buf(), source }
}

/// Creates DIR, DIR/runs and DIR/figures and proves they are writable, before any simulation.
pub fn prepare_dir(dir: &Path) -> Result<(), OutputError> {
    for d in [dir.to_path_buf(), dir.join("runs"), dir.join("figures")] {
        let folder = |source| OutputError::Folder { path: d.clone(), source };
        fs::create_dir_all(&d).map_err(folder)?;
        let probe = d.join(".ftc-write-probe");
        fs::write(&probe, b"").map_err(folder)?;
        fs::remove_file(&probe).map_err(folder)?;
    }
    Ok(())
}

/// One row per control sample; the header names each column with its unit, `q1 [rad]`.
pub fn write_csv(rec: &Recording, path: &Path) -> Result<(), OutputError> {
    let file = File::create(path).map_err(write_err(path))?;
    let mut w = BufWriter::with_capacity(1 << 20, file);
    let header: Vec<String> = rec.columns().iter().map(|c| format!("{} [{}]", c.name, c.unit)).collect();
    let mut buf = ryu::Buffer::new();
    let mut line = String::with_capacity(64 * rec.width());
    line.push_str(&header.join(","));
    line.push('\n');
    w.write_all(line.as_bytes()).map_err(write_err(path))?;
    for r in 0..rec.rows() {
        line.clear();
        for (j, v) in rec.row(r).iter().enumerate() {
            if j > 0 {
                line.push(',');
            }
            // Recorded rows are checked finite by the loop; ryu would print NaN as "NaN".
            line.push_str(buf.format(*v));
        }
        line.push('\n');
        w.write_all(line.as_bytes()).map_err(write_err(path))?;
    }
    w.flush().map_err(write_err(path))
}

#[derive(Serialize)]
struct MetricsFile<'a> {
    schema: u32,
    runs: Vec<&'a ftc_core::metrics::RunMetrics>,
}

#[derive(Serialize)]
struct TimingFile<'a> {
    schema: u32,
    threads: usize,
    total_seconds: f64,
    runs: Vec<TimingEntry<'a>>,
}

#[derive(Serialize)]
struct TimingEntry<'a> {
    id: &'a str,
    simulation_seconds: f64,
}

/// `value` as pretty JSON with a final newline.
pub fn write_json<T: Serialize>(value: &T, path: &Path) -> Result<(), OutputError> {
    let mut text = serde_json::to_string_pretty(value).map_err(|e| OutputError::Write { path: path.into(), source: e.into() })?;
    text.push('\n');
    fs::write(path, text).map_err(write_err(path))
}

/// metrics.json (schema 1) of `runs`, in their order.
pub fn write_metrics(runs: &[RunOutput], dir: &Path) -> Result<PathBuf, OutputError> {
    let path = dir.join("metrics.json");
    write_json(&MetricsFile { schema: 1, runs: runs.iter().map(|r| &r.record.metrics).collect() }, &path)?;
    Ok(path)
}

/// timing.json: wall-clock times, kept out of metrics.json so that file stays reproducible.
pub fn write_timing(runs: &[RunOutput], total_seconds: f64, dir: &Path) -> Result<(), OutputError> {
    let entries = runs.iter().map(|r| TimingEntry { id: &r.spec.id, simulation_seconds: r.record.simulation_seconds }).collect();
    write_json(&TimingFile { schema: 1, threads: rayon::current_num_threads(), total_seconds, runs: entries }, &dir.join("timing.json"))
}
