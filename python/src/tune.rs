//! `ftc.tune` and `ftc.benchmark`: the CLI's tuner (`ftc_run::tune`) and benchmark
//! (`ftc_run::benchmark`), each report as its JSON file's text.

use std::path::PathBuf;

use ftc_run::benchmark;
use ftc_run::tune::{self, cost::CostWeights, Options, TuneScenario};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::runs::scenario_arg;

/// The cost's weights (torque, chatter, limits, incomplete), None keeping the default.
pub fn weights_arg(weights: [Option<f64>; 4]) -> CostWeights {
    let d = CostWeights::default();
    let [torque, chatter, limits, incomplete] = weights;
    CostWeights { torque: torque.unwrap_or(d.torque), chatter: chatter.unwrap_or(d.chatter), limits: limits.unwrap_or(d.limits), incomplete: incomplete.unwrap_or(d.incomplete) }
}

/// benchmark.json's text of `ftc benchmark` over these arms (Scenario, built-in name or path;
/// empty: the default three), laws and conditions (empty: all); with `out`, the files too.
#[pyfunction]
#[pyo3(signature = (arms, laws, conditions, budget, seed, weights, out=None))]
#[allow(clippy::too_many_arguments)]
pub fn benchmark_json(py: Python<'_>, arms: Vec<Bound<'_, PyAny>>, laws: Vec<String>, conditions: Vec<String>, budget: usize, seed: u64, weights: [Option<f64>; 4], out: Option<PathBuf>) -> PyResult<String> {
    let err = |e: ftc_run::Error| PyValueError::new_err(e.to_string());
    let arms = arms.iter().map(|s| scenario_arg(py, s).map(|s| TuneScenario { scenario: s.inner.clone(), base_dir: s.base_dir.clone() })).collect::<PyResult<Vec<_>>>()?;
    let o = benchmark::Options { budget, seed, weights: weights_arg(weights), ..benchmark::Options::default_set().map_err(err)?.restricted(arms, laws, conditions) };
    o.check().map_err(err)?;
    let report = py.detach(|| {
        if let Some(dir) = &out {
            benchmark::prepare(dir)?;
        }
        let r = benchmark::benchmark(&o, &ftc_run::NoProgress)?;
        if let Some(dir) = &out {
            benchmark::write(&r, dir)?;
        }
        Ok::<_, ftc_run::Error>(r)
    });
    serde_json::to_string_pretty(&report.map_err(err)?).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// tune.json's text of tuning `law` on the scenarios (Scenario, built-in name or path), with
/// `weights` (torque, chatter, limits, incomplete; None: the default); with `out`, the files too.
#[pyfunction]
#[pyo3(signature = (law, scenarios, budget, seed, sigma0, weights, out=None))]
#[allow(clippy::too_many_arguments)]
pub fn tune_json(py: Python<'_>, law: String, scenarios: Vec<Bound<'_, PyAny>>, budget: usize, seed: u64, sigma0: f64, weights: [Option<f64>; 4], out: Option<PathBuf>) -> PyResult<String> {
    let scenarios = scenarios.iter().map(|s| scenario_arg(py, s).map(|s| TuneScenario { scenario: s.inner.clone(), base_dir: s.base_dir.clone() })).collect::<PyResult<Vec<_>>>()?;
    let o = Options { seed, weights: weights_arg(weights), sigma0, ..Options::new(&law, scenarios, budget) };
    let report = py.detach(|| match &out {
        Some(dir) => tune::run(&o, dir),
        None => tune::tune(&o),
    });
    let report = report.map_err(|e| PyValueError::new_err(e.to_string()))?;
    serde_json::to_string_pretty(&report).map_err(|e| PyValueError::new_err(e.to_string()))
}
