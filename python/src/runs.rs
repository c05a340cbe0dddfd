//! `ftc.run`, `ftc.paper`, `ftc.bounds`: the CLI's runs (same jobs, same dispatch, same
//! metrics) with the GIL released while they simulate.

use std::path::PathBuf;

use ftc_core::run::{resolve_robot, AnyRun};
use ftc_core::scenario::RunSpec;
use ftc_run::jobs::{self, Job, RunOutput};
use ftc_run::run_files;
use numpy::ndarray::Array2;
use numpy::IntoPyArray;
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::controller::{ErrorSlot, Factory};
use crate::scenario::{core_error, Scenario};

/// The scenario argument: a Scenario, a built-in name, or a path to a TOML file.
pub fn scenario_arg(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<Scenario> {
    if let Ok(s) = obj.cast::<Scenario>() {
        return Ok(s.borrow().clone());
    }
    if let Ok(name) = obj.extract::<String>() {
        if ftc_core::scenario::SCENARIOS.contains(&name.as_str()) {
            return Scenario::builtin_named(py, &name);
        }
    }
    match obj.extract::<PathBuf>() {
        Ok(p) if p.extension().is_some_and(|e| e == "toml") || p.exists() => Scenario::load_path(py, &p),
        _ => Err(pyo3::exceptions::PyTypeError::new_err(format!(
            "scenario: got {}; expected an ftc.Scenario, a built-in name ({}) or the path of a scenario file (.toml)",
            obj.repr().map_or("?".into(), |r| r.to_string()),
            ftc_core::scenario::SCENARIOS.join(", ")
        ))),
    }
}

/// The built run of `spec` on the scenario's robot: robot problems as `ValueError`, scenario
/// problems as `ftc.ScenarioError`.
pub fn build_run(py: Python<'_>, s: &Scenario, spec: &RunSpec) -> PyResult<AnyRun> {
    let robot = resolve_robot(&s.inner, &s.base_dir).map_err(|e| PyValueError::new_err(e.to_string()))?;
    AnyRun::build(&s.inner, spec, &robot).map_err(|e| core_error(py, e))
}

/// The figures to draw with files, if asked for: this build's plotters, or an error when it
/// was built without the `figures` feature.
pub fn figure_hook(figures: bool) -> PyResult<Option<&'static dyn ftc_run::Figures>> {
    if !figures {
        return Ok(None);
    }
    #[cfg(feature = "figures")]
    return Ok(Some(&ftc_figures::Plotters));
    #[cfg(not(feature = "figures"))]
    Err(PyValueError::new_err("figures=True: this build of ftc has no figures (built without the `figures` feature); pass figures=False"))
}

/// One run's data for the Python `Result`: columns, units, a (columns, samples) array,
/// metrics.json's entry as text (parsed by `json`, so equal to the CLI's file).
pub fn result_dict<'py>(py: Python<'py>, r: &RunOutput) -> PyResult<Bound<'py, PyDict>> {
    let rec = &r.record.recording;
    let (rows, width) = (rec.rows(), rec.width());
    let mut data = Array2::<f64>::zeros((width, rows));
    for i in 0..rows {
        for (j, v) in rec.row(i).iter().enumerate() {
            data[(j, i)] = *v;
        }
    }
    let d = PyDict::new(py);
    d.set_item("id", &r.spec.id)?;
    d.set_item("columns", PyList::new(py, rec.columns().iter().map(|c| c.name.as_str()))?)?;
    d.set_item("units", PyList::new(py, rec.columns().iter().map(|c| c.unit))?)?;
    d.set_item("data", data.into_pyarray(py))?;
    d.set_item("metrics_json", serde_json::to_string(&r.record.metrics).map_err(|e| PyValueError::new_err(e.to_string()))?)?;
    d.set_item("observers", PyList::new(py, &r.record.observers)?)?;
    d.set_item("fault_onsets", r.scenario.fault_times())?;
    d.set_item("wall_seconds", r.record.simulation_seconds)?;
    Ok(d)
}

fn input_err(e: ftc_run::Error) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// Runs one scenario; `controller` is a name or a callable. Returns (result dict, the Python
/// controller's error if it raised).
#[allow(clippy::type_complexity)]
pub fn run_one<'py>(py: Python<'py>, scenario: &Bound<'py, PyAny>, controller: Option<&Bound<'py, PyAny>>, observer: Option<String>, monitors: Option<Vec<String>>) -> PyResult<(Bound<'py, PyDict>, Option<(f64, PyErr)>)> {
    let s = scenario_arg(py, scenario)?;
    let callable = controller.filter(|c| c.is_callable() && !c.is_instance_of::<pyo3::types::PyString>());
    let name = match (controller, &callable) {
        (_, Some(_)) => None,
        (Some(c), None) => Some(c.extract::<String>().map_err(|_| pyo3::exceptions::PyTypeError::new_err("controller: expected a name (ctc, nftsmc, gfxtsmc, smc, stsmc, asmc, tde, adrc) or a callable (t, q, qd, reference, nominal) -> tau"))?),
        (None, None) => None,
    };
    if callable.is_some() && observer.is_some() {
        return Err(PyValueError::new_err("observer: a Python controller takes no observer compensation; attach observers that only watch with monitors=[...]"));
    }
    // A Python controller is built in the place of CTC (which uses no compensation), then swapped.
    let mut spec = jobs::run_spec(&s.inner, name.or(callable.map(|_| "ctc".to_string())), observer, monitors.unwrap_or_default());
    let mut run = build_run(py, &s, &spec)?;
    let error: ErrorSlot = Default::default();
    if let Some(c) = callable {
        run.replace_controller(&Factory { callable: c.clone().unbind(), sample_period: s.inner.timing.sample_period, error: error.clone() });
        spec.controller = "python".into();
        spec.id = format!("{}-python", s.inner.name);
    }
    let scenario = s.inner.clone();
    let mut out = py.detach(move || {
        let record = run.simulate(&spec, &scenario);
        RunOutput { spec, scenario, record }
    });
    let failure = error.lock().ok().and_then(|mut e| e.take());
    if let (Some((t, e)), Some(stop)) = (&failure, out.record.metrics.stop.as_mut()) {
        stop.message = format!("the Python controller raised at t = {t:.4} s: {}", e.value(py));
    }
    Ok((result_dict(py, &out)?, failure))
}

/// An error of writing run files: bad input as `ValueError`, failures to write as `OSError`.
pub fn files_err(e: ftc_run::Error) -> PyErr {
    match e {
        ftc_run::Error::Output(_) | ftc_run::Error::Io { .. } | ftc_run::Error::Figure(_) => PyOSError::new_err(e.to_string()),
        _ => PyValueError::new_err(e.to_string()),
    }
}

/// The paper's six runs in parallel; with `out`, every file of `ftc paper --out`.
pub fn paper<'py>(py: Python<'py>, out: Option<PathBuf>, figures: bool) -> PyResult<Bound<'py, PyList>> {
    let jobs: Vec<Job> = jobs::builtin_jobs(&RunSpec::paper_runs()).map_err(|e| core_error(py, e))?;
    let hook = figure_hook(figures && out.is_some())?;
    let runs = py.detach(move || match out {
        Some(dir) => run_files::run_to_files(jobs, &dir, hook).map(|r| r.runs),
        None => jobs::run_all(jobs),
    });
    let runs = runs.map_err(files_err)?;
    PyList::new(py, runs.iter().map(|r| result_dict(py, r)).collect::<PyResult<Vec<_>>>()?)
}

/// `ftc bounds --json` of a scenario, as text.
pub fn bounds_json(py: Python<'_>, scenario: &Bound<'_, PyAny>) -> PyResult<String> {
    let s = scenario_arg(py, scenario)?;
    ftc_run::bounds_report::json_text(&s.inner).map_err(input_err)
}
