//! Runs (in parallel across cores), each dispatched once on its robot model and joint count.

use std::any::Any;
use std::path::PathBuf;
use std::sync::Mutex;
use std::time::Instant;

use ftc_core::metrics::{self, RunMetrics};
use ftc_core::robot::RobotModel;
use ftc_core::scenario::{PreparedRun, Prefix, RunSpec, Scenario, ScenarioError};
use ftc_core::sim::{Recording, SimResult};
use rayon::prelude::*;

use crate::robots;

pub struct RunOutput {
    pub spec: RunSpec,
    pub scenario: Scenario,
    pub recording: Recording,
    pub metrics: RunMetrics,
    /// Observer names in slot order (driver first).
    pub observers: Vec<String>,
    pub wall_seconds: f64,
}

pub fn finish<R: RobotModel<N>, const N: usize>(spec: RunSpec, scenario: Scenario, mut p: PreparedRun<R, N>) -> RunOutput {
    let start = Instant::now();
    let result = p.simulate();
    output_of(spec, scenario, result, start.elapsed().as_secs_f64())
}

/// Metrics and the recording of a simulated run, whichever plant it ran on.
pub fn output_of<const N: usize>(spec: RunSpec, scenario: Scenario, result: SimResult<N>, wall_seconds: f64) -> RunOutput {
    let metrics = metrics::compute(&spec, &scenario, &result);
    let observers = result.detection.iter().map(|(n, _)| n.to_string()).collect();
    RunOutput { spec, scenario, recording: result.recording, metrics, observers, wall_seconds }
}

/// A run to do: what to run, the scenario, and where its robot files live.
pub struct Job {
    pub spec: RunSpec,
    pub scenario: Scenario,
    pub base_dir: PathBuf,
}

impl Job {
    pub fn builtin(spec: RunSpec, scenario: Scenario) -> Self {
        Job { spec, scenario, base_dir: PathBuf::from(".") }
    }
}

/// Builds every run first, so that a bad name or value fails before any simulation starts;
/// results come back in the order given, whatever the thread count.
pub fn run_all(jobs: Vec<Job>) -> Result<Vec<RunOutput>, String> {
    let mut prepared = Vec::with_capacity(jobs.len());
    for j in jobs {
        let robot = robots::of_scenario(&j.scenario, &j.base_dir)?;
        let ready = robots::prepare(&j.spec, &j.scenario, &robot).map_err(|e| e.to_string())?;
        prepared.push((j.spec, j.scenario, ready));
    }
    Ok(prepared.into_par_iter().map(|(spec, scenario, ready)| robots::simulate(spec, scenario, ready)).collect())
}

/// One run's metrics only, on this thread: built and simulated as [`run_all`] does, with the
/// samples folded into the metrics instead of a recording, and continued from `prefix` if
/// given (which must come from a run that computes the same samples as this one so far).
pub fn metrics_of(job: Job, prefix: Option<&SharedPrefix>) -> Result<RunMetrics, String> {
    metrics_of_lanes(std::slice::from_ref(&job), prefix).pop().unwrap_or_else(|| Err("internal: the run returned no metrics".into()))
}

/// The metrics of several jobs, one result per job in their order, each what the job gives
/// alone: jobs that build to one model type run in lockstep groups so that their plants
/// integrate together (a sweep's cases), with bit-identical results.
pub fn metrics_of_lanes(jobs: &[Job], prefix: Option<&SharedPrefix>) -> Vec<Result<RunMetrics, String>> {
    let mut out: Vec<Option<Result<RunMetrics, String>>> = jobs.iter().map(|_| None).collect();
    let mut ready = Vec::new();
    for (i, job) in jobs.iter().enumerate() {
        let built = robots::of_scenario(&job.scenario, &job.base_dir).and_then(|robot| robots::prepare(&job.spec, &job.scenario, &robot).map_err(|e| e.to_string()));
        match built {
            Ok(r) => ready.push((i, &job.spec, &job.scenario, r)),
            Err(e) => out[i] = Some(Err(e)),
        }
    }
    for (i, m) in robots::metrics_lanes(ready, prefix) {
        out[i] = Some(Ok(m));
    }
    out.into_iter().map(|m| m.unwrap_or_else(|| Err("internal: a case returned no metrics".into()))).collect()
}

/// [`PreparedRun::metrics_lanes`] of runs of one type, each continued from a copy of the
/// shared prefix when it is of that type.
#[allow(clippy::type_complexity)]
pub fn lanes_with<R: RobotModel<N> + Clone + 'static, const N: usize>(runs: Vec<(usize, PreparedRun<R, N>, &RunSpec, &Scenario)>, prefix: Option<&SharedPrefix>) -> Vec<(usize, RunMetrics)> {
    let index: Vec<usize> = runs.iter().map(|r| r.0).collect();
    let jobs = runs.into_iter().map(|(_, p, spec, scenario)| (p, prefix.and_then(SharedPrefix::fork::<R, N>), spec, scenario)).collect();
    index.into_iter().zip(PreparedRun::metrics_lanes(jobs)).collect()
}

/// The start that several runs share, run once ([`ftc_core::scenario::Prefix`] of the run's
/// model type, behind a lock that is taken once per run to copy it, never inside the loop).
pub struct SharedPrefix(Mutex<Box<dyn Any + Send>>);

impl SharedPrefix {
    /// The first `samples` samples of `job`; None if it cannot be built or stops within them.
    pub fn new(job: &Job, samples: usize) -> Option<Self> {
        let robot = robots::of_scenario(&job.scenario, &job.base_dir).ok()?;
        let ready = robots::prepare(&job.spec, &job.scenario, &robot).ok()?;
        robots::prefix(&job.scenario, ready, samples).map(|p| Self(Mutex::new(p)))
    }

    fn fork<R: RobotModel<N> + Clone + 'static, const N: usize>(&self) -> Option<Prefix<R, N>> {
        self.0.lock().ok()?.downcast_ref::<Prefix<R, N>>()?.fork()
    }
}

/// The scenario's `[run]` with a caller's choices on top (`ftc run --controller ..`,
/// `ftc.run(controller=..)`): a new controller drops the observer unless it is gfxtsmc, which
/// gets the FxTSOSMO by default; the id is `<scenario>-<controller>`.
pub fn run_spec(scenario: &Scenario, controller: Option<String>, observer: Option<String>, monitors: Vec<String>) -> RunSpec {
    let mut spec = RunSpec::of(scenario);
    if let Some(c) = controller {
        if spec.controller != c {
            spec.observer = if c == "gfxtsmc" { spec.observer.or(Some("fxtsosmo".into())) } else { None };
        }
        spec.controller = c;
    }
    if observer.is_some() {
        spec.observer = observer;
    }
    if !monitors.is_empty() {
        spec.monitors = monitors;
    }
    spec.id = format!("{}-{}", scenario.name, spec.controller);
    spec
}

/// Built-in scenario by name, with the list of valid names otherwise.
pub fn builtin_scenario(name: &str) -> Result<Scenario, ScenarioError> {
    Scenario::builtin(name).ok_or_else(|| ScenarioError::UnknownName { what: "scenario", name: name.into(), valid: ftc_core::scenario::SCENARIOS.to_vec() })
}

/// Runs of built-in scenarios, looked up by name.
pub fn builtin_jobs(specs: &[RunSpec]) -> Result<Vec<Job>, ScenarioError> {
    specs.iter().map(|s| Ok(Job::builtin(s.clone(), builtin_scenario(&s.scenario)?))).collect()
}
