//! Sweeps: every case of a sweep file in parallel, results as CSV (and Parquet with the
//! `parquet` feature), resumable, shardable across machines, and the shards joined again.
//! Cases run in lockstep groups continued from the start they share. A distributed executor
//! (the Python package's Dask sweep) goes through the same steps: [`begin`], [`case_lines`],
//! [`partial_rows`] and [`complete`].

#[cfg(feature = "parquet")]
mod parquet;
mod table;

pub use table::{column_name, Layout, Row};

use std::collections::BTreeMap;
use std::fs::{self, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use ftc_core::lanes::LANES;
use ftc_core::run::SharedPrefix;
use ftc_core::scenario::{RunSpec, Scenario};
use ftc_core::sweep::{apply, value_at, Case, SweepMode, SweepSpec};
use rayon::prelude::*;

use crate::jobs::{self, Job};
use crate::{output, scenario_file, Error, Figures, Progress};

const PARTIAL: &str = "cases.partial.csv";
const RESULTS: &str = "results";

/// `I/N`: this machine runs the cases whose index modulo N is I.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// I, in 0..N.
    pub index: usize,
    /// N, the number of shards.
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = Error;

    /// `I/N`, as `--shard` takes it.
    fn from_str(s: &str) -> Result<Shard, Error> {
        let bad = |why: &str| Error::Input(format!("--shard '{s}': {why}"));
        let (i, n) = s.split_once('/').ok_or_else(|| bad("expected I/N, e.g. 0/4"))?;
        let (index, count): (usize, usize) = (i.trim().parse().map_err(|_| bad("I must be a number"))?, n.trim().parse().map_err(|_| bad("N must be a number"))?);
        if count == 0 || index >= count {
            return Err(bad("need 0 <= I < N"));
        }
        Ok(Shard { index, count })
    }
}

/// What the sweep engine runs: cases, each a row of one table, run in lockstep groups from a
/// shared start, resumable, shardable and mergeable. A sweep file is one ([`SweepPlan`]), a
/// detection campaign another (`crate::evaluate`); the engine knows them only through this.
pub trait Plan: Sync {
    /// The table's columns.
    fn layout(&self) -> &Layout;
    /// Every case, in index order.
    fn cases(&self) -> Result<Vec<Case>, Error>;
    /// What must hold before any case runs (a mistyped key path fails the whole run, not
    /// every case).
    fn check(&self) -> Result<(), Error>;
    /// The start these cases share, run once for all of them; None if they share nothing.
    fn shared_prefix(&self, cases: &[&Case]) -> Option<SharedPrefix>;
    /// Cases run together, continued from `prefix` if given; one row per case in their order,
    /// each what it gives alone. Never fails: a case that cannot be built or run is a row with
    /// its error.
    fn run_group(&self, prefix: Option<&SharedPrefix>, cases: &[&Case]) -> Vec<Row>;
    /// Cases with equal keys run best together: a lockstep group of cases on one plant model
    /// integrates in SIMD lanes, a mixed group one case after the other. Cases are grouped
    /// by key (in index order within a key); the rows are the same bits in any grouping.
    fn lockstep_key(&self, _case: &Case) -> u64 {
        0
    }
    /// Its file names and what messages call it.
    fn files(&self) -> TableFiles;
    /// The table's figure, in `dir`.
    fn figure(&self, rows: &[Row], metric: Option<&str>, dir: &Path, figures: &dyn Figures) -> Result<(), Error>;
}

/// What a plan's files are called, and what messages call the plan.
#[derive(Clone, Copy, Debug)]
pub struct TableFiles {
    /// The table's stem: `results` gives results.csv and results.parquet.
    pub stem: &'static str,
    /// The partial file of an unfinished run.
    pub partial: &'static str,
    /// `sweep`, `campaign`.
    pub noun: &'static str,
}

/// A sweep file read and checked: its cases, base scenario and result columns.
pub struct SweepPlan {
    /// The sweep file.
    pub spec: SweepSpec,
    /// Folder that robot files of the base scenario are relative to.
    base_dir: PathBuf,
    base: Scenario,
    run: RunSpec,
    /// The result table's columns.
    pub layout: Layout,
}

/// The sweep file at `file`.
pub fn load(file: &Path) -> Result<SweepPlan, Error> {
    let text = ftc_dynamics::read_text(file, "sweep")?;
    load_text(&text, &file.display().to_string(), file.parent().unwrap_or(Path::new(".")))
}

/// A sweep from its TOML text; `label` names it in messages, `dir` is the folder a
/// `base_file` is relative to.
pub fn load_text(text: &str, label: &str, dir: &Path) -> Result<SweepPlan, Error> {
    let spec: SweepSpec = toml::from_str(text).map_err(|e| Error::Input(format!("{label}: {e}")))?;
    let (base, base_dir) = match (&spec.base, &spec.base_file) {
        (Some(name), None) => (jobs::builtin_scenario(name).map_err(|e| Error::Input(format!("{label}: base: {e}")))?, PathBuf::from(".")),
        (None, Some(f)) => {
            let path = dir.join(f);
            (scenario_file::load_scenario(&path)?, path.parent().unwrap_or(dir).to_path_buf())
        }
        _ => return Err(Error::Input(format!("{label}: give exactly one of `base` (a built-in scenario) or `base_file`"))),
    };
    base.validate()?;
    let run = RunSpec::of(&base);
    let observers = run.observer.iter().chain(&run.monitors).cloned().collect();
    let layout = Layout::new(spec.axes.iter().map(|a| a.path.clone()).collect(), base.dof(), base.windows.len(), observers);
    Ok(SweepPlan { spec, base_dir, base, run, layout })
}

impl Plan for SweepPlan {
    fn layout(&self) -> &Layout {
        &self.layout
    }

    fn cases(&self) -> Result<Vec<Case>, Error> {
        self.spec.cases().map_err(|error| Error::SweepSpec { context: String::new(), error })
    }

    fn check(&self) -> Result<(), Error> {
        check_axes(self)
    }

    fn shared_prefix(&self, cases: &[&Case]) -> Option<SharedPrefix> {
        sweep_prefix(self, cases)
    }

    fn run_group(&self, prefix: Option<&SharedPrefix>, cases: &[&Case]) -> Vec<Row> {
        sweep_group(self, prefix, cases)
    }

    fn files(&self) -> TableFiles {
        TableFiles { stem: RESULTS, partial: PARTIAL, noun: "sweep" }
    }

    fn figure(&self, rows: &[Row], metric: Option<&str>, dir: &Path, figures: &dyn Figures) -> Result<(), Error> {
        let default = format!("tracking_rms_mean_w{}", self.layout.metrics.iter().filter(|m| m.starts_with("tracking_rms_mean_w")).count());
        figures.sweep(&self.layout, rows, metric.unwrap_or(&default), self.spec.mode == SweepMode::Grid, dir).map_err(Error::Figure)
    }
}

/// The start these cases share, run once for all of them: their scenarios differ only in
/// faults, so every sample before the first onset that differs is the same in each
/// (`Scenario::shared_until`). None if they share nothing.
fn sweep_prefix(l: &SweepPlan, cases: &[&Case]) -> Option<SharedPrefix> {
    let scenarios: Vec<Scenario> = cases.iter().filter_map(|c| apply(&l.base, &l.spec.axes, c).ok()).collect();
    let first = scenarios.first()?;
    let until = scenarios.iter().try_fold(f64::INFINITY, |m, s| first.shared_until(s).map(|t| m.min(t)))?;
    let samples = first.timing.samples_before(until);
    if samples == 0 {
        return None;
    }
    let spec = RunSpec { scenario: first.name.clone(), ..l.run.clone() };
    jobs::shared_prefix(&Job { spec, scenario: first.clone(), base_dir: l.base_dir.clone() }, samples)
}

/// Cases run together, in lockstep ([`jobs::metrics_lockstep`]), continued from `prefix` if
/// given (from [`Plan::shared_prefix`] of cases including these).
fn sweep_group(l: &SweepPlan, prefix: Option<&SharedPrefix>, cases: &[&Case]) -> Vec<Row> {
    let empty = |case: &Case, error: String| Row { index: case.index, values: case.values.clone(), completed: None, t_end: None, metrics: vec![None; l.layout.metrics.len()], error: Some(error) };
    let scenarios: Vec<Result<Scenario, String>> = cases.iter().map(|c| apply(&l.base, &l.spec.axes, c).map_err(|e| e.to_string())).collect();
    let jobs: Vec<Job> = scenarios
        .iter()
        .filter_map(|s| s.as_ref().ok())
        .map(|scenario| Job { spec: RunSpec { scenario: scenario.name.clone(), ..l.run.clone() }, scenario: scenario.clone(), base_dir: l.base_dir.clone() })
        .collect();
    let mut metrics = jobs::metrics_lockstep(&jobs, prefix).into_iter();
    cases
        .iter()
        .zip(scenarios)
        .map(|(case, s)| match s.and_then(|_| metrics.next().unwrap_or_else(|| Err(Error::Input("internal: a case returned no metrics".into()))).map_err(|e| e.to_string())) {
            Ok(m) => Row { index: case.index, values: case.values.clone(), completed: Some(m.completed), t_end: Some(m.t_end), metrics: l.layout.metric_values(&m), error: m.stop.as_ref().map(|s| s.message.clone()) },
            Err(e) => empty(case, e),
        })
        .collect()
}

fn pick(l: &impl Plan, indices: &[usize]) -> Result<Vec<Case>, Error> {
    let cases = l.cases()?;
    indices.iter().map(|&i| cases.get(i).cloned().ok_or_else(|| Error::Input(format!("case {i} does not exist; the sweep has {} cases (0..{})", cases.len(), cases.len())))).collect()
}

/// Cases per lockstep group when `n` cases share this machine's threads: LANES, unless that
/// would leave threads without a group (4 cases on 2 threads run as 2 + 2, not 4 + 0).
pub(crate) fn group_size(n: usize) -> usize {
    n.div_ceil(rayon::current_num_threads().max(1)).clamp(1, LANES)
}

/// `cases` in the order they run: by [`Plan::lockstep_key`], stable.
fn lockstep_order<'a>(l: &impl Plan, mut cases: Vec<&'a Case>) -> Vec<&'a Case> {
    cases.sort_by_cached_key(|c| l.lockstep_key(c));
    cases
}

/// The cases with these indices, in parallel, in the order given.
pub fn run_cases(l: &impl Plan, indices: &[usize]) -> Result<Vec<Row>, Error> {
    let cases = pick(l, indices)?;
    let prefix = l.shared_prefix(&cases.iter().collect::<Vec<_>>());
    let refs = lockstep_order(l, cases.iter().collect());
    let rows: BTreeMap<usize, Row> = refs.par_chunks(group_size(refs.len())).flat_map_iter(|g| l.run_group(prefix.as_ref(), g)).map(|r| (r.index, r)).collect();
    Ok(cases.iter().filter_map(|c| rows.get(&c.index).cloned()).collect())
}

/// The partial-file lines of the cases with these indices, one after the other on this
/// thread: the task of a distributed executor, whose scheduler already keeps each core busy.
pub fn case_lines(l: &impl Plan, indices: &[usize]) -> Result<Vec<(usize, String)>, Error> {
    let cases = pick(l, indices)?;
    let prefix = l.shared_prefix(&cases.iter().collect::<Vec<_>>());
    let refs = lockstep_order(l, cases.iter().collect());
    Ok(refs.chunks(LANES).flat_map(|g| group_lines(l, prefix.as_ref(), g)).map(|(row, line)| (row.index, line)).collect())
}

/// Rows of a partial or results file; lines cut short by an interruption are dropped.
fn read_rows(layout: &Layout, path: &Path) -> Result<BTreeMap<usize, Row>, Error> {
    let text = fs::read_to_string(path).map_err(Error::io("read", path))?;
    let mut lines = text.split_inclusive('\n');
    match lines.next() {
        Some(h) if h.trim_end() == layout.header() => {}
        _ => return Err(Error::Table(format!("{} was written by a different sweep (its header differs); use another --out", path.display()))),
    }
    Ok(lines.filter(|l| l.ends_with('\n')).filter_map(|l| layout.parse(l.trim_end())).map(|r| (r.index, r)).collect())
}

fn write_results(layout: &Layout, stem: &str, rows: &[Row], out: &Path) -> Result<(), Error> {
    let mut text = layout.header();
    text.push('\n');
    for r in rows {
        text.push_str(&layout.format(r));
        text.push('\n');
    }
    let csv = out.join(format!("{stem}.csv"));
    fs::write(&csv, text).map_err(Error::io("write", &csv))?;
    #[cfg(feature = "parquet")]
    parquet::write(layout, rows, &out.join(format!("{stem}.parquet")))?;
    Ok(())
}

/// What `ftc sweep` is asked to do.
pub struct Options<'a> {
    /// The sweep file.
    pub file: &'a Path,
    /// The output folder.
    pub out: &'a Path,
    /// Complete an interrupted sweep in `out`, keeping the cases it finished.
    pub resume: bool,
    /// Run only one shard of the cases.
    pub shard: Option<Shard>,
    /// Column the figure plots (default: tracking_rms_mean of the last window).
    pub metric: Option<String>,
}

/// What a finished sweep leaves: every row in case order, and the line the CLI prints.
pub struct Finished {
    /// Every row, in case order.
    pub rows: Vec<Row>,
    /// One line saying what was done and where it was written.
    pub summary: String,
}

/// Runs the cases not done yet, reporting each group to `progress`, then writes results.csv,
/// results.parquet, the figure (through `figures`) and timing.json.
pub fn run(o: Options, progress: &dyn Progress, figures: &dyn Figures) -> Result<Finished, Error> {
    let l = load(o.file)?;
    l.spec.cases().map_err(|error| Error::SweepSpec { context: format!("{}: ", o.file.display()), error })?;
    run_plan(&l, o.out, o.resume, o.shard, o.metric.as_deref(), progress, figures)
}

/// Runs the cases of `l` (those of `shard`, if given) not done yet in `out`, reporting each
/// group to `progress`, then writes the table, its figure and timing.json.
pub fn run_plan(l: &impl Plan, out: &Path, resume: bool, shard: Option<Shard>, metric: Option<&str>, progress: &dyn Progress, figures: &dyn Figures) -> Result<Finished, Error> {
    let mut cases = l.cases()?;
    if let Some(s) = shard {
        cases.retain(|c| c.index % s.count == s.index);
    }
    let done = match begin(l, out, resume)? {
        Begun::Complete(rows) => return Ok(Finished { rows, summary: format!("{} already complete in {}", l.files().noun, out.display()) }),
        Begun::Partial(done) => done,
    };
    let partial = out.join(l.files().partial);
    let todo = lockstep_order(l, cases.iter().filter(|c| !done.contains_key(&c.index)).collect());
    progress.start(cases.len(), cases.len() - todo.len());
    let sink = Mutex::new(OpenOptions::new().append(true).open(&partial).map_err(Error::io("append to", &partial))?);
    let start = Instant::now();
    let prefix = l.shared_prefix(&todo);
    let fresh: Vec<Row> = todo
        .par_chunks(group_size(todo.len()))
        .flat_map_iter(|g| {
            let done = group_lines(l, prefix.as_ref(), g);
            if let Ok(mut f) = sink.lock() {
                // A failed append only costs a re-run of these cases on --resume.
                let text: String = done.iter().map(|(_, line)| line.as_str()).collect();
                let _ = f.write_all(text.as_bytes()).and_then(|_| f.flush());
            }
            progress.advance(done.len());
            done.into_iter().map(|(row, _)| row)
        })
        .collect();
    progress.finish();
    let seconds = start.elapsed().as_secs_f64();
    let rows: Vec<Row> = done.into_values().chain(fresh).collect();
    complete(l, out, rows, metric, Timing { cases_run: todo.len(), seconds, threads: rayon::current_num_threads() }, figures)
}

/// Every axis names a number of the base scenario: a mistyped key path fails the sweep before
/// any case runs, rather than as an error row in every case.
pub fn check_axes(l: &SweepPlan) -> Result<(), Error> {
    let mut tree = toml::Value::try_from(&l.base).map_err(|e| Error::Input(e.to_string()))?;
    for a in &l.spec.axes {
        match value_at(&mut tree, &a.path).map_err(|e| Error::Input(format!("axis '{}': {e}", a.path)))? {
            toml::Value::Float(_) | toml::Value::Integer(_) => {}
            other => return Err(Error::Input(format!("axis '{}': the base scenario holds {} there, not a number", a.path, other.type_str()))),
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
pub fn begin(l: &impl Plan, out: &Path, resume: bool) -> Result<Begun, Error> {
    l.check()?;
    output::prepare_dir(out)?;
    let TableFiles { stem, partial, noun } = l.files();
    let partial = out.join(partial);
    let layout = l.layout();
    let done = if partial.exists() {
        if !resume {
            return Err(Error::Input(format!("{} holds an unfinished {noun}; add --resume to complete it, or choose another --out", out.display())));
        }
        read_rows(layout, &partial)?
    } else {
        let table = out.join(format!("{stem}.csv"));
        if resume && table.exists() {
            return Ok(Begun::Complete(read_rows(layout, &table)?.into_values().collect()));
        }
        BTreeMap::new()
    };
    let mut head = layout.header();
    head.push('\n');
    for r in done.values() {
        head.push_str(&layout.format(r));
        head.push('\n');
    }
    fs::write(&partial, head).map_err(Error::io("write", &partial))?;
    Ok(Begun::Partial(done))
}

/// Runs cases together; per case its row as the table will hold it (read back from its
/// partial-file line, so a fresh row equals a resumed one even where the error text was
/// cleaned of separators) and that line, newline included.
pub fn group_lines(l: &impl Plan, prefix: Option<&SharedPrefix>, cases: &[&Case]) -> Vec<(Row, String)> {
    let layout = l.layout();
    l.run_group(prefix, cases)
        .into_iter()
        .map(|row| {
            let line = layout.format(&row);
            let row = layout.parse(&line).unwrap_or(row);
            (row, line + "\n")
        })
        .collect()
}

/// How long the cases run by this executor took, for timing.json.
pub struct Timing {
    /// Cases this executor ran (not those resumed from a partial file).
    pub cases_run: usize,
    /// Wall-clock time they took, s.
    pub seconds: f64,
    /// Threads of the CLI, worker threads of a cluster.
    pub threads: usize,
}

/// The rows of the partial file in `out`, checked to cover every case of the sweep.
pub fn partial_rows(l: &impl Plan, out: &Path) -> Result<Vec<Row>, Error> {
    let path = out.join(l.files().partial);
    let rows = read_rows(l.layout(), &path)?;
    let n = l.cases()?.len();
    let missing: Vec<usize> = (0..n).filter(|i| !rows.contains_key(i)).collect();
    if !missing.is_empty() {
        return Err(Error::Table(format!("{}: {} of {n} cases have no row yet (first: case {}); run the missing ones (--resume) before finishing", path.display(), missing.len(), missing[0])));
    }
    Ok(rows.into_values().collect())
}

/// Ends a sweep: results.csv, results.parquet, the figure and timing.json from every row,
/// then removes the partial file; returns the rows with the CLI's summary line.
pub fn complete(l: &impl Plan, out: &Path, mut rows: Vec<Row>, metric: Option<&str>, t: Timing, figures: &dyn Figures) -> Result<Finished, Error> {
    rows.sort_by_key(|r| r.index);
    write_table(l, &rows, out, metric, figures)?;
    let partial = out.join(l.files().partial);
    fs::remove_file(&partial).map_err(Error::io("remove", &partial))?;
    let failed = rows.iter().filter(|r| r.completed != Some(true)).count();
    let rate = t.cases_run as f64 / t.seconds.max(1e-9);
    let timing = serde_json::json!({"schema": 1, "cases_run": t.cases_run, "seconds": t.seconds, "cases_per_second": rate, "threads": t.threads});
    let timing_path = out.join("timing.json");
    fs::write(&timing_path, timing.to_string() + "\n").map_err(Error::io("write", &timing_path))?;
    let table = out.join(format!("{}.csv", l.files().stem));
    let summary = format!("{} cases ({} run now in {:.1} s, {:.1} cases/s), {} did not complete; wrote {}", rows.len(), t.cases_run, t.seconds, rate, failed, table.display());
    Ok(Finished { rows, summary })
}

/// The result table (CSV, Parquet) and its figure.
fn write_table(l: &impl Plan, rows: &[Row], out: &Path, metric: Option<&str>, figures: &dyn Figures) -> Result<(), Error> {
    write_results(l.layout(), l.files().stem, rows, out)?;
    l.figure(rows, metric, &out.join("figures"), figures)
}

/// Joins the results of shards (or of any sweeps of the same file) into one table; returns
/// the number of cases merged.
pub fn merge(file: &Path, inputs: &[PathBuf], out: &Path, metric: Option<&str>, figures: &dyn Figures) -> Result<usize, Error> {
    merge_plan(&load(file)?, inputs, out, metric, figures)
}

/// [`merge`] for any plan.
pub fn merge_plan(l: &impl Plan, inputs: &[PathBuf], out: &Path, metric: Option<&str>, figures: &dyn Figures) -> Result<usize, Error> {
    output::prepare_dir(out)?;
    let mut all: BTreeMap<usize, Row> = BTreeMap::new();
    for d in inputs {
        for (i, r) in read_rows(l.layout(), &d.join(format!("{}.csv", l.files().stem)))? {
            if let Some(prev) = all.get(&i) {
                if prev != &r {
                    return Err(Error::Table(format!("case {i} differs between inputs ({}); they are not shards of one {}", d.display(), l.files().noun)));
                }
            }
            all.insert(i, r);
        }
    }
    let rows: Vec<Row> = all.into_values().collect();
    write_table(l, &rows, out, metric, figures)?;
    Ok(rows.len())
}

/// The rows of the finished table of `l` in `out`.
pub fn read_table(l: &impl Plan, out: &Path) -> Result<Vec<Row>, Error> {
    Ok(read_rows(l.layout(), &out.join(format!("{}.csv", l.files().stem)))?.into_values().collect())
}

/// results.csv in `out`.
pub fn results_path(out: &Path) -> PathBuf {
    out.join(format!("{RESULTS}.csv"))
}
