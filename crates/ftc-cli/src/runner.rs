//! Runs RunSpecs (in parallel across cores) and keeps what each produced.

use std::time::Instant;

use ftc_core::metrics::{self, RunMetrics};
use ftc_core::scenario::{RunSpec, Scenario, ScenarioError, N};
use ftc_core::sim::{simulate, SimResult};
use rayon::prelude::*;

pub struct RunOutput {
    pub spec: RunSpec,
    pub scenario: Scenario,
    pub result: SimResult<N>,
    pub metrics: RunMetrics,
    pub wall_seconds: f64,
}

/// Runs of built-in scenarios, looked up by name.
pub fn builtin_jobs(specs: &[RunSpec]) -> Result<Vec<(RunSpec, Scenario)>, ScenarioError> {
    specs.iter().map(|s| Ok((s.clone(), builtin_scenario(&s.scenario)?))).collect()
}

/// Builds every run first, so that a bad name or value fails before any simulation starts;
/// results come back in the order given, whatever the thread count.
pub fn run_all(jobs: Vec<(RunSpec, Scenario)>) -> Result<Vec<RunOutput>, ScenarioError> {
    let mut prepared = Vec::with_capacity(jobs.len());
    for (spec, scenario) in jobs {
        let run = scenario.build(&spec)?;
        prepared.push((spec, scenario, run));
    }
    Ok(prepared
        .into_par_iter()
        .map(|(spec, scenario, mut p)| {
            let start = Instant::now();
            let result = simulate(&p.plant, &p.nominal, &p.trajectory, p.controller.as_mut(), &mut p.observers, &p.timing, &p.limits, p.x0);
            let wall_seconds = start.elapsed().as_secs_f64();
            let metrics = metrics::compute(&spec, &scenario, &result);
            RunOutput { spec, scenario, result, metrics, wall_seconds }
        })
        .collect())
}

/// Built-in scenario by name, with the list of valid names otherwise.
pub fn builtin_scenario(name: &str) -> Result<Scenario, ScenarioError> {
    Scenario::builtin(name).ok_or_else(|| ScenarioError::UnknownName { what: "scenario", name: name.into(), valid: ftc_core::scenario::SCENARIOS.to_vec() })
}
