//! Forward dynamics `qdd = M(q)^{-1} (tau - C(q, qd) qd - G(q))`: one pass of
//! joint transforms shared by CRBA (M) and RNEA (bias), then an in-place
//! Cholesky factorisation `M = L L^T` and two triangular solves (RBDA §6.5).
//! For the 6-12 joints of an arm this beats ABA's O(n) recursion, whose 6x6
//! articulated inertias cost more than the O(n^3/6) factorisation.
//!
//! If M is not positive definite (a model with a link that has neither mass
//! nor inertia about its joint), the result is all NaN rather than a panic.

use nalgebra::{DVector, SMatrix, SVector, Vector3};

use crate::crba::crba_core;
use crate::data::Data;
use crate::model::{joint_transforms, FixedModel, Model};
use crate::rnea::rnea_core;
use crate::spatial::{Force, Inertia};

/// Solves `m x = b` in place (`b` becomes `x`); `m` (n x n column-major,
/// symmetric) is overwritten by its Cholesky factor in the lower triangle.
/// Returns false if `m` is not positive definite.
#[inline(always)]
pub(crate) fn cholesky_solve(m: &mut [f64], b: &mut [f64]) -> bool {
    let n = b.len();
    for j in 0..n {
        let mut d = m[j * n + j];
        for k in 0..j {
            d -= m[k * n + j] * m[k * n + j];
        }
        // Also catches NaN.
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        let ljj = d.sqrt();
        m[j * n + j] = ljj;
        let inv = 1.0 / ljj;
        for i in j + 1..n {
            let mut s = m[j * n + i];
            for k in 0..j {
                s -= m[k * n + i] * m[k * n + j];
            }
            m[j * n + i] = s * inv;
        }
    }
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= m[k * n + i] * b[k];
        }
        b[i] = s / m[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= m[i * n + k] * b[k];
        }
        b[i] = s / m[i * n + i];
    }
    true
}

impl<const N: usize> FixedModel<N> {
    /// Joint accelerations `qdd` (rad/s² or m/s²) under joint torques or
    /// forces `tau` (armature included in M); all NaN if M is singular.
    pub fn forward_dynamics(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>, tau: &SVector<f64, N>) -> SVector<f64, N> {
        let xs = self.joint_transforms(q);
        let mut ic = [Inertia::ZERO; N];
        let mut f = [Force::ZERO; N];
        let mut m = SMatrix::<f64, N, N>::zeros();
        let mut bias = SVector::<f64, N>::zeros();
        crba_core(&self.bodies, &xs, &mut ic, m.as_mut_slice());
        rnea_core::<true, false>(&self.bodies, &xs, &self.gravity, qd.as_slice(), &[], &mut f, bias.as_mut_slice());
        let mut qdd = tau - bias;
        if !cholesky_solve(m.as_mut_slice(), qdd.as_mut_slice()) {
            qdd.fill(f64::NAN);
        }
        qdd
    }
}

impl Model {
    /// Joint accelerations under torque `tau`, into `data` (see
    /// [`FixedModel::forward_dynamics`]).
    pub fn forward_dynamics<'d>(&self, data: &'d mut Data, q: &DVector<f64>, qd: &DVector<f64>, tau: &DVector<f64>) -> &'d DVector<f64> {
        data.check(self);
        for (what, v) in [("q", q), ("qd", qd), ("tau", tau)] {
            self.check_len(what, v);
        }
        joint_transforms(&self.bodies, q.as_slice(), &mut data.xs);
        crba_core(&self.bodies, &data.xs, &mut data.ic, data.m.as_mut_slice());
        let g: Vector3<f64> = self.gravity;
        rnea_core::<true, false>(&self.bodies, &data.xs, &g, qd.as_slice(), &[], &mut data.f, data.bias.as_mut_slice());
        data.qdd.copy_from(tau);
        data.qdd -= &data.bias;
        if !cholesky_solve(data.m.as_mut_slice(), data.qdd.as_mut_slice()) {
            data.qdd.fill(f64::NAN);
        }
        &data.qdd
    }
}
