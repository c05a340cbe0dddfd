//! `ftc evaluate`: a detection campaign run on the sweep engine (lockstep groups, resume,
//! shards, merge, Dask), one row per run with what each detector did at every threshold of
//! its grid, then the report a detector is judged by (false alarms per healthy hour, delays,
//! misses, ROC, calibration, isolation, identification).

mod report;
mod stats;

pub use report::{Calibrated, ClassReport, DetectorReport, FalseAlarms, Identification, Isolation, PopulationReport, Report, Roc, SizeBin, Verdict, REPORT_SCHEMA};
pub use stats::{auc, clopper_pearson, poisson_rate, quantile, spread, Interval, RocPoint, Spread};

use std::collections::HashMap;
use std::fs;
use std::path::{Path, PathBuf};

use ftc_core::campaign::{CampaignSpec, DetectorStatistic, LABELS};
use ftc_core::metrics::ThresholdOutcome;
use ftc_core::observer::IdentifiedKind;
use ftc_core::run::{AnyRun, GridRun, GridSpec, MetricsWithThresholdGrid, SharedPrefix};
use ftc_core::scenario::{parse_checked, FieldError, RunSpec, Scenario};
use ftc_core::sweep::Case;

use crate::jobs::{self, Job};
use crate::sweep::{self, Layout, Plan, Row, Shard, TableFiles};
use crate::{scenario_file, Error, Figures, Progress};

/// A campaign file read and checked against its base scenario.
pub struct CampaignPlan {
    /// The campaign file.
    pub spec: CampaignSpec,
    base: Scenario,
    base_dir: PathBuf,
    qlim: Vec<Option<[f64; 2]>>,
    summary: MetricsWithThresholdGrid,
    /// Per detector, its residual's unit.
    units: Vec<&'static str>,
    /// The table's columns: the labels, then the run's metrics, then per detector its grid and
    /// identification.
    pub layout: Layout,
    /// The run's metric columns alone (the start of `layout`'s).
    standard: Layout,
    /// The observers of every run, driver first.
    observers: Vec<String>,
    column: HashMap<String, usize>,
}

/// The campaign file at `file`.
pub fn load(file: &Path) -> Result<CampaignPlan, Error> {
    let text = ftc_dynamics::read_text(file, "campaign")?;
    load_text(&text, &file.display().to_string(), file.parent().unwrap_or(Path::new(".")))
}

fn base_of(spec: &CampaignSpec, dir: &Path) -> Result<(Scenario, PathBuf), String> {
    match (&spec.base, &spec.base_file) {
        (Some(name), None) => jobs::builtin_scenario(name).map(|s| (s, PathBuf::from("."))).map_err(|e| e.to_string()),
        (None, Some(f)) => {
            let path = dir.join(f);
            scenario_file::load_scenario(&path).map(|s| (s, path.parent().unwrap_or(dir).to_path_buf())).map_err(|e| e.to_string())
        }
        _ => Err("give exactly one of `base` (a built-in scenario) or `base_file`".into()),
    }
}

/// `base` with the campaign's detectors added as monitors and its declared uncertainty.
fn with_detectors(spec: &CampaignSpec, base: &Scenario) -> Scenario {
    let mut s = base.clone();
    spec.add_detectors(&mut s);
    s
}

/// A campaign from its TOML text; `label` names it in messages, `dir` is the folder a
/// `base_file` is relative to. Every problem of the file is reported at once, with its line.
pub fn load_text(text: &str, label: &str, dir: &Path) -> Result<CampaignPlan, Error> {
    let check = |spec: &CampaignSpec| match base_of(spec, dir) {
        Ok((base, base_dir)) => {
            let mut problems = spec.validate(&base);
            if problems.is_empty() {
                problems.extend(unbuildable_conditions(spec, &base, &base_dir));
            }
            problems
        }
        Err(e) => vec![FieldError { field: "base".into(), value: format!("{:?}", spec.base.as_deref().or(spec.base_file.as_deref()).unwrap_or("")), allowed: e }],
    };
    let spec: CampaignSpec = parse_checked(text, label, check)?;
    let (base, base_dir) = base_of(&spec, dir).map_err(Error::Input)?;
    let base = with_detectors(&spec, &base);
    let run = RunSpec::of(&base);
    let job = Job { spec: run.clone(), scenario: base.clone(), base_dir: base_dir.clone() };
    let built = job.build().map_err(|e| Error::Input(format!("{label}: the base scenario with the detectors as monitors: {e}")))?;
    let qlim = built.joint_limits();
    let slots = built.residual_units();
    let units = spec
        .detectors
        .iter()
        .map(|d| match d.statistic {
            DetectorStatistic::Loss => "1",
            DetectorStatistic::Residual => slots.iter().find(|(name, _)| *name == d.observer).map_or("", |(_, unit)| *unit),
        })
        .collect();
    let summary = MetricsWithThresholdGrid { detectors: spec.detectors.iter().map(|d| GridSpec { observer: d.observer.clone(), thresholds: d.values(), statistic: d.grid_statistic() }).collect(), scored_from: spec.warmup };
    let observers: Vec<String> = run.observer.iter().chain(&run.monitors).cloned().collect();
    let standard = Layout::new(LABELS.iter().map(|s| s.to_string()).collect(), base.dof(), 1, observers.clone());
    let mut layout = standard.clone();
    layout.metrics.extend(extra_columns(&spec, &observers, base.dof()));
    let column = layout.metrics.iter().enumerate().map(|(i, m)| (m.clone(), i)).collect();
    Ok(CampaignPlan { spec, base, base_dir, qlim, summary, units, layout, standard, observers, column })
}

/// Conditions the base arm cannot take (a payload on the closed-form PUMA 560, say): found
/// before any run, not as an error row in every run of the condition.
fn unbuildable_conditions(spec: &CampaignSpec, base: &Scenario, base_dir: &Path) -> Vec<FieldError> {
    let base = with_detectors(spec, base);
    spec.conditions
        .iter()
        .enumerate()
        .filter_map(|(i, c)| {
            let mut s = base.clone();
            s.plant = c.plant.clone();
            let job = Job { spec: RunSpec::of(&s), scenario: s, base_dir: base_dir.to_path_buf() };
            job.build().err().map(|e| FieldError { field: format!("conditions[{i}].plant"), value: format!("{:?}", c.name), allowed: format!("the base arm cannot take it: {e}") })
        })
        .collect()
}

/// Per detector and threshold k (1-based): false alarms, detection time, first alarmed joint;
/// per observer and joint: the identified kind and loss, when the loss settled, what the alarm
/// is attributed to; per joint: the sensor monitor's first alarm.
fn extra_columns(spec: &CampaignSpec, observers: &[String], dof: usize) -> Vec<String> {
    let mut c = Vec::new();
    for d in &spec.detectors {
        for what in ["false_alarms", "detection", "first_joint"] {
            for k in 1..=d.values().len() {
                c.push(format!("grid_{what}_{}_t{k}", d.label()));
            }
        }
    }
    for o in observers {
        for what in ["identified_kind", "identified_loss", "loss_settled", "alarm_kind"] {
            for j in 1..=dof {
                c.push(format!("{what}_{o}_j{j}"));
            }
        }
    }
    for j in 1..=dof {
        c.push(format!("sensor_time_j{j}"));
    }
    c
}

impl CampaignPlan {
    /// The index of a metric column.
    pub(crate) fn col(&self, name: &str) -> Option<usize> {
        self.column.get(name).copied()
    }

    /// The thresholds of detector `d`.
    pub(crate) fn thresholds(&self, d: usize) -> &[f64] {
        &self.summary.detectors[d].thresholds
    }

    /// The residual unit of detector `d`.
    pub(crate) fn unit(&self, d: usize) -> &'static str {
        self.units[d]
    }

    /// The observers of every run, driver first.
    pub(crate) fn observers(&self) -> &[String] {
        &self.observers
    }

    /// The joint count of the base arm.
    pub(crate) fn dof(&self) -> usize {
        self.base.dof()
    }

    fn metric_values(&self, g: &GridRun) -> Vec<Option<f64>> {
        let mut v = self.standard.metric_values(&g.metrics);
        let field = |o: &ThresholdOutcome, what: usize| match what {
            0 => Some(f64::from(o.false_alarms)),
            1 => o.detection,
            _ => o.first_joint.map(|j| j as f64),
        };
        for (d, outcomes) in g.outcomes.iter().enumerate() {
            let k = self.thresholds(d).len();
            for what in 0..3 {
                v.extend((0..k).map(|i| outcomes.get(i).and_then(|o| field(o, what))));
            }
        }
        let n = self.dof();
        for o in self.observers() {
            let id = g.metrics.identification.get(o);
            let det = g.metrics.detection.get(o);
            v.extend((0..n).map(|j| id.and_then(|i| i.kind.get(j).copied()).map(IdentifiedKind::code)));
            v.extend((0..n).map(|j| id.and_then(|i| i.loss.get(j).copied().flatten())));
            v.extend((0..n).map(|j| id.and_then(|i| i.settled.get(j).copied().flatten())));
            v.extend((0..n).map(|j| det.and_then(|d| d.kind.get(j).copied().flatten()).map(|k| if k == ftc_core::observer::AlarmKind::Sensor { 2.0 } else { 1.0 })));
        }
        v.extend((0..n).map(|j| g.metrics.sensor_detection.time.get(j).copied().flatten()));
        v
    }

    fn case_of(&self, index: usize) -> Option<(Scenario, Vec<f64>)> {
        self.spec.draw(index, &self.base, &self.qlim).map(|(s, labels)| (s, labels.values()))
    }

    /// Run `index`'s scenario, None past the last run.
    pub fn scenario(&self, index: usize) -> Option<Scenario> {
        self.case_of(index).map(|(s, _)| s)
    }

    /// Run `index`'s scenario, or which indices there are (`I: the campaign has N runs, 0 to
    /// N-1`, for the caller to prefix with its flag or function).
    pub fn run_scenario(&self, index: usize) -> Result<Scenario, String> {
        self.scenario(index).ok_or_else(|| {
            let runs = self.spec.runs();
            format!("{index}: the campaign has {runs} runs, 0 to {}", runs.saturating_sub(1))
        })
    }

    /// What each run keeps.
    pub fn summary(&self) -> &MetricsWithThresholdGrid {
        &self.summary
    }

    /// The folder the base scenario's robot files are relative to.
    pub fn base_dir(&self) -> &Path {
        &self.base_dir
    }

    /// A case's row: what its run kept, or why it could not run.
    pub fn row(&self, case: &Case, result: Result<GridRun, String>) -> Row {
        match result {
            Ok(g) => Row { index: case.index, values: case.values.clone(), completed: Some(g.metrics.completed), t_end: Some(g.metrics.t_end), metrics: self.metric_values(&g), error: g.metrics.stop.as_ref().map(|s| s.message.clone()) },
            Err(error) => Row { index: case.index, values: case.values.clone(), completed: None, t_end: None, metrics: vec![None; self.layout.metrics.len()], error: Some(error) },
        }
    }
}

impl Plan for CampaignPlan {
    fn layout(&self) -> &Layout {
        &self.layout
    }

    fn cases(&self) -> Result<Vec<Case>, Error> {
        Ok((0..self.spec.runs()).filter_map(|index| self.case_of(index).map(|(_, values)| Case { index, values })).collect())
    }

    fn check(&self) -> Result<(), Error> {
        Ok(())
    }

    /// Campaign runs differ in motion and plant from t = 0: they share no start.
    fn shared_prefix(&self, _cases: &[&Case]) -> Option<SharedPrefix> {
        None
    }

    fn run_group(&self, _prefix: Option<&SharedPrefix>, cases: &[&Case]) -> Vec<Row> {
        let empty = |case: &Case, error: String| self.row(case, Err(error));
        let mut out: Vec<Option<Row>> = cases.iter().map(|_| None).collect();
        let mut built = Vec::new();
        let mut slots = Vec::new();
        let drawn: Vec<Option<Scenario>> = cases.iter().map(|c| self.case_of(c.index).map(|(s, _)| s)).collect();
        let specs: Vec<RunSpec> = drawn.iter().map(|s| s.as_ref().map_or_else(|| RunSpec::of(&self.base), RunSpec::of)).collect();
        for (i, (case, s)) in cases.iter().zip(&drawn).enumerate() {
            let Some(s) = s else {
                out[i] = Some(empty(case, "internal: the run does not exist".into()));
                continue;
            };
            let job = Job { spec: specs[i].clone(), scenario: s.clone(), base_dir: self.base_dir.clone() };
            match job.build() {
                Ok(run) => {
                    built.push((i, run));
                    slots.push(i);
                }
                Err(e) => out[i] = Some(empty(case, e.to_string())),
            }
        }
        let runs: Vec<(&RunSpec, &Scenario, AnyRun)> = built.into_iter().filter_map(|(i, run)| drawn[i].as_ref().map(|s| (&specs[i], s, run))).collect();
        for (i, g) in slots.into_iter().zip(AnyRun::summaries_lockstep(&self.summary, runs, None)) {
            out[i] = Some(self.row(cases[i], Ok(g)));
        }
        cases.iter().zip(out).map(|(case, r)| r.unwrap_or_else(|| empty(case, "internal: a run returned no result".into()))).collect()
    }

    /// The condition: runs of one condition share the plant model, and integrate in lanes.
    fn lockstep_key(&self, case: &Case) -> u64 {
        case.values.first().map_or(0, |&c| c as u64)
    }

    fn files(&self) -> TableFiles {
        TableFiles { stem: "runs", partial: "runs.partial.csv", noun: "campaign" }
    }

    /// The campaign's figures come with its report ([`evaluate`]), not with the table.
    fn figure(&self, _rows: &[Row], _metric: Option<&str>, _dir: &Path, _figures: &dyn Figures) -> Result<(), Error> {
        Ok(())
    }
}

/// What `ftc evaluate` is asked to do.
pub struct Options<'a> {
    /// The campaign file.
    pub file: &'a Path,
    /// The output folder.
    pub out: &'a Path,
    /// Complete an interrupted campaign in `out`, keeping the runs it finished.
    pub resume: bool,
    /// Run only one shard of the runs (no report until the shards are merged).
    pub shard: Option<Shard>,
}

/// What a finished evaluation leaves.
pub struct Evaluated {
    /// The report (None for a shard: it is written once the shards are merged).
    pub report: Option<Report>,
    /// One line saying what was done and where it was written.
    pub summary: String,
}

/// Runs the campaign's runs not done yet in `out`, then (unless a shard) writes report.json,
/// report.md and the figures beside runs.csv and runs.parquet.
pub fn run(o: Options, progress: &dyn Progress, figures: &dyn Figures) -> Result<Evaluated, Error> {
    let plan = load(o.file)?;
    let done = sweep::run_plan(&plan, o.out, o.resume, o.shard, None, progress, figures)?;
    if o.shard.is_some() {
        return Ok(Evaluated { report: None, summary: format!("{} (a shard: merge the shards with `ftc evaluate --merge` for the report)", done.summary) });
    }
    let report = write_report(&plan, &done.rows, o.out, figures)?;
    Ok(Evaluated { summary: format!("{}; report in {}", done.summary, o.out.join("report.md").display()), report: Some(report) })
}

/// Joins shards' runs.csv into one table in `out` and writes the report.
pub fn merge(file: &Path, inputs: &[PathBuf], out: &Path, figures: &dyn Figures) -> Result<Evaluated, Error> {
    let plan = load(file)?;
    let n = sweep::merge_plan(&plan, inputs, out, None, figures)?;
    let rows = sweep::read_table(&plan, out)?;
    let report = write_report(&plan, &rows, out, figures)?;
    Ok(Evaluated { summary: format!("merged {n} runs into {}; report in {}", out.display(), out.join("report.md").display()), report: Some(report) })
}

/// report.json, report.md and the figures of a campaign's rows.
pub fn write_report(plan: &CampaignPlan, rows: &[Row], out: &Path, figures: &dyn Figures) -> Result<Report, Error> {
    let report = Report::of(plan, rows);
    let json = serde_json::to_string_pretty(&report).map_err(|e| Error::Input(e.to_string()))? + "\n";
    let path = out.join("report.json");
    fs::write(&path, json).map_err(Error::io("write", &path))?;
    let path = out.join("report.md");
    fs::write(&path, report.markdown()).map_err(Error::io("write", &path))?;
    figures.evaluation(&report, &out.join("figures")).map_err(Error::Figure)?;
    Ok(report)
}
