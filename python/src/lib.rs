//! `ftc._native`: the compiled part of the Python package `ftc`. The pure-Python layer
//! (`python/ftc/__init__.py`) wraps runs in a `Result` class and adds pyarrow / pandas /
//! matplotlib conveniences; everything numeric happens here, in ftc-core and ftc-dynamics.

mod arrays;
mod controller;
mod cosim;
mod online;
mod robot;
mod runs;
mod scenario;
mod sweep;
mod tune;

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

pyo3::create_exception!(ftc, ScenarioError, pyo3::exceptions::PyValueError, "A scenario problem; `.problems` lists every one (file, line, key, value, allowed).");

/// Runs a scenario and returns `(result, error)`: `error` is the exception a Python
/// controller raised (the run stopped at that sample), None otherwise; `error_time` its time.
#[pyfunction]
#[pyo3(signature = (scenario, controller=None, observer=None, monitors=None))]
fn run<'py>(py: Python<'py>, scenario: &Bound<'py, PyAny>, controller: Option<&Bound<'py, PyAny>>, observer: Option<String>, monitors: Option<Vec<String>>) -> PyResult<Bound<'py, PyTuple>> {
    let (result, failure) = runs::run_one(py, scenario, controller, observer, monitors)?;
    let (t, e) = match failure {
        Some((t, e)) => (Some(t), Some(e.into_value(py).into_any())),
        None => (None, None),
    };
    PyTuple::new(py, [result.into_any().unbind(), e.into_pyobject(py)?.unbind(), t.into_pyobject(py)?.unbind()])
}

/// The paper's six runs in parallel (list of result dicts); with `out`, the files of `ftc paper --out`.
#[pyfunction]
#[pyo3(signature = (out=None, figures=true))]
fn paper(py: Python<'_>, out: Option<PathBuf>, figures: bool) -> PyResult<Bound<'_, PyList>> {
    runs::paper(py, out, figures)
}

/// `ftc bounds --json` text of a scenario (Scenario, built-in name or path).
#[pyfunction]
fn bounds_json(py: Python<'_>, scenario: &Bound<'_, PyAny>) -> PyResult<String> {
    runs::bounds_json(py, scenario)
}

/// Built-in names: scenarios, robots, controllers, observers.
#[pyfunction]
fn names(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("scenarios", ftc_core::scenario::SCENARIOS.to_vec())?;
    d.set_item("robots", ftc_core::scenario::ROBOTS.to_vec())?;
    d.set_item("controllers", ftc_core::scenario::CONTROLLERS.to_vec())?;
    d.set_item("observers", ftc_core::scenario::OBSERVERS.to_vec())?;
    Ok(d)
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("ScenarioError", m.py().get_type::<ScenarioError>())?;
    m.add_class::<robot::Robot>()?;
    m.add_class::<scenario::Scenario>()?;
    m.add_class::<online::OnlineController>()?;
    for (name, status) in online::STATUS_CONSTANTS {
        m.add(name, status.code())?;
    }
    m.add_class::<scenario::Problem>()?;
    m.add_class::<controller::Reference>()?;
    m.add_class::<controller::Nominal>()?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(cosim::cosimulate, m)?)?;
    m.add_function(wrap_pyfunction!(cosim::plant_mjcf, m)?)?;
    m.add_function(wrap_pyfunction!(cosim::plant_terms, m)?)?;
    m.add_function(wrap_pyfunction!(cosim::path_torque_terms, m)?)?;
    m.add_function(wrap_pyfunction!(cosim::fault_envelopes, m)?)?;
    m.add_function(wrap_pyfunction!(paper, m)?)?;
    m.add_function(wrap_pyfunction!(bounds_json, m)?)?;
    m.add_function(wrap_pyfunction!(names, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_layout, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_cases, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_to_dir, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_begin, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_case_lines, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_finish, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::evaluate_to_dir, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::campaign_run, m)?)?;
    m.add_function(wrap_pyfunction!(tune::tune_json, m)?)?;
    m.add_function(wrap_pyfunction!(tune::benchmark_json, m)?)?;
    m.add_function(wrap_pyfunction!(cosim::campaign_lines_on, m)?)?;
    Ok(())
}
