//! `ftc benchmark`: every law on every arm under every condition, with the gains its file
//! gives and with gains tuned by `ftc tune` at the same budget for every law; tracking, torque,
//! chatter and the detectors' alarms of each run, and who wins where. All runs go through the
//! sweep engine's lockstep groups, so the report is the same whatever the thread count.

pub mod conditions;
mod summary;

use std::collections::BTreeMap;
use std::path::Path;

use ftc_core::fault::FaultKind;
use ftc_core::metrics::RunMetrics;
use ftc_core::observer::IdentifiedKind;
use ftc_core::scenario::{RunSpec, Scenario};
use rayon::prelude::*;
use serde::Serialize;

use crate::jobs::{self, Job};
use crate::tune::{self, cost, cost::CostWeights, TuneScenario};
use crate::{output, Error, Progress};
pub use conditions::{Arm, CONDITIONS};
pub use summary::{markdown, runs_csv, summarise, DetectionRow, Place, Ranking, Summary, Wins};

/// The laws, in the benchmark's order: the paper's three, then the baselines (every law ftc has).
pub const LAWS: [&str; 8] = ftc_core::scenario::CONTROLLERS;

/// The arms of the default benchmark: the paper's PUMA 560 and `paper-fault` carried to the
/// 6-joint Puma560 and the 7-joint Panda.
pub const ARMS: [&str; 3] = ["paper-fault", "puma560-ranged-fault", "panda-fault"];

/// The detectors every run carries (as the driver or as monitors): the paper's FxTSOSMO and
/// the momentum observer used on real arms, compared on the same runs.
pub const DETECTORS: [&str; 2] = ["fxtsosmo", "momentum"];

/// Runs of the tuning scenario each law gets per arm by default.
pub const DEFAULT_BUDGET: usize = 60;

/// What to benchmark.
#[derive(Clone, Debug)]
pub struct Options {
    /// The arms' fault scenarios (built-ins or files).
    pub arms: Vec<TuneScenario>,
    /// Laws, a subset of [`LAWS`].
    pub laws: Vec<String>,
    /// Conditions, a subset of [`CONDITIONS`].
    pub conditions: Vec<String>,
    /// Tuning runs per law and arm (0: no tuning, the given gains only).
    pub budget: usize,
    /// CMA-ES's seed.
    pub seed: u64,
    /// The cost tuned against and reported.
    pub weights: CostWeights,
}

impl Options {
    /// The default benchmark: [`ARMS`] x [`LAWS`] x [`CONDITIONS`], [`DEFAULT_BUDGET`].
    pub fn default_set() -> Result<Self, Error> {
        Ok(Options {
            arms: ARMS.iter().map(|a| TuneScenario::named(a)).collect::<Result<_, _>>()?,
            laws: LAWS.iter().map(|s| s.to_string()).collect(),
            conditions: CONDITIONS.iter().map(|s| s.to_string()).collect(),
            budget: DEFAULT_BUDGET,
            seed: 0,
            weights: CostWeights::default(),
        })
    }

    /// The default set with the arms, laws and conditions given (each empty: the default's).
    pub fn restricted(mut self, arms: Vec<TuneScenario>, laws: Vec<String>, conditions: Vec<String>) -> Self {
        if !arms.is_empty() {
            self.arms = arms;
        }
        if !laws.is_empty() {
            self.laws = laws;
        }
        if !conditions.is_empty() {
            self.conditions = conditions;
        }
        self
    }

    /// The laws, conditions, arms, budget and weights, before anything runs or is written.
    pub fn check(&self) -> Result<(), Error> {
        let known = |flag: &'static str, given: &[String], allowed: &[&str]| -> Result<(), Error> {
            if given.is_empty() {
                return Err(Error::Option { flag, value: "none".into(), allowed: format!("at least one of {}", allowed.join(", ")) });
            }
            match given.iter().find(|g| !allowed.contains(&g.as_str())) {
                Some(g) => Err(Error::Option { flag, value: g.clone(), allowed: format!("one of {}", allowed.join(", ")) }),
                None => Ok(()),
            }
        };
        known("law", &self.laws, &LAWS)?;
        known("condition", &self.conditions, &CONDITIONS)?;
        if self.arms.is_empty() {
            return Err(Error::Option { flag: "arm", value: "none".into(), allowed: format!("at least one built-in scenario ({}) or scenario file", ARMS.join(", ")) });
        }
        self.weights.check()?;
        if self.budget == 1 {
            return Err(Error::Option { flag: "budget", value: "1".into(), allowed: "0 (no tuning) or at least 2 (the start point and one candidate)".into() });
        }
        Ok(())
    }
}

/// One law's tuning on one arm.
#[derive(Clone, Debug, Serialize)]
pub struct Tuning {
    /// The arm.
    pub arm: String,
    /// The law.
    pub law: String,
    /// The scenario tuned on (`ARM/tune`).
    pub scenario: String,
    /// Runs made.
    pub evaluations: usize,
    /// The given gains and their cost on the tuning scenario.
    pub start: tune::Point,
    /// The best gains run and their cost (the start's unless beaten).
    pub best: tune::Point,
}

/// One detector's alarms in one run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DetectorRecord {
    /// Per faulty joint (1-based, in the scenario's order of faults): the first alarm's delay
    /// after the joint's first onset, s; None: missed (or the run ended before).
    pub delay: Vec<(usize, Option<f64>)>,
    /// Per joint: alarms while that joint was healthy (before its onset, or all run).
    pub false_alarms: Vec<u32>,
    /// Per joint: the time it was healthy within the run, s.
    pub healthy_seconds: Vec<f64>,
    /// Per faulty joint, in `delay`'s order: what the identification said at the end.
    pub identification: Vec<Identified>,
}

/// One faulty joint's identification at the end of a run against the truth.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Identified {
    /// 1-based.
    pub joint: usize,
    /// The kind of the joint's first fault.
    pub true_kind: IdentifiedKind,
    /// Its loss c, for a loss of effectiveness.
    pub true_loss: Option<f64>,
    /// The kind identified (None: nothing).
    pub kind: Option<IdentifiedKind>,
    /// The loss identified, for a joint identified as a loss.
    pub loss: Option<f64>,
}

/// One run of the benchmark.
#[derive(Clone, Debug, Serialize)]
pub struct RunRecord {
    /// The arm.
    pub arm: String,
    /// The condition.
    pub condition: String,
    /// The law.
    pub law: String,
    /// `given` (the scenario's gains) or `tuned`.
    pub gains: &'static str,
    /// Whether the run reached its end.
    pub completed: bool,
    /// Time of its last sample, s.
    pub t_end: f64,
    /// Why it stopped, if it did.
    pub stop: Option<String>,
    /// The tuning cost of this run (`cost_definition`).
    pub cost: f64,
    /// Tracking RMS per joint over the last window (after every fault), rad.
    pub tracking_rms: Vec<Option<f64>>,
    /// Torque RMS per joint, N m.
    pub torque_rms: Vec<f64>,
    /// Peak |tau| per joint, N m.
    pub torque_max: Vec<f64>,
    /// RMS of tau_k - tau_(k-1) per joint, N m.
    pub chatter: Vec<f64>,
    /// Per detector.
    pub detection: BTreeMap<String, DetectorRecord>,
}

/// benchmark.json.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// Layout version.
    pub schema: u32,
    /// The arms and the demand that sizes their conditions.
    pub arms: Vec<Arm>,
    /// The conditions run and their rules.
    pub conditions: Vec<(String, String)>,
    /// The laws.
    pub laws: Vec<String>,
    /// The detectors.
    pub detectors: Vec<String>,
    /// Tuning runs per law and arm.
    pub budget: usize,
    /// CMA-ES's seed.
    pub seed: u64,
    /// What the cost is.
    pub cost_definition: &'static str,
    /// Its weights.
    pub weights: CostWeights,
    /// Per arm and law, in that order (empty without tuning).
    pub tuning: Vec<Tuning>,
    /// Per arm, condition, law and gains, in that order.
    pub runs: Vec<RunRecord>,
    /// Rankings and detection rates.
    pub summary: Summary,
}

/// The run of `law` on `scenario`: GFxTSMC driven by the FxTSOSMO as the paper runs it, every
/// other law on its own; the detectors not driving watch.
fn spec(scenario: &Scenario, law: &str) -> RunSpec {
    let observer = (law == "gfxtsmc").then(|| "fxtsosmo".to_string());
    let monitors = DETECTORS.iter().filter(|d| observer.as_deref() != Some(**d)).map(|d| d.to_string()).collect();
    RunSpec { id: format!("{}-{law}", scenario.name), scenario: scenario.name.clone(), controller: law.into(), observer, monitors }
}

fn detector_record(m: &RunMetrics, s: &Scenario, detector: &str) -> Option<DetectorRecord> {
    let d = m.detection.get(detector)?;
    let n = d.time.len();
    let mut onset = vec![f64::INFINITY; n];
    let mut faulty = Vec::new();
    for f in s.faults.iter().filter(|f| (1..=n).contains(&f.joint)) {
        if !faulty.contains(&f.joint) {
            faulty.push(f.joint);
        }
        onset[f.joint - 1] = onset[f.joint - 1].min(f.profile.onset);
    }
    let delay = faulty.iter().map(|&j| (j, d.time[j - 1].map(|t| t - onset[j - 1]))).collect();
    let id = m.identification.get(detector);
    let identification = faulty
        .iter()
        .filter_map(|&j| {
            let first = s.faults.iter().find(|f| f.joint == j)?;
            let (true_kind, true_loss) = match first.kind {
                FaultKind::LossOfEffectiveness { c } => (IdentifiedKind::Loss, Some(c)),
                _ => (IdentifiedKind::Additive, None),
            };
            let kind = id.and_then(|i| i.kind.get(j - 1).copied().flatten());
            let loss = id.and_then(|i| i.loss.get(j - 1).copied().flatten());
            Some(Identified { joint: j, true_kind, true_loss, kind, loss })
        })
        .collect();
    Some(DetectorRecord { delay, false_alarms: d.false_alarms.clone(), healthy_seconds: onset.iter().map(|o| o.min(m.t_end)).collect(), identification })
}

fn record(arm: &str, condition: &str, law: &str, gains: &'static str, s: &Scenario, m: &RunMetrics, w: &CostWeights) -> RunRecord {
    let last = m.windows.len().saturating_sub(1);
    RunRecord {
        arm: arm.into(),
        condition: condition.into(),
        law: law.into(),
        gains,
        completed: m.completed,
        t_end: m.t_end,
        stop: m.stop.as_ref().map(|s| s.message.clone()),
        cost: cost::run_cost(m, s.timing.duration, s.timing.sample_period, w),
        tracking_rms: m.tracking_rms.iter().map(|j| j.get(last).copied().flatten()).collect(),
        torque_rms: m.torque_rms.clone(),
        torque_max: m.torque_max.clone(),
        chatter: m.torque_chatter.clone(),
        detection: DETECTORS.iter().filter_map(|d| Some((d.to_string(), detector_record(m, s, d)?))).collect(),
    }
}

/// Tunes every law on every arm's tuning scenario, (arm, law) pairs in parallel.
fn tune_all(o: &Options, arms: &[Arm], progress: &dyn Progress) -> Result<Vec<Tuning>, Error> {
    let pairs: Vec<(&Arm, &String)> = arms.iter().flat_map(|a| o.laws.iter().map(move |l| (a, l))).collect();
    pairs
        .par_iter()
        .map(|(arm, law)| {
            let t = arm.tune_scenario();
            let scenario = t.scenario.name.clone();
            let options = tune::Options { seed: o.seed, weights: o.weights, ..tune::Options::new(law, vec![t], o.budget) };
            let r = tune::tune(&options).map_err(|e| Error::Input(format!("tuning {law} on {}: {e}", arm.name)))?;
            progress.advance(1);
            Ok(Tuning { arm: arm.name.clone(), law: law.to_string(), scenario, evaluations: r.evaluations, start: r.start, best: r.best })
        })
        .collect()
}

/// What an evaluation run is: arm, condition, law and gain set.
type Label = (String, String, String, &'static str);

/// The evaluation runs and their labels: per arm, condition, law, the given gains then the
/// tuned ones.
fn evaluation_jobs(o: &Options, arms: &[Arm], tuning: &[Tuning]) -> Result<(Vec<Label>, Vec<Job>), Error> {
    let (mut labels, mut jobs) = (Vec::new(), Vec::new());
    for arm in arms {
        for condition in &o.conditions {
            let base = arm.scenario(condition)?;
            for law in &o.laws {
                let mut variants = vec![("given", base.clone())];
                if let Some(t) = tuning.iter().find(|t| t.arm == arm.name && &t.law == law) {
                    variants.push(("tuned", tune::with_gains(&base, &t.best.gains)?));
                }
                for (gains, s) in variants {
                    s.validate().map_err(|e| Error::Input(format!("{} with {law}'s {gains} gains: {e}", s.name)))?;
                    jobs.push(Job { spec: spec(&s, law), scenario: s, base_dir: arm.base.base_dir.clone() });
                    labels.push((arm.name.clone(), condition.clone(), law.clone(), gains));
                }
            }
        }
    }
    Ok((labels, jobs))
}

/// Runs the benchmark; the report is the same for the same options whatever the thread count.
pub fn benchmark(o: &Options, progress: &dyn Progress) -> Result<Report, Error> {
    o.check()?;
    let arms = o.arms.iter().cloned().map(Arm::new).collect::<Result<Vec<_>, _>>()?;
    // Progress counts tuning pairs, then evaluation runs.
    let pairs = if o.budget > 0 { arms.len() * o.laws.len() } else { 0 };
    let evaluations = arms.len() * o.conditions.len() * o.laws.len() * if o.budget > 0 { 2 } else { 1 };
    progress.start(pairs + evaluations, 0);
    let tuning = if o.budget > 0 { tune_all(o, &arms, progress)? } else { Vec::new() };
    let (labels, jobs) = evaluation_jobs(o, &arms, &tuning)?;
    let metrics: Vec<Result<RunMetrics, Error>> = jobs
        .par_chunks(crate::sweep::group_size(jobs.len()))
        .flat_map_iter(|g| {
            let m = jobs::metrics_lockstep(g, None);
            progress.advance(g.len());
            m
        })
        .collect();
    progress.finish();
    let mut runs = Vec::with_capacity(jobs.len());
    for (((arm, condition, law, gains), job), m) in labels.iter().zip(&jobs).zip(metrics) {
        let m = m.map_err(|e| Error::Input(format!("{} with {law}'s {gains} gains: {e}", job.scenario.name)))?;
        runs.push(record(arm, condition, law, gains, &job.scenario, &m, &o.weights));
    }
    let summary = summarise(&runs, &o.laws);
    Ok(Report {
        schema: 1,
        conditions: o.conditions.iter().map(|c| (c.clone(), conditions::rules().into_iter().find(|r| r.0 == c).map(|r| r.1).unwrap_or_default())).collect(),
        arms,
        laws: o.laws.clone(),
        detectors: DETECTORS.iter().map(|d| d.to_string()).collect(),
        budget: o.budget,
        seed: o.seed,
        cost_definition: cost::DEFINITION,
        weights: o.weights,
        tuning,
        runs,
        summary,
    })
}

/// Writes benchmark.json, runs.csv, benchmark.md and, per tuned law and arm, the arm's fault
/// scenario with the tuned gains (`tuned/ARM-LAW.toml`) into `out` (checked by [`prepare`]).
pub fn write(r: &Report, out: &Path) -> Result<(), Error> {
    output::write_json(r, &out.join("benchmark.json"))?;
    let text = |name: &str, body: String| {
        let path = out.join(name);
        std::fs::write(&path, body).map_err(Error::io("write", &path))
    };
    text("runs.csv", runs_csv(r))?;
    text("benchmark.md", markdown(r))?;
    if r.tuning.is_empty() {
        return Ok(());
    }
    let dir = out.join("tuned");
    std::fs::create_dir_all(&dir).map_err(Error::io("create", &dir))?;
    for t in &r.tuning {
        let Some(arm) = r.arms.iter().find(|a| a.name == t.arm) else { continue };
        let s = tune::tuned_scenario(&arm.base.scenario, &t.law, &t.best.gains)?;
        text(&format!("tuned/{}-{}.toml", file_stem(&arm.name), t.law), s.to_toml())?;
    }
    Ok(())
}

/// A scenario name as a file name (`/` and anything but ASCII letters, digits, `-`, `_` as `_`).
pub fn file_stem(name: &str) -> String {
    name.chars().map(|c| if c.is_ascii_alphanumeric() || c == '-' || c == '_' { c } else { '_' }).collect()
}

/// Checks `out` can be written, before the benchmark runs.
pub fn prepare(out: &Path) -> Result<(), Error> {
    Ok(output::prepare_dir(out)?)
}
