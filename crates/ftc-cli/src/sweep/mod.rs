//! `ftc sweep FILE --out DIR`: every case of a sweep in parallel, results as CSV and Parquet,
//! resumable, shardable across machines; `ftc sweep-merge` joins the shards.

mod parquet_out;
mod plot;
mod table;

pub use parquet_out::column_name;
pub use table::{Layout, Row};

use std::collections::BTreeMap;
use std::fs::{self, File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use ftc_core::scenario::{RunSpec, Scenario};
use ftc_core::sweep::{apply, Case, SweepMode, SweepSpec};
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

/// One case on its own (the unit a distributed executor hands out); never fails: a case that
/// cannot be built or run is a row with its error.
pub fn run_case(l: &Loaded, case: &Case) -> Row {
    let empty = |error: String| Row { index: case.index, values: case.values.clone(), completed: None, t_end: None, metrics: vec![None; l.layout.metrics.len()], error: Some(error) };
    let scenario = match apply(&l.base, &l.spec.axes, case) {
        Ok(s) => s,
        Err(e) => return empty(e),
    };
    let spec = RunSpec { scenario: scenario.name.clone(), ..l.run.clone() };
    match runner::run_all(vec![runner::Job { spec, scenario, base_dir: l.base_dir.clone() }]) {
        Ok(mut outs) => {
            let o = outs.remove(0);
            let m = &o.metrics;
            Row { index: case.index, values: case.values.clone(), completed: Some(m.completed), t_end: Some(m.t_end), metrics: l.layout.metric_values(m), error: m.stop.as_ref().map(|s| s.message.clone()) }
        }
        Err(e) => empty(e),
    }
}

/// The cases with these indices, in parallel, in the order given.
pub fn run_cases(l: &Loaded, indices: &[usize]) -> Result<Vec<Row>, String> {
    let cases = l.spec.cases().map_err(|e| e.to_string())?;
    let picked: Vec<&Case> = indices.iter().map(|&i| cases.get(i).ok_or_else(|| format!("case {i} does not exist; the sweep has {} cases (0..{})", cases.len(), cases.len()))).collect::<Result<_, _>>()?;
    Ok(picked.par_iter().map(|c| run_case(l, c)).collect())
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
    crate::output::prepare_dir(o.out).map_err(|e| e.to_string())?;
    let partial = o.out.join(PARTIAL);
    let done = if partial.exists() {
        if !o.resume {
            return Err(format!("{} holds an unfinished sweep; add --resume to complete it, or choose another --out", o.out.display()));
        }
        read_rows(&l.layout, &partial)?
    } else {
        if o.resume && o.out.join(RESULTS).exists() {
            let rows = read_rows(&l.layout, &o.out.join(RESULTS))?.into_values().collect();
            return Ok(Outcome { rows, summary: format!("sweep already complete in {}", o.out.display()) });
        }
        BTreeMap::new()
    };
    // Rewrite the partial file with only whole rows, so appends after a torn line stay parseable.
    let mut f = File::create(&partial).map_err(|e| format!("cannot write {}: {e}", partial.display()))?;
    let mut head = l.layout.header();
    head.push('\n');
    for r in done.values() {
        head.push_str(&l.layout.format(r));
        head.push('\n');
    }
    f.write_all(head.as_bytes()).map_err(|e| format!("cannot write {}: {e}", partial.display()))?;
    drop(f);
    let todo: Vec<&Case> = cases.iter().filter(|c| !done.contains_key(&c.index)).collect();
    let bar = ProgressBar::new(cases.len() as u64).with_position((cases.len() - todo.len()) as u64);
    bar.set_style(ProgressStyle::with_template("{bar:40} {pos}/{len} cases, {per_sec}, ETA {eta}").unwrap_or_else(|_| ProgressStyle::default_bar()));
    let sink = Mutex::new(OpenOptions::new().append(true).open(&partial).map_err(|e| format!("cannot append to {}: {e}", partial.display()))?);
    let start = Instant::now();
    let fresh: Vec<Row> = todo
        .par_iter()
        .map(|c| {
            let row = run_case(&l, c);
            let line = l.layout.format(&row) + "\n";
            if let Ok(mut f) = sink.lock() {
                // A failed append only costs a re-run of this case on --resume.
                let _ = f.write_all(line.as_bytes()).and_then(|_| f.flush());
            }
            bar.inc(1);
            row
        })
        .collect();
    bar.finish_and_clear();
    let seconds = start.elapsed().as_secs_f64();
    let mut rows: Vec<Row> = done.into_values().chain(fresh).collect();
    rows.sort_by_key(|r| r.index);
    finish(&l.layout, &rows, o.out, o.metric.as_deref(), l.spec.mode == SweepMode::Grid)?;
    fs::remove_file(&partial).map_err(|e| format!("cannot remove {}: {e}", partial.display()))?;
    let failed = rows.iter().filter(|r| r.completed != Some(true)).count();
    let timing = serde_json::json!({"schema": 1, "cases_run": todo.len(), "seconds": seconds, "cases_per_second": todo.len() as f64 / seconds.max(1e-9), "threads": rayon::current_num_threads()});
    fs::write(o.out.join("timing.json"), timing.to_string() + "\n").map_err(|e| e.to_string())?;
    let summary = format!("{} cases ({} run now in {:.1} s, {:.1} cases/s), {} did not complete; wrote {}", rows.len(), todo.len(), seconds, todo.len() as f64 / seconds.max(1e-9), failed, o.out.join(RESULTS).display());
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
