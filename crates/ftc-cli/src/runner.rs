//! Runs (in parallel across cores), each dispatched once on its robot model and joint count.

use std::time::Instant;

use ftc_core::metrics::{self, RunMetrics};
use ftc_core::robot::RobotModel;
use ftc_core::scenario::{PreparedRun, RunSpec, Scenario, ScenarioError};
use ftc_core::sim::Recording;
use rayon::prelude::*;

pub struct RunOutput {
    pub spec: RunSpec,
    pub scenario: Scenario,
    pub recording: Recording,
    pub metrics: RunMetrics,
    /// Observer names in slot order (driver first).
    pub observers: Vec<String>,
    pub wall_seconds: f64,
}

/// A run whose blocks are built: the robot type and joint count are fixed here, once.
pub enum Ready {
    Akb(PreparedRun<ftc_core::robot::Puma560Akb, 3>),
}

fn finish<R: RobotModel<N>, const N: usize>(spec: RunSpec, scenario: Scenario, mut p: PreparedRun<R, N>) -> RunOutput {
    let start = Instant::now();
    let result = p.simulate();
    let wall_seconds = start.elapsed().as_secs_f64();
    let metrics = metrics::compute(&spec, &scenario, &result);
    let observers = result.detection.iter().map(|(n, _)| n.to_string()).collect();
    RunOutput { spec, scenario, recording: result.recording, metrics, observers, wall_seconds }
}

pub fn prepare(spec: &RunSpec, scenario: &Scenario) -> Result<Ready, ScenarioError> {
    scenario.validate()?;
    Ok(Ready::Akb(scenario.build(spec)?))
}

/// Builds every run first, so that a bad name or value fails before any simulation starts;
/// results come back in the order given, whatever the thread count.
pub fn run_all(jobs: Vec<(RunSpec, Scenario)>) -> Result<Vec<RunOutput>, ScenarioError> {
    let mut prepared = Vec::with_capacity(jobs.len());
    for (spec, scenario) in jobs {
        let ready = prepare(&spec, &scenario)?;
        prepared.push((spec, scenario, ready));
    }
    Ok(prepared
        .into_par_iter()
        .map(|(spec, scenario, ready)| match ready {
            Ready::Akb(p) => finish(spec, scenario, p),
        })
        .collect())
}

/// Built-in scenario by name, with the list of valid names otherwise.
pub fn builtin_scenario(name: &str) -> Result<Scenario, ScenarioError> {
    Scenario::builtin(name).ok_or_else(|| ScenarioError::UnknownName { what: "scenario", name: name.into(), valid: ftc_core::scenario::SCENARIOS.to_vec() })
}

/// Runs of built-in scenarios, looked up by name.
pub fn builtin_jobs(specs: &[RunSpec]) -> Result<Vec<(RunSpec, Scenario)>, ScenarioError> {
    specs.iter().map(|s| Ok((s.clone(), builtin_scenario(&s.scenario)?))).collect()
}
