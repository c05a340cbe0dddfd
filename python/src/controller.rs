//! A Python callable as a controller of the library's loop: `fn(t, q, qd, reference, nominal)
//! -> tau`, called once per control sample with the GIL taken for that call only. The
//! observers, faults, recording and metrics are those of the built-in controllers.
//!
//! The loop has no way to stop on an error other than a non-finite torque, so an exception
//! (or a return of the wrong shape or type) is kept here and the sample answers NaN: the loop
//! stops at that sample, keeping every sample before, and `ftc.run` raises the kept error.

use std::sync::{Arc, Mutex};

use ftc_core::control::{Controller, Reference as CoreReference};
use ftc_core::state::JointState;
use ftc_core::robot::DynamicsTerms;
use nalgebra::SVector;
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

use crate::arrays;

/// The desired trajectory at the sample: arrays `q`, `qd`, `qdd` (dof,).
#[pyclass(module = "ftc._native", frozen, get_all)]
pub struct Reference {
    q: Py<PyArray1<f64>>,
    qd: Py<PyArray1<f64>>,
    qdd: Py<PyArray1<f64>>,
}

#[pymethods]
impl Reference {
    fn __getitem__(&self, py: Python<'_>, key: &str) -> PyResult<Py<PyArray1<f64>>> {
        match key {
            "q" => Ok(self.q.clone_ref(py)),
            "qd" => Ok(self.qd.clone_ref(py)),
            "qdd" => Ok(self.qdd.clone_ref(py)),
            _ => Err(pyo3::exceptions::PyKeyError::new_err(format!("{key}: a reference has q, qd, qdd"))),
        }
    }
}

/// The nominal model at the sampled state: `M` (dof, dof) and `bias` = C(q, qd) qd + G(q) (dof,).
#[pyclass(module = "ftc._native", frozen, get_all)]
pub struct Nominal {
    #[pyo3(name = "M")]
    m: Py<PyArray2<f64>>,
    bias: Py<PyArray1<f64>>,
}

#[pymethods]
impl Nominal {
    fn __getitem__(&self, py: Python<'_>, key: &str) -> PyResult<Py<PyAny>> {
        match key {
            "M" => Ok(self.m.clone_ref(py).into_any()),
            "bias" => Ok(self.bias.clone_ref(py).into_any()),
            _ => Err(pyo3::exceptions::PyKeyError::new_err(format!("{key}: nominal terms are M and bias"))),
        }
    }
}

/// The first error of a run's Python controller, with the sample time it happened at.
pub type ErrorSlot = Arc<Mutex<Option<(f64, PyErr)>>>;

/// Makes the controller for the joint count the run was dispatched on.
pub struct Factory {
    pub callable: Py<PyAny>,
    pub sample_period: f64,
    pub error: ErrorSlot,
}

impl ftc_core::run::ControllerFactory for Factory {
    fn make<const N: usize>(&self) -> Box<dyn Controller<N>> {
        let callable = Python::attach(|py| self.callable.clone_ref(py));
        Box::new(PyController::<N> { callable, h: self.sample_period, k: 0, error: self.error.clone() })
    }
}

struct PyController<const N: usize> {
    callable: Py<PyAny>,
    h: f64,
    /// Samples seen; the loop calls the controller exactly once per sample, t = k h.
    k: usize,
    error: ErrorSlot,
}

impl<const N: usize> PyController<N> {
    fn call(&self, py: Python<'_>, t: f64, x: &JointState<N>, r: &CoreReference<N>, d: &DynamicsTerms<N>) -> PyResult<SVector<f64, N>> {
        let v = |s: &SVector<f64, N>| PyArray1::from_slice(py, s.as_slice()).unbind();
        let reference = Reference { q: v(&r.q), qd: v(&r.qd), qdd: v(&r.qdd) };
        let m = PyArray1::from_slice(py, d.m.transpose().as_slice()).reshape([N, N])?.unbind();
        let nominal = Nominal { m, bias: v(&d.bias) };
        let out = self.callable.bind(py).call1((t, PyArray1::from_slice(py, x.q.as_slice()), PyArray1::from_slice(py, x.qd.as_slice()), reference, nominal))?;
        let got = arrays::values(&out, "controller return value").map_err(|e| {
            let msg = format!("the controller returned {}: {}; expected an array of {N} torques (N m), shape ({N},)", describe(&out), e.value(py));
            if e.is_instance_of::<PyTypeError>(py) { PyTypeError::new_err(msg) } else { PyValueError::new_err(msg) }
        })?;
        if got.shape.as_slice() != [N] {
            return Err(PyValueError::new_err(format!("the controller returned shape {:?}; expected ({N},), one torque per joint (N m)", got.shape)));
        }
        Ok(SVector::from_column_slice(&got.data))
    }
}

fn describe(v: &Bound<'_, PyAny>) -> String {
    let ty = v.get_type().name().map_or("?".to_string(), |n| n.to_string());
    let repr = v.repr().map_or("?".to_string(), |r| r.to_string());
    let short: String = repr.chars().take(60).collect();
    format!("a {ty} ({short})")
}

impl<const N: usize> Controller<N> for PyController<N> {
    fn name(&self) -> &'static str {
        "python"
    }

    fn uses_compensation(&self) -> bool {
        false
    }

    fn torque(&mut self, x: &JointState<N>, r: &CoreReference<N>, d: &DynamicsTerms<N>, _c: &SVector<f64, N>) -> SVector<f64, N> {
        let t = self.k as f64 * self.h;
        self.k += 1;
        match Python::attach(|py| self.call(py, t, x, r, d)) {
            Ok(tau) => tau,
            Err(e) => {
                if let Ok(mut slot) = self.error.lock() {
                    slot.get_or_insert((t, e));
                }
                SVector::repeat(f64::NAN)
            }
        }
    }
}
