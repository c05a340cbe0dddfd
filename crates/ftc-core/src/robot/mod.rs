//! The manipulator's rigid-body model: `M(q) q'' + C(q, q') q' + G(q) = tau`.

pub mod arm;
pub mod puma560_akb;
pub mod rigid_body;

use crate::lanes::{lane, pack, F64x4, LANES};
use nalgebra::{SMatrix, SVector, Vector3};

pub use arm::{visit_joint_count, Arm, ArmError, ArmFamily, ArmMap, ArmVisitor, ArmVisitorMut, ArmVisitorRef, ByArm, JointCountVisitor, Models, Robot, Several, MAX_JOINTS};
pub use puma560_akb::{AkbConstants, Puma560Akb, PUMA560_QLIM_AKB};
pub use rigid_body::RigidBodyArm;

/// Mass matrix and bias torque at one state, computed together because they share work
/// (trigonometry, or the kinematic pass of Newton-Euler). Every law of the loop needs only
/// their combination `M v + C q' + G`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DynamicsTerms<const N: usize> {
    /// Inertia matrix M(q), motor inertia included.
    pub m: SMatrix<f64, N, N>,
    /// C(q, q') q' + G(q), G being the torque that holds the arm still against gravity.
    pub bias: SVector<f64, N>,
}

impl<const N: usize> DynamicsTerms<N> {
    /// Solves `M x = b`; `None` if M is singular or, for N > 4, not positive definite.
    /// Up to 4 joints nalgebra inverts in closed form (cofactors), which costs 11 ns against
    /// Cholesky's 18 ns for the PUMA's 3x3 M; the plant calls this 1.6 million times per
    /// run, and M is well conditioned (symmetric positive definite, condition number ~10).
    #[inline]
    pub fn solve_mass(&self, b: &SVector<f64, N>) -> Option<SVector<f64, N>> {
        if N <= 4 {
            self.m.try_inverse().map(|inv| inv * b)
        } else {
            self.m.cholesky().map(|c| c.solve(b))
        }
    }

    /// `M^-1 (tau - C q' - G)`: the nominal acceleration `Lambda u + f` of (6).
    #[inline]
    pub fn nominal_acceleration(&self, tau: &SVector<f64, N>) -> Option<SVector<f64, N>> {
        self.solve_mass(&(tau - self.bias))
    }
}

/// A model that can also describe the same arm physically changed: the true plant of a
/// scenario whose `[plant]` differs from the controllers' model.
pub trait MismatchedModel: Sized {
    /// This arm with `1 + armature_error` times each motor's reflected inertia, carrying a
    /// point mass of `payload` kg at the tool point. Errs if the model cannot hold the change.
    fn mismatched(&self, armature_error: f64, payload: f64) -> Result<Self, MismatchError>;
}

/// A `[plant]` change a model cannot hold.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field} = {value}: {allowed}")]
pub struct MismatchError {
    /// The scenario field, e.g. `plant.payload`.
    pub field: &'static str,
    /// Its value.
    pub value: f64,
    /// Why it cannot be, and what to do instead.
    pub allowed: String,
}

/// How far q lies outside the range `[lower, upper]` (0 inside it), in q's unit.
#[inline]
pub fn range_excess(q: f64, [lower, upper]: [f64; 2]) -> f64 {
    (lower - q).max(q - upper).max(0.0)
}

/// A serial manipulator with `N` actuated joints.
pub trait RobotModel<const N: usize>: Send + Sync {
    /// M and C q' + G at (q, q').
    fn dynamics(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> DynamicsTerms<N>;

    /// G(q).
    fn gravity(&self, q: &SVector<f64, N>) -> SVector<f64, N>;

    /// Whether these are one model, so that [`RobotModel::dynamics_lanes`] of the first serves
    /// them all (sweep cases in lockstep); false unless a model says so.
    fn lanes_alike(_models: &[&Self]) -> bool
    where
        Self: Sized,
    {
        false
    }

    /// M (row-major) and C q' + G at four states in lanes, lane l bit for bit
    /// [`RobotModel::dynamics`] at `(q[l], qd[l])`. This default takes the lanes one by one; a
    /// closed form computes them at once.
    fn dynamics_lanes(&self, q: &[F64x4; N], qd: &[F64x4; N]) -> ([[F64x4; N]; N], [F64x4; N]) {
        let d: [DynamicsTerms<N>; LANES] = std::array::from_fn(|l| self.dynamics(&lane(q, l), &lane(qd, l)));
        let m = std::array::from_fn(|i| std::array::from_fn(|j| F64x4::from(std::array::from_fn::<f64, LANES, _>(|l| d[l].m[(i, j)]))));
        (m, pack(|l| d[l].bias))
    }

    /// C(q, q') q', for inspection (the loop uses the bias as a whole).
    fn coriolis(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SVector<f64, N> {
        self.dynamics(q, qd).bias - self.gravity(q)
    }

    /// Joint ranges `[lower, upper]` (qlim) in the model's joint coordinate; None where the
    /// model gives none.
    fn joint_limits(&self) -> [Option<[f64; 2]>; N] {
        [None; N]
    }

    /// Position of the tracked point (the wrist centre for the PUMA 560), base frame, m.
    fn tool_position(&self, q: &SVector<f64, N>) -> Vector3<f64>;

    /// `C(q, q')^T q' - G(q)`, N m: the drift of the momentum p = M q' (p' = tau + C^T q' - G +
    /// tau_ext), which the generalized-momentum observer integrates. By the skew symmetry of
    /// M' - 2C, `C^T q' = M' q' - C q'`, so this is `M' q' - (C q' + G)` with
    /// `M' = dM/dt = sum_j dM/dq_j q'_j` taken by a central difference of M along q' (a model
    /// with C in closed form may do better).
    fn momentum_drift(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SVector<f64, N> {
        let d = self.dynamics(q, qd);
        // A step in time: M(q + delta q') - M(q - delta q') over 2 delta is M' to O(delta^2);
        // 1e-6 s keeps the rounding (eps |M| / delta ~ 1e-10 |M|) and the truncation apart.
        const DELTA: f64 = 1e-6;
        let zero = SVector::zeros();
        let (ahead, behind) = (self.dynamics(&(q + qd * DELTA), &zero).m, self.dynamics(&(q - qd * DELTA), &zero).m);
        (ahead - behind) * qd / (2.0 * DELTA) - d.bias
    }

    /// Inverse dynamics `tau = M q'' + C q' + G`.
    fn inverse_dynamics(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>, qdd: &SVector<f64, N>) -> SVector<f64, N> {
        let d = self.dynamics(q, qd);
        d.m * qdd + d.bias
    }
}
