//! `ftc sweep FILE --out DIR`: every case of a sweep in parallel, results as CSV and Parquet,
//! resumable, shardable across machines; `ftc sweep-merge` joins the shards.

mod parquet_out;
mod plot;
mod table;

pub use parquet_out::column_name;
pub use table::{Layout, Row};

use std::collections::BTreeMap;
use std::fs::{self, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use ftc_core::lanes::LANES;
use ftc_core::scenario::{RunSpec, Scenario};
use ftc_core::sweep::{apply, value_at, Case, SweepMode, SweepSpec};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;

use crate::{runner, scenario_file};

const PARTIAL: &str = "cases.partial.csv";
const RESULTS: &str = "results.csv";

/// `I/N`: this machine runs the cases whose index modulo N is I.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

pub fn parse_shard(s: &str) -> Result<Shard, String> {
    let (i, n) = s.split_once('/').ok_or_else(|| format!("--shard '{s}': expected I/N, e.g. 0/4"))?;
    let (index, count): (usize, usize) = (i.trim().parse().map_err(|_| format!("--shard '{s}': I must be a number"))?, n.trim().parse().map_err(|_| format!("--shard '{s}': N must be a number"))?);
    if count == 0 || index >= count {
        return Err(format!("--shard '{s}': need 0 <= I < N"));
    }
    Ok(Shard { index, count })
}

/// A sweep file read and checked: its cases, base scenario and result columns.
pub struct Loaded {
    pub spec: SweepSpec,
    /// Folder that robot files of the base scenario are relative to.
    base_dir: PathBuf,
    base: Scenario,
    run: RunSpec,
    pub layout: Layout,
}

pub fn load(file: &Path) -> Result<Loaded, String> {
    let text = scenario_file::read_text(file, "sweep")?;
    load_text(&text, &file.display().to_string(), file.parent().unwrap_or(Path::new(".")))
}

/// A sweep from its TOML text; `label` names it in messages, `dir` is the folder a
/// `base_file` is relative to.
pub fn load_text(text: &str, label: &str, dir: &Path) -> Result<Loaded, String> {
    let spec: SweepSpec = toml::from_str(text).map_err(|e| format!("{label}: {e}"))?;
    let (base, base_dir) = match (&spec.base, &spec.base_file) {
        (Some(name), None) => (runner::builtin_scenario(name).map_err(|e| format!("{label}: base: {e}"))?, PathBuf::from(".")),
        (None, Some(f)) => {
            let path = dir.join(f);
            (scenario_file::load(&path)?, path.parent().unwrap_or(dir).to_path_buf())
        }
        _ => return Err(format!("{label}: give exactly one of `base` (a built-in scenario) or `base_file`")),
    };
    base.validate().map_err(|e| e.to_string())?;
    let run = RunSpec::of(&base);
    let observers = run.observer.iter().chain(&run.monitors).cloned().collect();
    let layout = Layout::new(spec.axes.iter().map(|a| a.path.clone()).collect(), base.dof(), base.windows.len(), observers);
    Ok(Loaded { spec, base_dir, base, run, layout })
}

/// The start these cases share, run once for all of them: their scenarios differ only in
/// faults, so every sample before the first onset that differs is the same in each
/// (`Scenario::shared_until`). None if they share nothing.
pub fn shared_prefix(l: &Loaded, cases: &[&Case]) -> Option<runner::SharedPrefix> {
    let scenarios: Vec<Scenario> = cases.iter().filter_map(|c| apply(&l.base, &l.spec.axes, c).ok()).collect();
    let first = scenarios.first()?;
    let until = scenarios.iter().try_fold(f64::INFINITY, |m, s| first.shared_until(s).map(|t| m.min(t)))?;
    let samples = first.timing.samples_before(until);
    if samples == 0 {
        return None;
    }
    let spec = RunSpec { scenario: first.name.clone(), ..l.run.clone() };
    runner::SharedPrefix::new(&runner::Job { spec, scenario: first.clone(), base_dir: l.base_dir.clone() }, samples)
}

/// Cases run together, in lockstep ([`runner::metrics_of_lanes`]), continued from `prefix` if
/// given (from [`shared_prefix`] of cases including these); one row per case in their order,
/// each what it gives alone. Never fails: a case that cannot be built or run is a row with its
/// error.
pub fn run_group(l: &Loaded, prefix: Option<&runner::SharedPrefix>, cases: &[&Case]) -> Vec<Row> {
    let empty = |case: &Case, error: String| Row { index: case.index, values: case.values.clone(), completed: None, t_end: None, metrics: vec![None; l.layout.metrics.len()], error: Some(error) };
    let scenarios: Vec<Result<Scenario, String>> = cases.iter().map(|c| apply(&l.base, &l.spec.axes, c)).collect();
    let jobs: Vec<runner::Job> = scenarios
        .iter()
        .filter_map(|s| s.as_ref().ok())
        .map(|scenario| runner::Job { spec: RunSpec { scenario: scenario.name.clone(), ..l.run.clone() }, scenario: scenario.clone(), base_dir: l.base_dir.clone() })
        .collect();
    let mut metrics = runner::metrics_of_lanes(&jobs, prefix).into_iter();
    cases
        .iter()
        .zip(scenarios)
        .map(|(case, s)| match s.and_then(|_| metrics.next().unwrap_or_else(|| Err("internal: a case returned no metrics".into()))) {
            Ok(m) => Row { index: case.index, values: case.values.clone(), completed: Some(m.completed), t_end: Some(m.t_end), metrics: l.layout.metric_values(&m), error: m.stop.as_ref().map(|s| s.message.clone()) },
            Err(e) => empty(case, e),
        })
        .collect()
}

fn pick(l: &Loaded, indices: &[usize]) -> Result<Vec<Case>, String> {
    let cases = l.spec.cases().map_err(|e| e.to_string())?;
    indices.iter().map(|&i| cases.get(i).cloned().ok_or_else(|| format!("case {i} does not exist; the sweep has {} cases (0..{})", cases.len(), cases.len()))).collect()
}

/// Cases per lockstep group when `n` cases share this machine's threads: LANES, unless that
/// would leave threads without a group (4 cases on 2 threads run as 2 + 2, not 4 + 0).
fn group_size(n: usize) -> usize {
    n.div_ceil(rayon::current_num_threads().max(1)).clamp(1, LANES)
}

/// The cases with these indices, in parallel, in the order given.
pub fn run_cases(l: &Loaded, indices: &[usize]) -> Result<Vec<Row>, String> {
    let cases = pick(l, indices)?;
    let prefix = shared_prefix(l, &cases.iter().collect::<Vec<_>>());
    let refs: Vec<&Case> = cases.iter().collect();
    Ok(refs.par_chunks(group_size(refs.len())).flat_map_iter(|g| run_group(l, prefix.as_ref(), g)).collect())
}

/// The partial-file lines of the cases with these indices, one after the other on this
/// thread: the task of a distributed executor, whose scheduler already keeps each core busy.
pub fn case_lines(l: &Loaded, indices: &[usize]) -> Result<Vec<(usize, String)>, String> {
    let cases = pick(l, indices)?;
    let prefix = shared_prefix(l, &cases.iter().collect::<Vec<_>>());
    let refs: Vec<&Case> = cases.iter().collect();
    Ok(refs.chunks(LANES).flat_map(|g| group_lines(l, prefix.as_ref(), g)).map(|(row, line)| (row.index, line)).collect())
}

/// Rows of a partial or results file; lines cut short by an interruption are dropped.
fn read_rows(layout: &Layout, path: &Path) -> Result<BTreeMap<usize, Row>, String> {
    let text = fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let mut lines = text.split_inclusive('\n');
    match lines.next() {
        Some(h) if h.trim_end() == layout.header() => {}
        _ => return Err(format!("{} was written by a different sweep (its header differs); use another --out", path.display())),
    }
    Ok(lines.filter(|l| l.ends_with('\n')).filter_map(|l| layout.parse(l.trim_end())).map(|r| (r.index, r)).collect())
}

fn write_results(layout: &Layout, rows: &[Row], out: &Path) -> Result<(), String> {
    let mut text = layout.header();
    text.push('\n');
    for r in rows {
        text.push_str(&layout.format(r));
        text.push('\n');
    }
    let csv = out.join(RESULTS);
    fs::write(&csv, text).map_err(|e| format!("cannot write {}: {e}", csv.display()))?;
    parquet_out::write(layout, rows, &out.join("results.parquet"))
}

pub struct Options<'a> {
    pub file: &'a Path,
    pub out: &'a Path,
    pub resume: bool,
    pub shard: Option<Shard>,
    pub metric: Option<String>,
}

/// What a finished sweep leaves: every row in case order, and the line the CLI prints.
pub struct Outcome {
    pub rows: Vec<Row>,
    pub summary: String,
}

/// Runs the cases not done yet, writes results.csv, results.parquet, the figure, timing.json.
pub fn run(o: Options) -> Result<Outcome, String> {
    let l = load(o.file)?;
    let mut cases = l.spec.cases().map_err(|e| format!("{}: {e}", o.file.display()))?;
    if let Some(s) = o.shard {
        cases.retain(|c| c.index % s.count == s.index);
    }
    let done = match begin(&l, o.out, o.resume)? {
        Begun::Complete(rows) => return Ok(Outcome { rows, summary: format!("sweep already complete in {}", o.out.display()) }),
        Begun::Partial(done) => done,
    };
    let partial = o.out.join(PARTIAL);
    let todo: Vec<&Case> = cases.iter().filter(|c| !done.contains_key(&c.index)).collect();
    let bar = ProgressBar::new(cases.len() as u64).with_position((cases.len() - todo.len()) as u64);
    bar.set_style(ProgressStyle::with_template("{bar:40} {pos}/{len} cases, {per_sec}, ETA {eta}").unwrap_or_else(|_| ProgressStyle::default_bar()));
    let sink = Mutex::new(OpenOptions::new().append(true).open(&partial).map_err(|e| format!("cannot append to {}: {e}", partial.display()))?);
    let start = Instant::now();
    let prefix = shared_prefix(&l, &todo);
    let fresh: Vec<Row> = todo
        .par_chunks(group_size(todo.len()))
        .flat_map_iter(|g| {
            let done = group_lines(&l, prefix.as_ref(), g);
            if let Ok(mut f) = sink.lock() {
                // A failed append only costs a re-run of these cases on --resume.
                let text: String = done.iter().map(|(_, line)| line.as_str()).collect();
                let _ = f.write_all(text.as_bytes()).and_then(|_| f.flush());
            }
            bar.inc(done.len() as u64);
            done.into_iter().map(|(row, _)| row)
        })
        .collect();
    bar.finish_and_clear();
    let seconds = start.elapsed().as_secs_f64();
    let rows: Vec<Row> = done.into_values().chain(fresh).collect();
    complete(&l, o.out, rows, o.metric.as_deref(), Timing { cases_run: todo.len(), seconds, threads: rayon::current_num_threads() })
}

/// Every axis names a number of the base scenario: a mistyped key path fails the sweep before
/// any case runs, rather than as an error row in every case.
pub fn check_axes(l: &Loaded) -> Result<(), String> {
    let mut tree = toml::Value::try_from(&l.base).map_err(|e| e.to_string())?;
    for a in &l.spec.axes {
        match value_at(&mut tree, &a.path).map_err(|e| format!("axis '{}': {e}", a.path))? {
            toml::Value::Float(_) | toml::Value::Integer(_) => {}
            other => return Err(format!("axis '{}': the base scenario holds {} there, not a number", a.path, other.type_str())),
        }
    }
    Ok(())
}

/// What `out` holds of a sweep when it starts.
pub enum Begun {
    /// results.csv of a finished sweep (and `resume` was asked): nothing to run.
    Complete(Vec<Row>),
    /// The rows already in cases.partial.csv (none for a fresh sweep), by case index; the file
    /// now holds exactly them, ready for appends.
    Partial(BTreeMap<usize, Row>),
}

/// Prepares `out` for a sweep, as `ftc sweep` does: refuses an unfinished sweep without
/// `resume`, and rewrites the partial file with only whole rows, so appends after a torn line
/// stay parseable. Other executors (the Python package's Dask sweep) start here too, so their
/// partial file is one the CLI's `--resume` completes, and the other way round.
pub fn begin(l: &Loaded, out: &Path, resume: bool) -> Result<Begun, String> {
    check_axes(l)?;
    crate::output::prepare_dir(out).map_err(|e| e.to_string())?;
    let partial = out.join(PARTIAL);
    let done = if partial.exists() {
        if !resume {
            return Err(format!("{} holds an unfinished sweep; add --resume to complete it, or choose another --out", out.display()));
        }
        read_rows(&l.layout, &partial)?
    } else {
        if resume && out.join(RESULTS).exists() {
            return Ok(Begun::Complete(read_rows(&l.layout, &out.join(RESULTS))?.into_values().collect()));
        }
        BTreeMap::new()
    };
    let mut head = l.layout.header();
    head.push('\n');
    for r in done.values() {
        head.push_str(&l.layout.format(r));
        head.push('\n');
    }
    fs::write(&partial, head).map_err(|e| format!("cannot write {}: {e}", partial.display()))?;
    Ok(Begun::Partial(done))
}

/// Runs cases together; per case its row as the table will hold it (read back from its
/// partial-file line, so a fresh row equals a resumed one even where the error text was
/// cleaned of separators) and that line, newline included.
pub fn group_lines(l: &Loaded, prefix: Option<&runner::SharedPrefix>, cases: &[&Case]) -> Vec<(Row, String)> {
    run_group(l, prefix, cases)
        .into_iter()
        .map(|row| {
            let line = l.layout.format(&row);
            let row = l.layout.parse(&line).unwrap_or(row);
            (row, line + "\n")
        })
        .collect()
}

/// How long the cases run by this executor took, for timing.json.
pub struct Timing {
    pub cases_run: usize,
    pub seconds: f64,
    /// Threads of the CLI, worker threads of a cluster.
    pub threads: usize,
}

/// The rows of the partial file in `out`, checked to cover every case of the sweep.
pub fn partial_rows(l: &Loaded, out: &Path) -> Result<Vec<Row>, String> {
    let rows = read_rows(&l.layout, &out.join(PARTIAL))?;
    let n = l.spec.cases().map_err(|e| e.to_string())?.len();
    let missing: Vec<usize> = (0..n).filter(|i| !rows.contains_key(i)).collect();
    if !missing.is_empty() {
        return Err(format!("{}: {} of {n} cases have no row yet (first: case {}); run the missing ones (--resume) before finishing", out.join(PARTIAL).display(), missing.len(), missing[0]));
    }
    Ok(rows.into_values().collect())
}

/// Ends a sweep: results.csv, results.parquet, the figure and timing.json from every row,
/// then removes the partial file; returns the outcome with the CLI's summary line.
pub fn complete(l: &Loaded, out: &Path, mut rows: Vec<Row>, metric: Option<&str>, t: Timing) -> Result<Outcome, String> {
    rows.sort_by_key(|r| r.index);
    finish(&l.layout, &rows, out, metric, l.spec.mode == SweepMode::Grid)?;
    let partial = out.join(PARTIAL);
    fs::remove_file(&partial).map_err(|e| format!("cannot remove {}: {e}", partial.display()))?;
    let failed = rows.iter().filter(|r| r.completed != Some(true)).count();
    let rate = t.cases_run as f64 / t.seconds.max(1e-9);
    let timing = serde_json::json!({"schema": 1, "cases_run": t.cases_run, "seconds": t.seconds, "cases_per_second": rate, "threads": t.threads});
    fs::write(out.join("timing.json"), timing.to_string() + "\n").map_err(|e| e.to_string())?;
    let summary = format!("{} cases ({} run now in {:.1} s, {:.1} cases/s), {} did not complete; wrote {}", rows.len(), t.cases_run, t.seconds, rate, failed, out.join(RESULTS).display());
    Ok(Outcome { rows, summary })
}

fn finish(layout: &Layout, rows: &[Row], out: &Path, metric: Option<&str>, grid: bool) -> Result<(), String> {
    write_results(layout, rows, out)?;
    let default = format!("tracking_rms_mean_w{}", layout.metrics.iter().filter(|m| m.starts_with("tracking_rms_mean_w")).count());
    plot::render(layout, rows, metric.unwrap_or(&default), grid, &out.join("figures"))?;
    Ok(())
}

/// Joins the results of shards (or of any sweeps of the same file) into one table.
pub fn merge(file: &Path, inputs: &[PathBuf], out: &Path, metric: Option<&str>) -> Result<(), String> {
    let l = load(file)?;
    crate::output::prepare_dir(out).map_err(|e| e.to_string())?;
    let mut all: BTreeMap<usize, Row> = BTreeMap::new();
    for d in inputs {
        for (i, r) in read_rows(&l.layout, &d.join(RESULTS))? {
            if let Some(prev) = all.get(&i) {
                if prev != &r {
                    return Err(format!("case {i} differs between inputs ({}); they are not shards of one sweep", d.display()));
                }
            }
            all.insert(i, r);
        }
    }
    let rows: Vec<Row> = all.into_values().collect();
    finish(&l.layout, &rows, out, metric, l.spec.mode == SweepMode::Grid)?;
    println!("merged {} cases into {}", rows.len(), out.join(RESULTS).display());
    Ok(())
}
