//! The manipulator's rigid-body model: `M(q) q'' + C(q, q') q' + G(q) = tau`.

pub mod joint_trig;
pub mod puma560_akb;
pub mod rigid_body;

use nalgebra::{SMatrix, SVector, Vector3};

pub use joint_trig::JointTrig;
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
    /// For 3 joints Cramer's rule `adj(M) b / det M` divides once where the inverse divides
    /// nine times: the solve sits on the RK4 stages' dependency chain, and the divider is slow.
    #[inline]
    pub fn solve_mass(&self, b: &SVector<f64, N>) -> Option<SVector<f64, N>> {
        if N == 3 {
            solve_3x3(&self.m, b)
        } else if N <= 4 {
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

/// `M x = b` by Cramer's rule; `None` if det M is 0 (as nalgebra's `try_inverse`). N must be 3.
#[inline(always)]
fn solve_3x3<const N: usize>(m: &SMatrix<f64, N, N>, b: &SVector<f64, N>) -> Option<SVector<f64, N>> {
    let a = |i: usize, j: usize| m[(i, j)];
    let adj = [
        [a(1, 1) * a(2, 2) - a(2, 1) * a(1, 2), a(0, 2) * a(2, 1) - a(2, 2) * a(0, 1), a(0, 1) * a(1, 2) - a(1, 1) * a(0, 2)],
        [a(1, 2) * a(2, 0) - a(1, 0) * a(2, 2), a(0, 0) * a(2, 2) - a(2, 0) * a(0, 2), a(0, 2) * a(1, 0) - a(1, 2) * a(0, 0)],
        [a(1, 0) * a(2, 1) - a(2, 0) * a(1, 1), a(0, 1) * a(2, 0) - a(2, 1) * a(0, 0), a(0, 0) * a(1, 1) - a(1, 0) * a(0, 1)],
    ];
    let det = a(0, 0) * adj[0][0] + a(0, 1) * adj[1][0] + a(0, 2) * adj[2][0];
    if det == 0.0 {
        return None;
    }
    let inv_det = 1.0 / det;
    let mut x = SVector::zeros();
    for i in 0..3 {
        x[i] = (adj[i][0] * b[0] + adj[i][1] * b[1] + adj[i][2] * b[2]) * inv_det;
    }
    Some(x)
}

/// A model that can also describe the same arm physically changed: the true plant of a
/// scenario whose `[plant]` differs from the controllers' model.
pub trait MismatchedModel: Sized {
    /// This arm with `1 + armature_error` times each motor's reflected inertia, carrying a
    /// point mass of `payload` kg at the tool point. Errs if the model cannot hold the change.
    fn mismatched(&self, armature_error: f64, payload: f64) -> Result<Self, String>;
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

    /// The joints whose sin/cos [`RobotModel::dynamics_with_trig`] reads (none: it does not
    /// take them); the plant hands its RK4 stages these by angle addition ([`JointTrig::shifted`]).
    fn trig_joints(&self) -> [bool; N] {
        [false; N]
    }

    /// [`RobotModel::dynamics`] given sin q and cos q (equal to `q`'s up to rounding) of the
    /// joints of [`RobotModel::trig_joints`].
    #[inline]
    fn dynamics_with_trig(&self, q: &SVector<f64, N>, _trig: &JointTrig<N>, qd: &SVector<f64, N>) -> DynamicsTerms<N> {
        self.dynamics(q, qd)
    }

    /// G(q).
    fn gravity(&self, q: &SVector<f64, N>) -> SVector<f64, N>;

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

    /// Inverse dynamics `tau = M q'' + C q' + G`.
    fn inverse_dynamics(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>, qdd: &SVector<f64, N>) -> SVector<f64, N> {
        let d = self.dynamics(q, qd);
        d.m * qdd + d.bias
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Vector3};

    #[test]
    fn cramer_solve_agrees_with_lu_and_refuses_singular_matrices() {
        let mut worst: f64 = 0.0;
        for k in 0..2000 {
            let x = k as f64;
            let l = Matrix3::new(1.0 + (0.3 * x).sin().abs(), 0.0, 0.0, (0.7 * x).cos(), 0.5 + (1.1 * x).cos().abs(), 0.0, (0.9 * x).sin(), 0.2 * (1.3 * x).sin(), 0.1 + (0.17 * x).sin().abs());
            let m = l * l.transpose() + Matrix3::from_diagonal_element(1e-3 * (x % 5.0));
            let b = Vector3::new((0.2 * x).cos() * 50.0, (0.5 * x).sin(), -3.0 + x * 1e-3);
            let d = DynamicsTerms { m, bias: Vector3::zeros() };
            let cramer = d.solve_mass(&b).unwrap();
            let lu = m.lu().solve(&b).unwrap();
            let cond = m.norm() * m.try_inverse().unwrap().norm();
            worst = worst.max((cramer - lu).norm() / (lu.norm() * cond));
        }
        assert!(worst < 1e-15, "relative difference {worst} per unit of condition number");
        let singular = DynamicsTerms { m: Matrix3::new(1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.0, 1.0, 1.0), bias: Vector3::zeros() };
        assert_eq!(singular.solve_mass(&Vector3::new(1.0, 1.0, 1.0)), None);
    }
}
