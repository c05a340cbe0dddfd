//! `ftc.Robot`: a model of the ftc-dynamics engine (fixed size, dispatched once when the
//! Robot is made) or the closed-form `puma560-akb`, evaluated on one state or on a batch.
//! Batches release the GIL and spread over all cores (rayon).

use std::path::PathBuf;
use std::sync::Arc;

use ftc_core::robot::{visit_joint_count, JointCountVisitor, Puma560Akb, Robot as CoreRobot, RobotModel, MAX_JOINTS};
use ftc_core::run::{lock, RobotSource};
use ftc_dynamics::{FixedModel, InertiaChecks, Model};
use nalgebra::{SMatrix, SVector, Vector3};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use rayon::prelude::*;

use crate::arrays;

/// What to compute per state.
#[derive(Clone, Copy)]
pub enum Op {
    Rnea,
    MassMatrix,
    Bias,
    Gravity,
    ForwardDynamics,
    ToolPosition,
    Jacobian,
}

impl Op {
    fn out_shape(self, dof: usize) -> Vec<usize> {
        match self {
            Op::MassMatrix => vec![dof, dof],
            Op::ToolPosition => vec![3],
            Op::Jacobian => vec![6, dof],
            _ => vec![dof],
        }
    }
}

/// One model's evaluation of one state (inputs and output row-major slices).
pub trait Kernel: Send + Sync {
    fn dof(&self) -> usize;
    fn eval(&self, op: Op, x: &[&[f64]], out: &mut [f64]);
}

fn row_major<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>, out: &mut [f64]) {
    for i in 0..R {
        for j in 0..C {
            out[i * C + j] = m[(i, j)];
        }
    }
}

/// An engine model of N joints; the tool point is the end-effector origin, fixed on the last link.
struct Fixed<const N: usize> {
    model: FixedModel<N>,
    /// End-effector origin in the last link's frame (for the Jacobian).
    tip: Vector3<f64>,
}

impl<const N: usize> Fixed<N> {
    fn new(m: &Model) -> Result<Self, String> {
        let model = m.to_fixed::<N>().map_err(|e| e.to_string())?;
        let q = SVector::zeros();
        let (link, ee) = (model.link_pose(&q, N - 1), model.end_effector_pose(&q));
        let rot = link.fixed_view::<3, 3>(0, 0);
        let tip = rot.transpose() * (ee.fixed_view::<3, 1>(0, 3) - link.fixed_view::<3, 1>(0, 3));
        Ok(Self { model, tip })
    }
}

impl<const N: usize> Kernel for Fixed<N> {
    fn dof(&self) -> usize {
        N
    }

    fn eval(&self, op: Op, x: &[&[f64]], out: &mut [f64]) {
        let v = |i: usize| SVector::<f64, N>::from_column_slice(x[i]);
        let m = &self.model;
        match op {
            Op::Rnea => out.copy_from_slice(m.rnea(&v(0), &v(1), &v(2)).as_slice()),
            Op::MassMatrix => row_major(&m.mass_matrix(&v(0)), out),
            Op::Bias => out.copy_from_slice(m.bias(&v(0), &v(1)).as_slice()),
            Op::Gravity => out.copy_from_slice(m.gravity(&v(0)).as_slice()),
            Op::ForwardDynamics => out.copy_from_slice(m.forward_dynamics(&v(0), &v(1), &v(2)).as_slice()),
            Op::ToolPosition => out.copy_from_slice(m.end_effector_pose(&v(0)).fixed_view::<3, 1>(0, 3).as_slice()),
            Op::Jacobian => row_major(&m.jacobian(&v(0), N - 1, &self.tip), out),
        }
    }
}

/// The closed form of the paper (joints 1-3, wrist centre as tool point). Its Jacobian comes
/// from the engine's AKB link table with the wrist locked at 0, whose kinematics are the same
/// functions (ftc-core tests them equal to 1e-12).
struct Akb {
    r: Puma560Akb,
    kin: Fixed<3>,
}

impl Kernel for Akb {
    fn dof(&self) -> usize {
        3
    }

    fn eval(&self, op: Op, x: &[&[f64]], out: &mut [f64]) {
        let v = |i: usize| SVector::<f64, 3>::from_column_slice(x[i]);
        match op {
            Op::Rnea => out.copy_from_slice(self.r.inverse_dynamics(&v(0), &v(1), &v(2)).as_slice()),
            Op::MassMatrix => row_major(&self.r.dynamics(&v(0), &SVector::zeros()).m, out),
            Op::Bias => out.copy_from_slice(self.r.dynamics(&v(0), &v(1)).bias.as_slice()),
            Op::Gravity => out.copy_from_slice(self.r.gravity(&v(0)).as_slice()),
            Op::ForwardDynamics => {
                let qdd = self.r.dynamics(&v(0), &v(1)).nominal_acceleration(&v(2)).unwrap_or_else(|| SVector::repeat(f64::NAN));
                out.copy_from_slice(qdd.as_slice())
            }
            Op::ToolPosition => out.copy_from_slice(self.r.tool_position(&v(0)).as_slice()),
            Op::Jacobian => self.kin.eval(op, x, out),
        }
    }
}

/// The engine's fixed-size kernel for a model of N joints.
struct FixedKernel<'a>(&'a Model);

impl JointCountVisitor for FixedKernel<'_> {
    type Output = Result<Arc<dyn Kernel>, String>;
    fn visit<const N: usize>(self) -> Self::Output {
        Ok(Arc::new(Fixed::<N>::new(self.0)?))
    }
}

fn kernel_of(robot: &CoreRobot) -> Result<Arc<dyn Kernel>, String> {
    match robot {
        CoreRobot::ClosedFormAkb => {
            let links = ftc_dynamics::builtin("puma560-akb").ok_or("built-in puma560-akb links missing")?;
            let wrist_locked = links.lock(&[(3, 0.0), (4, 0.0), (5, 0.0)]).map_err(|e| e.to_string())?;
            Ok(Arc::new(Akb { r: Puma560Akb::new(), kin: Fixed::<3>::new(&wrist_locked)? }))
        }
        CoreRobot::RigidBody(m) => visit_joint_count(m.dof(), FixedKernel(m)).unwrap_or_else(|| Err(format!("robot '{}' has {} joints; ftc handles 1..={MAX_JOINTS} joints", m.name(), m.dof()))),
    }
}

fn checks(strict: bool) -> InertiaChecks {
    if strict {
        InertiaChecks::Strict
    } else {
        InertiaChecks::Lenient
    }
}

/// Batches at least this long are split across threads.
const PARALLEL_FROM: usize = 64;

/// A robot model: the rigid-body engine's (built-in, URDF or DH file, joints locked), or the
/// paper's closed-form `puma560-akb`. Every method takes one state of shape `(dof,)` or a
/// batch `(n, dof)` of float64 (ints are converted, non-contiguous arrays copied).
#[pyclass(module = "ftc._native", frozen)]
pub struct Robot {
    name: String,
    model: Option<Model>,
    kernel: Arc<dyn Kernel>,
}

fn value_err(e: String) -> PyErr {
    PyValueError::new_err(e)
}

impl Robot {
    fn make(robot: CoreRobot) -> PyResult<Self> {
        let kernel = kernel_of(&robot).map_err(value_err)?;
        Ok(match robot {
            CoreRobot::ClosedFormAkb => Robot { name: "puma560-akb".into(), model: None, kernel },
            CoreRobot::RigidBody(m) => Robot { name: m.name().to_string(), model: Some(m), kernel },
        })
    }

    fn compute<'py>(&self, py: Python<'py>, op: Op, args: &[(&Bound<'py, PyAny>, &str)]) -> PyResult<Bound<'py, PyAny>> {
        let dof = self.kernel.dof();
        let (inputs, batch) = arrays::same_states(args, dof)?;
        let shape = op.out_shape(dof);
        let size: usize = shape.iter().product();
        let kernel = &self.kernel;
        match batch {
            None => {
                let mut out = vec![0.0; size];
                let mut x: [&[f64]; 3] = [&[]; 3];
                for (slot, v) in x.iter_mut().zip(&inputs) {
                    *slot = v;
                }
                kernel.eval(op, &x[..inputs.len()], &mut out);
                arrays::array(py, shape, out)
            }
            Some(n) => {
                let out = py.detach(|| {
                    let mut out = vec![0.0; n * size];
                    let one = |(i, o): (usize, &mut [f64])| {
                        // On the stack: a Vec here would cost an allocation per state.
                        let mut x: [&[f64]; 3] = [&[]; 3];
                        for (slot, v) in x.iter_mut().zip(&inputs) {
                            *slot = &v[i * dof..(i + 1) * dof];
                        }
                        kernel.eval(op, &x[..inputs.len()], o);
                    };
                    if n >= PARALLEL_FROM {
                        out.par_chunks_mut(size.max(1)).enumerate().with_min_len(PARALLEL_FROM / 2).for_each(one);
                    } else {
                        out.chunks_mut(size.max(1)).enumerate().for_each(one);
                    }
                    out
                });
                let mut full = vec![n];
                full.extend(shape);
                arrays::array(py, full, out)
            }
        }
    }
}

#[pymethods]
impl Robot {
    /// A built-in model: "puma560-akb" (the paper's closed form, 3 joints), "puma560"
    /// (Robotics Toolbox, 6), "puma560-akb-links" (AKB's link table, 6), "panda" (7).
    #[staticmethod]
    fn builtin(name: &str) -> PyResult<Self> {
        let src = RobotSource { builtin: Some(name.to_string()), ..Default::default() };
        Self::make(src.resolve(&[]).map_err(|e| value_err(e.to_string()))?.0)
    }

    /// A serial chain from a URDF file; `tip` names the link that ends it (default: follow the
    /// only branch with moving joints), `branches` ("lock" or "drop") what becomes of the
    /// branches beyond it or off the chain. `strict=True` applies the physical inertia checks of
    /// `ftc ... --strict`.
    #[staticmethod]
    #[pyo3(signature = (path, tip=None, strict=false, branches="lock"))]
    fn from_urdf(path: PathBuf, tip: Option<&str>, strict: bool, branches: &str) -> PyResult<Self> {
        let b = branches.parse().map_err(value_err)?;
        Self::make(CoreRobot::RigidBody(ftc_dynamics::load_urdf_file(&path, tip, b, checks(strict)).map_err(|e| value_err(e.to_string()))?.model))
    }

    /// A serial arm from a MuJoCo MJCF file (`<include>` and default classes resolved); `tip`
    /// names the body that ends the chain, `branches` ("lock" or "drop") what becomes of the
    /// branches beyond it or off the chain (a gripper's fingers).
    #[staticmethod]
    #[pyo3(signature = (path, strict=false, tip=None, branches="lock"))]
    fn from_mjcf(path: PathBuf, strict: bool, tip: Option<&str>, branches: &str) -> PyResult<Self> {
        let b = branches.parse().map_err(value_err)?;
        Self::make(CoreRobot::RigidBody(ftc_dynamics::load_mjcf_file(&path, tip, b, checks(strict)).map_err(|e| value_err(e.to_string()))?.model))
    }

    /// A DH table (TOML, Robotics Toolbox conventions; see `ftc robot show puma560`).
    #[staticmethod]
    fn from_dh(path: PathBuf) -> PyResult<Self> {
        Self::make(CoreRobot::RigidBody(ftc_dynamics::load_dh_file(&path).map_err(|e| value_err(e.to_string()))?))
    }

    /// A new Robot with joints held fixed: `{joint (1-based): angle rad}`, e.g. `{4: 0.0, 5: 0.0, 6: 0.0}`.
    fn lock(&self, joints: std::collections::BTreeMap<i64, f64>) -> PyResult<Self> {
        let Some(model) = &self.model else {
            return Err(value_err("the closed-form puma560-akb has only its 3 arm joints; lock wrist joints of puma560 or puma560-akb-links instead".into()));
        };
        let mut locks = Vec::with_capacity(joints.len());
        for (j, v) in joints {
            if j < 1 || j as usize > model.dof() || !v.is_finite() {
                return Err(value_err(format!("lock: joint {j} = {v}; joints are 1..={} and the angle must be finite", model.dof())));
            }
            locks.push((j as usize, v));
        }
        let locked = lock(model, &locks).map_err(|e| value_err(format!("lock: {e}")))?;
        if locked.dof() == 0 {
            return Err(value_err("lock: no joint would be left to move".into()));
        }
        Self::make(CoreRobot::RigidBody(locked))
    }

    /// Number of moving joints.
    #[getter]
    fn dof(&self) -> usize {
        self.kernel.dof()
    }

    #[getter]
    fn name(&self) -> &str {
        &self.name
    }

    fn __repr__(&self) -> String {
        format!("Robot('{}', dof={})", self.name, self.kernel.dof())
    }

    /// Inverse dynamics tau = M(q) qdd + C(q, qd) qd + G(q), shape like q.
    fn rnea<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>, qd: &Bound<'py, PyAny>, qdd: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.compute(py, Op::Rnea, &[(q, "q"), (qd, "qd"), (qdd, "qdd")])
    }

    /// M(q), motor inertia included: (dof, dof), or (n, dof, dof) for a batch.
    fn mass_matrix<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.compute(py, Op::MassMatrix, &[(q, "q")])
    }

    /// C(q, qd) qd + G(q).
    fn bias<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>, qd: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.compute(py, Op::Bias, &[(q, "q"), (qd, "qd")])
    }

    /// G(q), the torque that holds the arm still.
    fn gravity<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.compute(py, Op::Gravity, &[(q, "q")])
    }

    /// Joint accelerations M^-1 (tau - C qd - G).
    fn forward_dynamics<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>, qd: &Bound<'py, PyAny>, tau: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.compute(py, Op::ForwardDynamics, &[(q, "q"), (qd, "qd"), (tau, "tau")])
    }

    /// Tool point in the base frame, m: (3,) or (n, 3). The end-effector origin for engine
    /// models, the wrist centre for puma560-akb (what the runs track).
    fn tool_position<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.compute(py, Op::ToolPosition, &[(q, "q")])
    }

    /// Geometric Jacobian of the tool point, world frame, linear rows first: (6, dof) or (n, 6, dof).
    fn jacobian<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.compute(py, Op::Jacobian, &[(q, "q")])
    }
}
