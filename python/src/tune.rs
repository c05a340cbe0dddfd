//! `ftc.tune`: the CLI's tuner (`ftc_run::tune`) with the report as tune.json's text.

use std::path::PathBuf;

use ftc_run::tune::{self, cost::CostWeights, Options, TuneScenario};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::runs::scenario_arg;

/// tune.json's text of tuning `law` on the scenarios (Scenario, built-in name or path), with
/// `weights` (torque, chatter, limits, incomplete; None: the default); with `out`, the files too.
#[pyfunction]
#[pyo3(signature = (law, scenarios, budget, seed, sigma0, weights, out=None))]
#[allow(clippy::too_many_arguments)]
pub fn tune_json(py: Python<'_>, law: String, scenarios: Vec<Bound<'_, PyAny>>, budget: usize, seed: u64, sigma0: f64, weights: [Option<f64>; 4], out: Option<PathBuf>) -> PyResult<String> {
    let scenarios = scenarios.iter().map(|s| scenario_arg(py, s).map(|s| TuneScenario { scenario: s.inner.clone(), base_dir: s.base_dir.clone() })).collect::<PyResult<Vec<_>>>()?;
    let d = CostWeights::default();
    let [torque, chatter, limits, incomplete] = weights;
    let weights = CostWeights { torque: torque.unwrap_or(d.torque), chatter: chatter.unwrap_or(d.chatter), limits: limits.unwrap_or(d.limits), incomplete: incomplete.unwrap_or(d.incomplete) };
    let o = Options { seed, weights, sigma0, ..Options::new(&law, scenarios, budget) };
    let report = py.detach(|| match &out {
        Some(dir) => tune::run(&o, dir),
        None => tune::tune(&o),
    });
    let report = report.map_err(|e| PyValueError::new_err(e.to_string()))?;
    serde_json::to_string_pretty(&report).map_err(|e| PyValueError::new_err(e.to_string()))
}
