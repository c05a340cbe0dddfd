//! The manipulator's rigid-body model: `M(q) q'' + C(q, q') q' + G(q) = tau`.

pub mod puma560_akb;

use nalgebra::{SMatrix, SVector, Vector3};

pub use puma560_akb::{AkbConstants, Puma560Akb};

/// Mass matrix, Coriolis/centrifugal vector and gravity at one state, computed together
/// because they share trigonometry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DynamicsTerms<const N: usize> {
    /// Inertia matrix M(q), motor inertia included.
    pub m: SMatrix<f64, N, N>,
    /// C(q, q') q'.
    pub cqd: SVector<f64, N>,
    /// G(q): torque that holds the arm still against gravity.
    pub g: SVector<f64, N>,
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
        self.solve_mass(&(tau - self.cqd - self.g))
    }
}

/// A serial manipulator with `N` actuated joints.
pub trait RobotModel<const N: usize>: Send + Sync {
    /// M, C q' and G at (q, q').
    fn dynamics(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> DynamicsTerms<N>;

    /// Position of the tracked point (the wrist centre for the PUMA 560), base frame, m.
    fn tool_position(&self, q: &SVector<f64, N>) -> Vector3<f64>;

    /// Inverse dynamics `tau = M q'' + C q' + G`.
    fn inverse_dynamics(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>, qdd: &SVector<f64, N>) -> SVector<f64, N> {
        let d = self.dynamics(q, qd);
        d.m * qdd + d.cqd + d.g
    }
}
