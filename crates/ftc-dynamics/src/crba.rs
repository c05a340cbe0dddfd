//! The joint-space mass matrix, which controllers and forward dynamics need
//! every step; CRBA builds it in one inward pass instead of n RNEA calls.
//!
//! Composite-rigid-body algorithm (RBDA §6.2,
//! Table 6.2): inward, accumulate the composite inertia `Ic_{i-1} += X_i^T
//! Ic_i X_i`; for each joint `i`, `F = Ic_i S`, `M_ii = S^T F + armature_i`,
//! then carry `F` toward the base (`F = X_j^T F`) giving `M_ji = S^T F` for
//! every ancestor `j`.

use nalgebra::{DMatrix, DVector, SMatrix, SVector};

use crate::data::Data;
use crate::model::{joint_transforms, Body, FixedModel, JointKind, Model};
use crate::spatial::{Force, Inertia, Iso};

#[inline(always)]
fn s_dot(kind: JointKind, f: &Force) -> f64 {
    match kind {
        JointKind::Revolute => f.n.z,
        JointKind::Prismatic => f.f.z,
    }
}

/// `Ic S` for the z-axis motion subspace, written out: S selects column 2
/// of the 6x6 inertia (revolute) or column 5 (prismatic).
#[inline(always)]
fn inertia_times_s(kind: JointKind, ic: &Inertia) -> Force {
    let h = &ic.h;
    match kind {
        JointKind::Revolute => Force { n: ic.ibar.column(2).into_owned(), f: nalgebra::Vector3::new(-h.y, h.x, 0.0) },
        JointKind::Prismatic => Force { n: nalgebra::Vector3::new(h.y, -h.x, 0.0), f: nalgebra::Vector3::new(0.0, 0.0, ic.m) },
    }
}

/// Fills `m` (n x n, column-major) from precomputed joint transforms.
#[inline(always)]
pub(crate) fn crba_core(bodies: &[Body], xs: &[Iso], ic: &mut [Inertia], m: &mut [f64]) {
    let n = bodies.len();
    for (c, b) in ic.iter_mut().zip(bodies) {
        *c = b.inertia;
    }
    for i in (0..n).rev() {
        let mut f = inertia_times_s(bodies[i].kind, &ic[i]);
        m[i * n + i] = s_dot(bodies[i].kind, &f) + bodies[i].armature;
        for j in (0..i).rev() {
            f = xs[j + 1].force_to_parent(&f);
            let mji = s_dot(bodies[j].kind, &f);
            m[i * n + j] = mji;
            m[j * n + i] = mji;
        }
        if i > 0 {
            let up = ic[i].to_parent(&xs[i]);
            ic[i - 1] = ic[i - 1].add(&up);
        }
    }
}

impl<const N: usize> FixedModel<N> {
    /// Joint-space mass matrix `M(q)` (kg m² for revolute pairs), armature on the diagonal.
    pub fn mass_matrix(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        let xs = self.joint_transforms(q);
        let mut ic = [Inertia::ZERO; N];
        let mut m = SMatrix::<f64, N, N>::zeros();
        crba_core(&self.bodies, &xs, &mut ic, m.as_mut_slice());
        m
    }
}

impl Model {
    /// Joint-space mass matrix `M(q)` (kg m² for revolute pairs), armature
    /// on the diagonal, into `data`.
    pub fn mass_matrix<'d>(&self, data: &'d mut Data, q: &DVector<f64>) -> &'d DMatrix<f64> {
        data.check(self);
        self.check_len("q", q);
        joint_transforms(&self.bodies, q.as_slice(), &mut data.xs);
        crba_core(&self.bodies, &data.xs, &mut data.ic, data.m.as_mut_slice());
        &data.m
    }
}
