//! `ftc.cosim`: a scenario's run with an external plant (MuJoCo, driven from Python) in place of
//! ftc's own. The online block, the actuation delay, the recording, the metrics and the files
//! are the ones `ftc run` uses; only the `Plant` differs.

use std::cell::RefCell;
use std::path::PathBuf;
use std::time::Instant;

use ftc_core::fault::FaultKind;
use ftc_core::plant::{FaultyPlant, Plant};
use ftc_core::robot::{Arm, ArmVisitorMut, RobotModel};
use ftc_core::run::{AnyRun, Built, BuiltRun, GridRun, MetricsWithThresholdGrid, RecordedRun, resolve_robot};
use ftc_core::scenario::{RunSpec, Scenario as CoreScenario};
use ftc_core::state::JointState;
use ftc_core::trajectory::Trajectory;
use ftc_run::external_plant;
use ftc_run::jobs::{self, RunOutput};
use ftc_run::run_files;
use nalgebra::{SVector, Vector3};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::runs::{build_run, figure_hook, result_dict, scenario_arg};
use crate::scenario::core_error;

/// A Python plant object stepped once per sample. ftc's plant of the same scenario supplies
/// what is a function of time only: the faults' and tau_d's inputs at each sub-step's midpoint
/// (a held input is second-order accurate there), and the tool kinematics for the recording.
struct ExternalPlant<'a, 'py, R, const N: usize> {
    obj: Bound<'py, PyAny>,
    ftc: &'a FaultyPlant<R, N>,
    /// The first Python exception and the sample time it was raised at.
    error: &'a RefCell<Option<(f64, PyErr)>>,
}

/// The inputs of (1) at some times: loss-of-effectiveness scale, additive acceleration (literal
/// `-c tau` faults folded in with the held tau), tau_d.
struct Inputs<const N: usize> {
    scale: Vec<SVector<f64, N>>,
    accel: Vec<SVector<f64, N>>,
    dist: Vec<SVector<f64, N>>,
}

fn inputs<R: RobotModel<N>, const N: usize>(ftc: &FaultyPlant<R, N>, times: impl Iterator<Item = f64>, tau: &SVector<f64, N>) -> Inputs<N> {
    let mut out = Inputs { scale: Vec::new(), accel: Vec::new(), dist: Vec::new() };
    for t in times {
        let u = ftc.uncertainty().time_inputs(t);
        out.scale.push(u.torque_scale);
        out.accel.push(u.acceleration - u.literal_gain.component_mul(tau));
        out.dist.push(u.disturbance);
    }
    out
}

/// One input over a sample's sub-steps, as the plant receives it: `(substeps, N)`, or `(1, N)`
/// when it is the same at every sub-step; None when it is zero throughout and `zero_is_none`.
fn rows<'py, const N: usize>(py: Python<'py>, v: &[SVector<f64, N>], zero_is_none: bool) -> Option<Bound<'py, PyArray2<f64>>> {
    if zero_is_none && v.iter().all(|r| r.iter().all(|x| *x == 0.0)) {
        return None;
    }
    let v = if v.iter().all(|r| r == &v[0]) { &v[..1] } else { v };
    Some(Array2::from_shape_fn((v.len(), N), |(m, i)| v[m][i]).into_pyarray(py))
}

/// One input at one time, `(N,)`; None when zero and `zero_is_none`.
fn row<'py, const N: usize>(py: Python<'py>, v: &SVector<f64, N>, zero_is_none: bool) -> Option<Bound<'py, PyArray1<f64>>> {
    if zero_is_none && v.iter().all(|x| *x == 0.0) {
        return None;
    }
    Some(PyArray1::from_slice(py, v.as_slice()))
}

impl<'py, R: RobotModel<N>, const N: usize> ExternalPlant<'_, 'py, R, N> {
    fn vec(&self, v: &SVector<f64, N>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(self.obj.py(), v.as_slice())
    }

    fn fail(&self, t: f64, e: PyErr) {
        let mut slot = self.error.borrow_mut();
        if slot.is_none() {
            *slot = Some((t, e));
        }
    }

    fn vector(&self, t: f64, o: &Bound<'py, PyAny>, what: &str) -> Option<SVector<f64, N>> {
        // A float64 array (what MujocoPlant returns) is read in place; anything else through
        // the sequence protocol.
        if let Ok(a) = o.cast::<PyArray1<f64>>() {
            let ro = a.readonly();
            if let Ok(s) = ro.as_slice() {
                if s.len() == N {
                    return Some(SVector::from_column_slice(s));
                }
            }
        }
        match o.extract::<Vec<f64>>() {
            Ok(v) if v.len() == N => Some(SVector::from_column_slice(&v)),
            Ok(v) => {
                self.fail(t, PyValueError::new_err(format!("plant {what}: {} values, expected {N}", v.len())));
                None
            }
            Err(e) => {
                self.fail(t, e);
                None
            }
        }
    }

    fn call(&self, t: f64, method: &str, args: impl pyo3::call::PyCallArgs<'py>) -> Option<Bound<'py, PyAny>> {
        self.obj.call_method1(method, args).map_err(|e| self.fail(t, e)).ok()
    }
}

impl<R: RobotModel<N>, const N: usize> Plant<N> for ExternalPlant<'_, '_, R, N> {
    fn reset(&mut self) {
        if let Some(r) = self.call(0.0, "reset", ()) {
            drop(r);
        }
    }

    fn advance(&mut self, t: f64, x: &JointState<N>, tau: &SVector<f64, N>, h: f64, substeps: usize) -> (JointState<N>, SVector<f64, N>) {
        let nan = (JointState { q: SVector::repeat(f64::NAN), qd: SVector::repeat(f64::NAN) }, SVector::repeat(f64::NAN));
        let dt = h / substeps as f64;
        let py = self.obj.py();
        let mid = inputs(self.ftc, (0..substeps).map(|m| t + (m as f64 + 0.5) * dt), tau);
        let now = inputs(self.ftc, std::iter::once(t), tau);
        let args = (
            self.vec(&x.q),
            self.vec(&x.qd),
            self.vec(tau),
            substeps,
            rows(py, &mid.scale, false),
            rows(py, &mid.accel, true),
            rows(py, &mid.dist, true),
            row(py, &now.scale[0], false),
            row(py, &now.accel[0], true),
            row(py, &now.dist[0], true),
        );
        let Some(r) = self.call(t, "advance", args) else { return nan };
        let parts: Vec<Bound<'_, PyAny>> = match r.extract() {
            Ok(p) => p,
            Err(e) => {
                self.fail(t, e);
                return nan;
            }
        };
        if parts.len() != 3 {
            self.fail(t, PyValueError::new_err(format!("plant advance: returned {} items, expected (q, qd, qdd)", parts.len())));
            return nan;
        }
        match (self.vector(t, &parts[0], "q"), self.vector(t, &parts[1], "qd"), self.vector(t, &parts[2], "qdd")) {
            (Some(q), Some(qd), Some(qdd)) => (JointState { q, qd }, qdd),
            _ => nan,
        }
    }

    fn acceleration(&self, t: f64, x: &JointState<N>, tau: &SVector<f64, N>) -> SVector<f64, N> {
        let py = self.obj.py();
        let now = inputs(self.ftc, std::iter::once(t), tau);
        let args = (self.vec(&x.q), self.vec(&x.qd), self.vec(tau), row(py, &now.scale[0], false), row(py, &now.accel[0], true), row(py, &now.dist[0], true));
        self.call(t, "acceleration", args).and_then(|r| self.vector(t, &r, "qdd")).unwrap_or(SVector::repeat(f64::NAN))
    }

    fn tool_position(&self, q: &SVector<f64, N>) -> Vector3<f64> {
        self.ftc.robot.tool_position(q)
    }
}

struct Cosimulate<'py> {
    plant: Bound<'py, PyAny>,
    spec: RunSpec,
    scenario: CoreScenario,
}

impl<'py> ArmVisitorMut<Built> for Cosimulate<'py> {
    type Output = (RunOutput, Option<(f64, PyErr)>);
    fn visit<R: Arm<N>, const N: usize>(self, run: &mut BuiltRun<R, N>) -> Self::Output {
        let start = Instant::now();
        let error = RefCell::new(None);
        let obj = self.plant;
        let result = run.simulate_on(|ftc| ExternalPlant { obj, ftc, error: &error });
        let seconds = start.elapsed().as_secs_f64();
        let record = RecordedRun::new(&self.spec, &self.scenario, result, seconds);
        (RunOutput { spec: self.spec, scenario: self.scenario, record }, error.into_inner())
    }
}

/// The MJCF of the scenario's true plant: its arm changed by `[plant]`, at its sub-step, RK4.
#[pyfunction]
pub fn plant_mjcf(py: Python<'_>, scenario: &Bound<'_, PyAny>) -> PyResult<String> {
    let s = scenario_arg(py, scenario)?;
    s.inner.validate().map_err(|e| core_error(py, e))?;
    external_plant::plant_mjcf(&s.inner, &s.base_dir).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// Runs the scenario with `plant` (an object with reset(), advance(...) and acceleration(...),
/// see `ftc._cosim.MujocoPlant`) and returns `(result dict, plant error or None, its time)`;
/// with `out`, writes metrics.json, timing.json, runs/*.csv and figures as `ftc run --out`.
#[pyfunction]
#[pyo3(signature = (scenario, plant, controller=None, observer=None, monitors=None, out=None, figures=true))]
#[allow(clippy::too_many_arguments)]
pub fn cosimulate<'py>(py: Python<'py>, scenario: &Bound<'py, PyAny>, plant: &Bound<'py, PyAny>, controller: Option<String>, observer: Option<String>, monitors: Option<Vec<String>>, out: Option<PathBuf>, figures: bool) -> PyResult<Bound<'py, pyo3::types::PyTuple>> {
    let start = Instant::now();
    let s = scenario_arg(py, scenario)?;
    external_plant::check_external(&s.inner).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let mut spec = jobs::run_spec(&s.inner, controller, observer, monitors.unwrap_or_default());
    spec.id = format!("{}-mujoco", spec.id);
    let mut built = build_run(py, &s, &spec)?;
    let (run, error) = built.visit_mut(Cosimulate { plant: plant.clone(), spec, scenario: s.inner.clone() });
    let run = match out {
        Some(dir) => {
            let written = run_files::write_run_files(vec![run], &dir, figure_hook(figures)?, start).map_err(|e| PyOSError::new_err(e.to_string()))?;
            written.runs.into_iter().next().ok_or_else(|| PyOSError::new_err("no run written"))?
        }
        None => run,
    };
    let d: Bound<'py, PyDict> = result_dict(py, &run)?;
    let (t, e) = match error {
        Some((t, e)) => (Some(t), Some(e.into_value(py).into_any())),
        None => (None, None),
    };
    pyo3::types::PyTuple::new(py, [d.into_any().unbind(), e.into_pyobject(py)?.unbind(), t.into_pyobject(py)?.unbind()])
}

struct PlantTerms {
    q: Vec<f64>,
    qd: Vec<f64>,
}

impl ArmVisitorMut<Built> for PlantTerms {
    type Output = Result<(Vec<Vec<f64>>, Vec<f64>), String>;
    fn visit<R: Arm<N>, const N: usize>(self, run: &mut BuiltRun<R, N>) -> Self::Output {
        if self.q.len() != N || self.qd.len() != N {
            return Err(format!("q, qd: {} and {} values, expected {N} each", self.q.len(), self.qd.len()));
        }
        let d = run.plant.robot.dynamics(&SVector::from_column_slice(&self.q), &SVector::from_column_slice(&self.qd));
        Ok(((0..N).map(|i| (0..N).map(|j| d.m[(i, j)]).collect()).collect(), d.bias.as_slice().to_vec()))
    }
}

/// M and C q' + G of the scenario's true plant (its `[plant]` applied) at (q, q'), as ftc's
/// own plant computes them: `{"M": [[..]], "bias": [..]}`.
#[pyfunction]
pub fn plant_terms<'py>(py: Python<'py>, scenario: &Bound<'py, PyAny>, q: Vec<f64>, qd: Vec<f64>) -> PyResult<Bound<'py, PyDict>> {
    let s = scenario_arg(py, scenario)?;
    let spec = RunSpec::of(&s.inner);
    let mut built = build_run(py, &s, &spec)?;
    let (m, bias) = built.visit_mut(PlantTerms { q, qd }).map_err(PyValueError::new_err)?;
    let d = PyDict::new(py);
    d.set_item("M", m)?;
    d.set_item("bias", bias)?;
    Ok(d)
}

struct PathTerms {
    s: Vec<f64>,
    fault_time: Vec<f64>,
}

/// Per path point: q, q_s, q_ss and the canonical a, b, c, row by row.
type PathRows = [Vec<Vec<f64>>; 6];

impl ArmVisitorMut<Built> for PathTerms {
    type Output = Result<PathRows, String>;
    fn visit<R: Arm<N>, const N: usize>(self, run: &mut BuiltRun<R, N>) -> Self::Output {
        if run.plant.uncertainty().has_friction() {
            return Err("scenario: the plant has friction ([friction] or [plant] damping/frictionloss): its torque is not affine in the path's squared speed, which TOPP-RA's form needs".into());
        }
        let mut rows: PathRows = Default::default();
        for (&s, &t) in self.s.iter().zip(&self.fault_time) {
            let point = run.online.trajectory().at(s);
            let [a, b, c] = run.plant.path_torque_terms(t, &point).ok_or_else(|| format!("s = {s}: no torque moves the plant there at t = {t} (a total loss of effectiveness)"))?;
            for (row, v) in rows.iter_mut().zip([point.q, point.qd, point.qdd, a, b, c]) {
                row.push(v.as_slice().to_vec());
            }
        }
        Ok(rows)
    }
}

/// The scenario's path q_d(s) (s in the reference's own seconds) as a faulted plant's
/// commanded torque sees it: `tau = a s'' + b s'^2 + c` at each point, the faults valued at
/// `fault_time` (None: at s, the path's own timing). `{"q", "qs", "qss", "a", "b", "c"}`, each
/// (n, dof). What `ftc.topp` hands TOPP-RA; computed by ftc's plant, not a copy of it.
#[pyfunction]
#[pyo3(signature = (scenario, s, fault_time=None))]
pub fn path_torque_terms<'py>(py: Python<'py>, scenario: &Bound<'py, PyAny>, s: Vec<f64>, fault_time: Option<Vec<f64>>) -> PyResult<Bound<'py, PyDict>> {
    let fault_time = fault_time.unwrap_or_else(|| s.clone());
    if fault_time.len() != s.len() {
        return Err(PyValueError::new_err(format!("fault_time: {} values for {} path points; give one per point, or None", fault_time.len(), s.len())));
    }
    if let Some(bad) = s.iter().chain(&fault_time).find(|v| !v.is_finite()) {
        return Err(PyValueError::new_err(format!("s, fault_time: {bad}: every value must be finite")));
    }
    let sc = scenario_arg(py, scenario)?;
    let spec = RunSpec::of(&sc.inner);
    let mut built = build_run(py, &sc, &spec)?;
    let rows = built.visit_mut(PathTerms { s, fault_time }).map_err(PyValueError::new_err)?;
    let d = PyDict::new(py);
    for (key, row) in ["q", "qs", "qss", "a", "b", "c"].into_iter().zip(rows) {
        let dof = row.first().map_or(0, Vec::len);
        let flat: Vec<f64> = row.concat();
        let array = Array2::from_shape_vec((flat.len() / dof.max(1), dof), flat).map_err(|e| PyValueError::new_err(e.to_string()))?;
        d.set_item(key, array.into_pyarray(py))?;
    }
    Ok(d)
}

/// Per fault of the scenario, in order: the envelope of its signal (the largest |value| over
/// time, `TrigSeries::envelope`: rad/s^2 for `additive`, N m for `additive_torque`), None for a
/// fault without one (a loss).
#[pyfunction]
pub fn fault_envelopes(py: Python<'_>, scenario: &Bound<'_, PyAny>) -> PyResult<Vec<Option<f64>>> {
    let sc = scenario_arg(py, scenario)?;
    Ok(sc.inner.faults.iter().map(|f| match &f.kind {
        FaultKind::Additive { signal } | FaultKind::AdditiveTorque { signal } => Some(signal.envelope()),
        FaultKind::LossOfEffectiveness { .. } | FaultKind::LiteralTorqueProportional { .. } => None,
    }).collect())
}

struct CampaignRun<'a, 'py> {
    plant: Bound<'py, PyAny>,
    summary: &'a MetricsWithThresholdGrid,
    spec: &'a RunSpec,
    scenario: &'a CoreScenario,
}

impl<'py> ArmVisitorMut<Built> for CampaignRun<'_, 'py> {
    type Output = (GridRun, Option<(f64, PyErr)>);
    fn visit<R: Arm<N>, const N: usize>(self, run: &mut BuiltRun<R, N>) -> Self::Output {
        let error = RefCell::new(None);
        let obj = self.plant;
        let g = run.simulate_summary_on(self.summary, self.spec, self.scenario, |ftc| ExternalPlant { obj, ftc, error: &error });
        (g, error.into_inner())
    }
}

/// Runs these runs of a detection campaign (TOML text; `base_dir` is where its `base_file`
/// lives) one after the other, each on the plant `make_plant(mjcf)` returns for the run's
/// true plant (its `[plant]` applied, as `plant_mjcf`); (run index, its line of
/// runs.partial.csv) each, as `sweep_case_lines(kind="campaign")` gives for ftc's plant. A run
/// whose plant raises is a row with the exception and the time it was raised.
/// `plant_substeps` (None: the scenario's) sets the plant's RK4 steps per sample, MuJoCo's
/// timestep with it; the controller and observers keep their own timing.
#[pyfunction]
#[pyo3(signature = (spec_text, base_dir, indices, make_plant, plant_substeps=None))]
pub fn campaign_lines_on<'py>(py: Python<'py>, spec_text: &str, base_dir: PathBuf, indices: Vec<usize>, make_plant: &Bound<'py, PyAny>, plant_substeps: Option<usize>) -> PyResult<Vec<(usize, String)>> {
    if plant_substeps == Some(0) {
        return Err(PyValueError::new_err("plant_substeps: 0: expected a whole number of RK4 steps per sample, at least 1"));
    }
    let plan = ftc_run::evaluate::load_text(spec_text, "<campaign>", &base_dir).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let cases = ftc_run::sweep::Plan::cases(&plan).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let mut out = Vec::with_capacity(indices.len());
    for i in indices {
        let case = cases.get(i).ok_or_else(|| PyValueError::new_err(format!("run {i} does not exist; the campaign has {} runs", cases.len())))?;
        let result = (|| -> Result<GridRun, String> {
            let mut s = plan.scenario(i).ok_or("internal: the run does not exist")?;
            if let Some(k) = plant_substeps {
                s.timing.plant_substeps = k;
            }
            external_plant::check_external(&s).map_err(|e| e.to_string())?;
            let mjcf = external_plant::plant_mjcf(&s, plan.base_dir()).map_err(|e| e.to_string())?;
            let plant = make_plant.call1((mjcf,)).map_err(|e| e.to_string())?;
            let spec = RunSpec::of(&s);
            let robot = resolve_robot(&s, plan.base_dir()).map_err(|e| e.to_string())?;
            let mut run = AnyRun::build(&s, &spec, &robot).map_err(|e| e.to_string())?;
            match run.visit_mut(CampaignRun { plant, summary: plan.summary(), spec: &spec, scenario: &s }) {
                (g, None) => Ok(g),
                (_, Some((t, e))) => Err(format!("the plant raised at t = {t} s: {}", e.value(py))),
            }
        })();
        let layout = ftc_run::sweep::Plan::layout(&plan);
        let line = layout.format(&plan.row(case, result));
        out.push((i, line + "\n"));
    }
    Ok(out)
}
