//! `ftc.OnlineController`: the scenario's online block (ftc_core::online, the same one `ftc
//! run` and the C ABI drive) for a user's own loop: a MuJoCo model, a robot driver.

use ftc_core::control::Reference;
use ftc_core::observer::{AlarmKind, IdentifiedKind};
use ftc_core::online::{Role, Status};
use ftc_core::robot::{Arm, ArmVisitorMut};
use ftc_core::run::{AnyRun, Built, BuiltRun};
use ftc_core::state::JointState;
use nalgebra::SVector;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::arrays;
use crate::runs::{build_run, scenario_arg};

/// The step statuses as the module's constants (`ftc.STATUS_SAMPLES_MISSED`, ...), the C
/// API's `FTC_*` names with STATUS_ for FTC_.
pub const STATUS_CONSTANTS: [(&str, Status); 11] = [
    ("STATUS_OK", Status::Ok),
    ("STATUS_NON_FINITE_MEASUREMENT", Status::NonFiniteMeasurement),
    ("STATUS_MEASUREMENT_OUT_OF_RANGE", Status::MeasurementOutOfRange),
    ("STATUS_NON_FINITE_TORQUE", Status::NonFiniteTorque),
    ("STATUS_SINGULAR_MASS_MATRIX", Status::SingularMassMatrix),
    ("STATUS_OBSERVER_DIVERGED", Status::ObserverDiverged),
    ("STATUS_SAMPLES_MISSED", Status::SamplesMissed),
    ("STATUS_EARLY_SAMPLE", Status::EarlySample),
    ("STATUS_REPEATED_TIMESTAMP", Status::RepeatedTimestamp),
    ("STATUS_BACKWARD_TIMESTAMP", Status::BackwardTimestamp),
    ("STATUS_CLOCK_JUMP", Status::ClockJump),
];

/// One step's inputs, in the caller's slices.
struct Step<'a> {
    t: f64,
    q: &'a [f64],
    qd: &'a [f64],
    reference: Option<[&'a [f64]; 3]>,
}

/// Torque to apply, status code, and the status message (empty on success).
type StepOut = (Vec<f64>, i32, String);

impl ArmVisitorMut<Built> for Step<'_> {
    type Output = StepOut;
    fn visit<R: Arm<N>, const N: usize>(self, run: &mut BuiltRun<R, N>) -> StepOut {
        let v = |s: &[f64]| SVector::<f64, N>::from_column_slice(s);
        let x = JointState { q: v(self.q), qd: v(self.qd) };
        let result = match self.reference {
            Some([q, qd, qdd]) => run.online.step_with_reference(self.t, &x, &Reference { q: v(q), qd: v(qd), qdd: v(qdd) }),
            None => run.online.step(self.t, &x),
        };
        match result {
            Ok(tau) => (tau.as_slice().to_vec(), 0, String::new()),
            Err(e) => (e.tau.as_slice().to_vec(), e.status.code(), e.to_string()),
        }
    }
}

struct Reset;

impl ArmVisitorMut<Built> for Reset {
    type Output = ();
    fn visit<R: Arm<N>, const N: usize>(self, run: &mut BuiltRun<R, N>) {
        run.online.reset();
    }
}

/// Per observer: name, role, estimate, gain, alarms, identification kind, loss, loss std,
/// each alarm's label ("actuator" / "sensor"), and the residual with its unit and bound.
type Diag = (String, &'static str, Vec<f64>, Vec<f64>, Vec<bool>, Vec<Option<&'static str>>, Vec<f64>, Vec<f64>, Vec<Option<&'static str>>, (Vec<f64>, &'static str, Vec<f64>, Vec<f64>));

struct Diagnose;

impl ArmVisitorMut<Built> for Diagnose {
    type Output = Vec<Diag>;
    fn visit<R: Arm<N>, const N: usize>(self, run: &mut BuiltRun<R, N>) -> Vec<Diag> {
        run.online
            .observers()
            .iter()
            .map(|s| {
                let d = s.diagnosis();
                let kind = d.identification.iter().map(|j| j.kind.map(|k| if k == IdentifiedKind::Loss { "loss" } else { "additive" })).collect();
                let role = if s.role == Role::Driver { "driver" } else { "monitor" };
                let label = d.kind.iter().map(|k| k.map(AlarmKind::name)).collect();
                let residual = (d.residual.as_slice().to_vec(), s.observer.residual_unit(), d.residual_bound.as_slice().to_vec(), d.loss_statistic.as_slice().to_vec());
                (s.name().to_string(), role, d.estimate.as_slice().to_vec(), d.gain.as_slice().to_vec(), d.alarm.to_vec(), kind, d.identification.iter().map(|j| j.loss).collect(), d.identification.iter().map(|j| j.loss_std).collect(), label, residual)
            })
            .collect()
    }
}

/// The sensor-consistency residual, its latched alarm and the alarm's time, per joint.
type SensorDiag = (Vec<f64>, Vec<bool>, Vec<Option<f64>>);

struct DiagnoseSensors;

impl ArmVisitorMut<Built> for DiagnoseSensors {
    type Output = SensorDiag;
    fn visit<R: Arm<N>, const N: usize>(self, run: &mut BuiltRun<R, N>) -> SensorDiag {
        let m = run.online.sensor_monitor();
        (m.residual().as_slice().to_vec(), m.alarm().to_vec(), m.alarm_time().to_vec())
    }
}

/// Per joint: the channels reconstructed, since when, and whether a safe stop is asked for.
type Reconstruction = (Vec<Option<&'static str>>, Vec<Option<f64>>, Vec<bool>);

struct Reconstructions;

impl ArmVisitorMut<Built> for Reconstructions {
    type Output = Reconstruction;
    fn visit<R: Arm<N>, const N: usize>(self, run: &mut BuiltRun<R, N>) -> Reconstruction {
        let joints = run.online.accommodation().map(|a| *a.joints()).unwrap_or([Default::default(); N]);
        (joints.iter().map(|j| j.channel.map(|c| c.name())).collect(), joints.iter().map(|j| j.since).collect(), joints.iter().map(|j| j.safe_stop).collect())
    }
}

struct Scalings;

impl ArmVisitorMut<Built> for Scalings {
    type Output = Option<ftc_core::online::ScalingState>;
    fn visit<R: Arm<N>, const N: usize>(self, run: &mut BuiltRun<R, N>) -> Self::Output {
        run.online.time_scaling().copied()
    }
}

/// The online fault-tolerant controller of a scenario: call `step(t, q, qd)` once per control
/// period (`sample_period`), at t = 0, h, 2h, ...; it returns the torque to apply. A step that
/// cannot be trusted (non-finite or out-of-range measurement, non-finite law output, singular
/// M, diverged observer, a backward or jumping t) still returns a finite torque, the
/// scenario's safe output (`[online] bad_measurement`), and sets `status` (0 = ok) and
/// `status_message`. The block measures its clock: within 10 % of h the status is 0; a missed
/// sample (6) or an early one (7) come with the law's valid torque (`torque_valid`).
#[pyclass(module = "ftc._native", unsendable)]
pub struct OnlineController {
    run: AnyRun,
    dof: usize,
    sample_period: f64,
    status: i32,
    message: String,
}

#[pymethods]
impl OnlineController {
    #[new]
    #[pyo3(signature = (scenario, controller=None, observer=None, monitors=None))]
    fn new(py: Python<'_>, scenario: &Bound<'_, PyAny>, controller: Option<String>, observer: Option<String>, monitors: Option<Vec<String>>) -> PyResult<Self> {
        let s = scenario_arg(py, scenario)?;
        let spec = ftc_run::jobs::run_spec(&s.inner, controller, observer, monitors.unwrap_or_default());
        let run = build_run(py, &s, &spec)?;
        Ok(Self { run, dof: s.inner.dof(), sample_period: s.inner.timing.sample_period, status: 0, message: String::new() })
    }

    /// Joint count.
    #[getter]
    fn dof(&self) -> usize {
        self.dof
    }

    /// The control period h the scenario's observers integrate over, s.
    #[getter]
    fn sample_period(&self) -> f64 {
        self.sample_period
    }

    /// Status code of the last step: 0 ok, 1 non-finite measurement, 2 out of range,
    /// 3 non-finite torque, 4 singular mass matrix, 5 observer diverged, 6 samples missed,
    /// 7 early sample, 8 repeated timestamp, 9 backward timestamp, 10 clock jump (the
    /// module's STATUS_* constants).
    #[getter]
    fn status(&self) -> i32 {
        self.status
    }

    /// Whether the last step's torque is the control law's, to apply as on success: status
    /// 0, 6 (samples missed) or 7 (early sample).
    #[getter]
    fn torque_valid(&self) -> bool {
        Status::ALL.get(self.status as usize).is_some_and(|s| s.torque_is_valid())
    }

    #[getter]
    fn status_message(&self) -> &str {
        &self.message
    }

    /// The torque for sample time t from the measured q, qd (shape (dof,)); `reference`, if
    /// given, is (q_d, qd_d, qdd_d) instead of the scenario's trajectory.
    #[pyo3(signature = (t, q, qd, reference=None))]
    fn step<'py>(&mut self, py: Python<'py>, t: f64, q: &Bound<'py, PyAny>, qd: &Bound<'py, PyAny>, reference: Option<(Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>)>) -> PyResult<Bound<'py, PyAny>> {
        let q = self.joint_values(q, "q")?;
        let qd = self.joint_values(qd, "qd")?;
        let r = match &reference {
            Some((a, b, c)) => Some([self.joint_values(a, "reference[0] (q_d)")?, self.joint_values(b, "reference[1] (qd_d)")?, self.joint_values(c, "reference[2] (qdd_d)")?]),
            None => None,
        };
        if !t.is_finite() {
            return Err(PyValueError::new_err(format!("t = {t}: the sample time must be finite")));
        }
        let step = Step { t, q: &q, qd: &qd, reference: r.as_ref().map(|[a, b, c]| [a.as_slice(), b.as_slice(), c.as_slice()]) };
        let (tau, status, message) = self.run.visit_mut(step);
        (self.status, self.message) = (status, message);
        arrays::array(py, vec![self.dof], tau)
    }

    /// Back to the initial state; observers restart from the next measured velocity.
    fn reset(&mut self) {
        self.run.visit_mut(Reset);
        (self.status, self.message) = (0, String::new());
    }

    /// Per observer (driver first): name, role, omega_hat, gain, alarm, and the identification
    /// kind ("additive" / "loss" / None), loss and loss_std, and `alarm_kind` per joint
    /// ("actuator" / "sensor" / None, see `sensor_diagnosis`), and `residual` in
    /// `residual_unit` (Omega_hat in rad/s^2; the momentum observer's r in N m) with
    /// `residual_bound`, the bound of a healthy residual from the scenario's `[uncertainty]`
    /// (zeros without one; the adaptive threshold adds it), and `loss_statistic`, the t
    /// statistic of the loss fit over the identification's window, after the last step.
    fn diagnosis<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let out = PyList::empty(py);
        for (name, role, est, gain, alarm, kind, loss, std, label, (residual, unit, bound, loss_statistic)) in self.run.visit_mut(Diagnose) {
            let d = PyDict::new(py);
            d.set_item("name", name)?;
            d.set_item("role", role)?;
            d.set_item("omega_hat", arrays::array(py, vec![self.dof], est)?)?;
            d.set_item("gain", arrays::array(py, vec![self.dof], gain)?)?;
            d.set_item("alarm", alarm)?;
            d.set_item("kind", kind)?;
            d.set_item("loss", arrays::array(py, vec![self.dof], loss)?)?;
            d.set_item("loss_std", arrays::array(py, vec![self.dof], std)?)?;
            d.set_item("alarm_kind", label)?;
            d.set_item("residual", arrays::array(py, vec![self.dof], residual)?)?;
            d.set_item("residual_unit", unit)?;
            d.set_item("residual_bound", arrays::array(py, vec![self.dof], bound)?)?;
            d.set_item("loss_statistic", arrays::array(py, vec![self.dof], loss_statistic)?)?;
            out.append(d)?;
        }
        Ok(out)
    }

    /// The sensor-fault residual after the last step: `residual` (rad, the measured q's change
    /// over the window minus the trapezoid integral of the measured qd), the latched `alarm`
    /// and `alarm_time` (s or None) per joint.
    fn sensor_diagnosis<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let (residual, alarm, time) = self.run.visit_mut(DiagnoseSensors);
        let d = PyDict::new(py);
        d.set_item("residual", arrays::array(py, vec![self.dof], residual)?)?;
        d.set_item("alarm", alarm)?;
        d.set_item("alarm_time", time)?;
        Ok(d)
    }

    /// The sensor-fault accommodation after the last step (`[online] sensor_accommodation =
    /// "reconstruct"`), per joint: `channel` ("position", "velocity", "both" or None: the
    /// measurement was used), `since` (s or None) and `safe_stop` (a reconstruction from the
    /// model alone outlived `reconstruction_model_horizon`). All None / False with it off.
    fn reconstruction<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let (channel, since, safe_stop) = self.run.visit_mut(Reconstructions);
        let d = PyDict::new(py);
        d.set_item("channel", channel)?;
        d.set_item("since", since)?;
        d.set_item("safe_stop", safe_stop)?;
        Ok(d)
    }

    /// The time scaling of the block's reference after the last step (`[online] time_scaling =
    /// "dynamic"`): `path_time` (s), `speed` (ds/dt), `stopping` (the safe stop holds it, until
    /// `reset`), `hold_fits` (the torque at rest there fits the limits); None with it off.
    fn time_scaling<'py>(&mut self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(s) = self.run.visit_mut(Scalings) else { return Ok(None) };
        let d = PyDict::new(py);
        d.set_item("path_time", s.path_time)?;
        d.set_item("speed", s.speed)?;
        d.set_item("stopping", s.stopping)?;
        d.set_item("hold_fits", s.hold_fits)?;
        Ok(Some(d))
    }
}

impl OnlineController {
    /// One joint vector, NaN allowed (the block answers it with a status, not an exception).
    fn joint_values(&self, obj: &Bound<'_, PyAny>, arg: &str) -> PyResult<Vec<f64>> {
        let v = arrays::values(obj, arg)?;
        if v.shape != [self.dof] {
            return Err(PyValueError::new_err(format!("{arg}: got shape {:?}; expected ({},) for this {}-joint controller", v.shape, self.dof, self.dof)));
        }
        Ok(v.data)
    }
}
