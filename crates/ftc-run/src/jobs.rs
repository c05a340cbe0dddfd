//! Jobs: a run to do (what to run, its scenario, where its robot files live), and the runs of
//! many jobs in parallel across cores, each dispatched once on its arm type. Results come back
//! in the order given, whatever the thread count.

use std::path::PathBuf;

use ftc_core::metrics::RunMetrics;
use ftc_core::run::{resolve_robot, AnyRun, RecordedRun, SharedPrefix};
use ftc_core::scenario::{RunSpec, Scenario, ScenarioError, SCENARIOS};
use rayon::prelude::*;

use crate::Error;

/// A run to do: what to run, the scenario, and the folder its robot files are relative to.
#[derive(Clone, Debug)]
pub struct Job {
    /// Controller, observers, id.
    pub spec: RunSpec,
    /// The scenario, validated when the job is built.
    pub scenario: Scenario,
    /// The scenario file's folder (robot files are relative to it).
    pub base_dir: PathBuf,
}

impl Job {
    /// A job whose robot files (if any) are relative to the current directory.
    pub fn builtin(spec: RunSpec, scenario: Scenario) -> Self {
        Job { spec, scenario, base_dir: PathBuf::from(".") }
    }

    /// The job's blocks, built on the robot its scenario names.
    pub fn build(&self) -> Result<AnyRun, Error> {
        let robot = resolve_robot(&self.scenario, &self.base_dir)?;
        Ok(AnyRun::build(&self.scenario, &self.spec, &robot)?)
    }

    /// This run's metrics only, on this thread: built and simulated as [`run_all`] does, with
    /// the samples folded into the metrics instead of a recording.
    pub fn metrics(&self) -> Result<RunMetrics, Error> {
        metrics_lockstep(std::slice::from_ref(self), None).pop().unwrap_or_else(|| Err(Error::Input("internal: the run returned no metrics".into())))
    }
}

/// A finished run with everything the output files need.
pub struct RunOutput {
    /// What was run.
    pub spec: RunSpec,
    /// The scenario it ran.
    pub scenario: Scenario,
    /// Every sample, its metrics, its observers' names and how long it took.
    pub record: RecordedRun,
}

/// Builds every run first, so that a bad name or value fails before any simulation starts,
/// then simulates them in parallel; results in the order given.
pub fn run_all(jobs: Vec<Job>) -> Result<Vec<RunOutput>, Error> {
    let mut built = Vec::with_capacity(jobs.len());
    for job in jobs {
        let run = job.build()?;
        built.push((job, run));
    }
    Ok(built
        .into_par_iter()
        .map(|(job, run)| {
            let record = run.simulate(&job.spec, &job.scenario);
            RunOutput { spec: job.spec, scenario: job.scenario, record }
        })
        .collect())
}

/// The metrics of several jobs, one result per job in their order, each what the job gives
/// alone: jobs of one arm type run in lockstep groups so that their plants integrate together
/// (a sweep's cases), each continued from `prefix` when it fits, with bit-identical results.
/// A job that cannot be built gets its error.
pub fn metrics_lockstep(jobs: &[Job], prefix: Option<&SharedPrefix>) -> Vec<Result<RunMetrics, Error>> {
    let mut out: Vec<Option<Result<RunMetrics, Error>>> = jobs.iter().map(|_| None).collect();
    let mut built = Vec::new();
    let mut index = Vec::new();
    for (i, job) in jobs.iter().enumerate() {
        match job.build() {
            Ok(run) => {
                built.push((&job.spec, &job.scenario, run));
                index.push(i);
            }
            Err(e) => out[i] = Some(Err(e)),
        }
    }
    for (i, m) in index.into_iter().zip(AnyRun::metrics_lockstep(built, prefix)) {
        out[i] = Some(Ok(m));
    }
    out.into_iter().map(|m| m.unwrap_or_else(|| Err(Error::Input("internal: a case returned no metrics".into())))).collect()
}

/// The first `samples` samples of `job`, for other jobs alike to continue from; None if it
/// cannot be built or stops within them.
pub fn shared_prefix(job: &Job, samples: usize) -> Option<SharedPrefix> {
    job.build().ok()?.into_prefix(&job.scenario, samples)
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
    Scenario::builtin(name).ok_or_else(|| ScenarioError::UnknownName { what: "scenario", name: name.into(), valid: SCENARIOS.to_vec() })
}

/// Runs of built-in scenarios, looked up by name.
pub fn builtin_jobs(specs: &[RunSpec]) -> Result<Vec<Job>, ScenarioError> {
    specs.iter().map(|s| Ok(Job::builtin(s.clone(), builtin_scenario(&s.scenario)?))).collect()
}

/// The six runs of `ftc paper`.
pub fn paper_jobs() -> Result<Vec<Job>, ScenarioError> {
    builtin_jobs(&RunSpec::paper_runs())
}
