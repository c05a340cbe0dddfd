//! Sweeps: the CLI's sweep (`ftc_run::sweep`) with the table as Python rows, and the per-case
//! runner on its own (`sweep_cases`) for executors that hand cases out elsewhere. A distributed
//! sweep (ftc/_dask.py) goes through the CLI's own steps: `sweep_begin` prepares the output
//! folder, `sweep_case_lines` runs a chunk on a worker and gives its partial-file lines,
//! `sweep_finish` writes the final files, so its files equal `ftc sweep`'s byte for byte.

use std::path::{Path, PathBuf};

use ftc_core::run::SharedPrefix;
use ftc_core::sweep::Case;
use ftc_run::evaluate::{self, CampaignPlan};
use ftc_run::sweep::{self, column_name, Layout, Plan, Row, SweepPlan, TableFiles};
use ftc_run::NoProgress;
use pyo3::exceptions::{PyIndexError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

fn err(e: ftc_run::Error) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// The sweep's figure with the files, when this build has figures.
fn figures() -> &'static dyn ftc_run::Figures {
    #[cfg(feature = "figures")]
    return &ftc_figures::Plotters;
    #[cfg(not(feature = "figures"))]
    &ftc_run::NoFigures
}

/// Column names of results.parquet (the CSV's, with characters outside [A-Za-z0-9_] as `_`).
fn columns(l: &Layout) -> Vec<String> {
    let mut c = vec!["case".to_string()];
    c.extend(l.axes.iter().map(|a| column_name(a)));
    c.extend(["completed".to_string(), "t_end".to_string()]);
    c.extend(l.metrics.iter().map(|m| column_name(m)));
    c.push("error".into());
    c
}

fn row_dict<'py>(py: Python<'py>, names: &[String], r: &Row) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let mut n = names.iter();
    let mut put = |v: Py<PyAny>| -> PyResult<()> { d.set_item(n.next().map_or("?", |s| s.as_str()), v) };
    put(r.index.into_pyobject(py)?.into_any().unbind())?;
    for v in &r.values {
        put(v.into_pyobject(py)?.into_any().unbind())?;
    }
    put(r.completed.into_pyobject(py)?.into_any().unbind())?;
    put(r.t_end.into_pyobject(py)?.into_any().unbind())?;
    for v in &r.metrics {
        put(v.into_pyobject(py)?.into_any().unbind())?;
    }
    put(r.error.as_deref().into_pyobject(py)?.into_any().unbind())?;
    Ok(d)
}

/// A sweep file or a detection campaign: the two tables the sweep engine runs.
enum AnyPlan {
    Sweep(SweepPlan),
    Campaign(CampaignPlan),
}

macro_rules! each {
    ($self:ident, $p:ident => $e:expr) => {
        match $self {
            AnyPlan::Sweep($p) => $e,
            AnyPlan::Campaign($p) => $e,
        }
    };
}

impl Plan for AnyPlan {
    fn layout(&self) -> &Layout {
        each!(self, p => p.layout())
    }
    fn cases(&self) -> Result<Vec<Case>, ftc_run::Error> {
        each!(self, p => p.cases())
    }
    fn check(&self) -> Result<(), ftc_run::Error> {
        each!(self, p => p.check())
    }
    fn shared_prefix(&self, cases: &[&Case]) -> Option<SharedPrefix> {
        each!(self, p => p.shared_prefix(cases))
    }
    fn run_group(&self, prefix: Option<&SharedPrefix>, cases: &[&Case]) -> Vec<Row> {
        each!(self, p => p.run_group(prefix, cases))
    }
    fn files(&self) -> TableFiles {
        each!(self, p => p.files())
    }
    fn figure(&self, rows: &[Row], metric: Option<&str>, dir: &std::path::Path, figures: &dyn ftc_run::Figures) -> Result<(), ftc_run::Error> {
        each!(self, p => p.figure(rows, metric, dir, figures))
    }
}

/// `kind`: "sweep" (a sweep file) or "campaign" (a detection campaign).
fn loaded(spec_text: &str, label: &str, base_dir: &std::path::Path, kind: &str) -> PyResult<AnyPlan> {
    match kind {
        "sweep" => sweep::load_text(spec_text, label, base_dir).map(AnyPlan::Sweep).map_err(err),
        "campaign" => evaluate::load_text(spec_text, label, base_dir).map(AnyPlan::Campaign).map_err(err),
        other => Err(PyValueError::new_err(format!("kind '{other}': expected 'sweep' or 'campaign'"))),
    }
}

/// (column names, number of cases) of a sweep given as TOML text.
#[pyfunction]
#[pyo3(signature = (spec_text, base_dir=PathBuf::from("."), kind="sweep"))]
pub fn sweep_layout(spec_text: &str, base_dir: PathBuf, kind: &str) -> PyResult<(Vec<String>, usize)> {
    let l = loaded(spec_text, "<sweep>", &base_dir, kind)?;
    let n = l.cases().map_err(err)?.len();
    Ok((columns(l.layout()), n))
}

/// Runs the cases with these indices of a sweep (TOML text; `base_dir` is where its
/// `base_file` lives), in parallel without the GIL; one dict per case, keyed by the
/// results.parquet column names, in the order given.
#[pyfunction]
#[pyo3(signature = (spec_text, base_dir, indices, kind="sweep"))]
pub fn sweep_cases<'py>(py: Python<'py>, spec_text: &str, base_dir: PathBuf, indices: Vec<usize>, kind: &str) -> PyResult<Bound<'py, PyList>> {
    let l = loaded(spec_text, "<sweep>", &base_dir, kind)?;
    let rows = py.detach(|| sweep::run_cases(&l, &indices)).map_err(err)?;
    let names = columns(l.layout());
    PyList::new(py, rows.iter().map(|r| row_dict(py, &names, r)).collect::<PyResult<Vec<_>>>()?)
}

/// `ftc sweep FILE --out OUT [--resume]`: every file the CLI writes; returns the summary line.
#[pyfunction]
#[pyo3(signature = (file, out, resume=false))]
pub fn sweep_to_dir(py: Python<'_>, file: PathBuf, out: PathBuf, resume: bool) -> PyResult<String> {
    py.detach(|| sweep::run(sweep::Options { file: &file, out: &out, resume, shard: None, metric: None }, &NoProgress, figures())).map(|o| o.summary).map_err(err)
}

/// Prepares `out` as `ftc sweep --out OUT [--resume]` does; the indices of the cases still to
/// run, or None when `out` holds a finished sweep (and `resume` was asked).
#[pyfunction]
#[pyo3(signature = (spec_text, base_dir, out, resume=false, kind="sweep"))]
pub fn sweep_begin(spec_text: &str, base_dir: PathBuf, out: PathBuf, resume: bool, kind: &str) -> PyResult<Option<Vec<usize>>> {
    let l = loaded(spec_text, "<sweep>", &base_dir, kind)?;
    let n = l.cases().map_err(err)?.len();
    Ok(match sweep::begin(&l, &out, resume).map_err(err)? {
        sweep::Begun::Complete(_) => None,
        sweep::Begun::Partial(done) => Some((0..n).filter(|i| !done.contains_key(i)).collect()),
    })
}

/// Runs these cases one after the other without the GIL; (case index, its line of
/// cases.partial.csv, newline included) each, in the order given.
#[pyfunction]
#[pyo3(signature = (spec_text, base_dir, indices, kind="sweep"))]
pub fn sweep_case_lines(py: Python<'_>, spec_text: &str, base_dir: PathBuf, indices: Vec<usize>, kind: &str) -> PyResult<Vec<(usize, String)>> {
    let l = loaded(spec_text, "<sweep>", &base_dir, kind)?;
    py.detach(|| sweep::case_lines(&l, &indices)).map_err(err)
}

/// Ends a sweep whose cases.partial.csv in `out` holds every case: the CLI's results.csv,
/// results.parquet, figure and timing.json (`cases_run` in `seconds` on `threads`); returns
/// the summary line.
/// A campaign's report.json and report.md are written too.
#[pyfunction]
#[pyo3(signature = (spec_text, base_dir, out, cases_run, seconds, threads, kind="sweep"))]
#[allow(clippy::too_many_arguments)]
pub fn sweep_finish(py: Python<'_>, spec_text: &str, base_dir: PathBuf, out: PathBuf, cases_run: usize, seconds: f64, threads: usize, kind: &str) -> PyResult<String> {
    let l = loaded(spec_text, "<sweep>", &base_dir, kind)?;
    py.detach(|| {
        let rows = sweep::partial_rows(&l, &out)?;
        let done = sweep::complete(&l, &out, rows, None, sweep::Timing { cases_run, seconds, threads }, figures())?;
        if let AnyPlan::Campaign(c) = &l {
            evaluate::write_report(c, &done.rows, &out, figures())?;
        }
        Ok(done)
    })
    .map(|o| o.summary)
    .map_err(err)
}

/// `ftc evaluate FILE --out OUT [--resume]`: every file the CLI writes; returns the summary
/// line and report.json's text.
#[pyfunction]
#[pyo3(signature = (file, out, resume=false))]
pub fn evaluate_to_dir(py: Python<'_>, file: PathBuf, out: PathBuf, resume: bool) -> PyResult<(String, String)> {
    py.detach(|| {
        let done = evaluate::run(evaluate::Options { file: &file, out: &out, resume, shard: None }, &NoProgress, figures())?;
        let report = std::fs::read_to_string(out.join("report.json")).map_err(ftc_run::Error::io("read", &out.join("report.json")))?;
        Ok((done.summary, report))
    })
    .map_err(err)
}

/// `ftc evaluate FILE --show-run INDEX`: run INDEX of a campaign, drawn again, as a scenario
/// (its motion, mismatch, noise seed and faults); `ftc.run` of it gives the campaign row's run.
#[pyfunction]
pub fn campaign_run(file: PathBuf, index: usize) -> PyResult<crate::scenario::Scenario> {
    let plan = evaluate::load(&file).map_err(err)?;
    let inner = plan.run_scenario(index).map_err(|e| PyIndexError::new_err(format!("campaign_run: index {e}")))?;
    let base_dir = file.parent().map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    Ok(crate::scenario::Scenario { inner, base_dir })
}
