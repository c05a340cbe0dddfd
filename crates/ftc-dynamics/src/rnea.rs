//! Inverse dynamics, the one pass every torque comes from (`tau`, the bias,
//! the Coriolis and gravity terms are this pass with terms compiled out).
//!
//! Recursive Newton–Euler (RBDA §5.3, Table 5.1), in body coordinates:
//!
//! * outward: `v_i = X_i v_{i-1} + S qd_i`,
//!   `a_i = X_i a_{i-1} + S qdd_i + v_i x S qd_i`, `a_0 = -g` (gravity enters
//!   as a fictitious upward acceleration of the base, so no per-link weight
//!   term is needed),
//!   `f_i = I_i a_i + v_i x* I_i v_i`;
//! * inward: `tau_i = S^T f_i + armature_i qdd_i`, `f_{i-1} += X_i^T f_i`.
//!
//! `S` is the z axis (angular for revolute, linear for prismatic joints), so
//! `S qd` and the cross products with it reduce to a few scalar updates.
//!
//! `tau = M(q) qdd + C(q, qd) qd + G(q)` with the armature in `M`; the bias
//! `C qd + G` is RNEA with `qdd = 0` and the gravity torque `G` (torque that
//! holds the arm still, `dV/dq`) is RNEA with `qd = qdd = 0`.

use nalgebra::{DVector, SVector, Vector3};

use crate::data::Data;
use crate::model::{joint_transforms, Body, FixedModel, JointKind, Model};
use crate::spatial::{Force, Iso, Motion};

/// Core pass on precomputed joint transforms `xs`. `VEL`/`ACC` false skip
/// the velocity/acceleration terms at compile time (then `qd`/`qdd` are
/// not read).
#[inline(always)]
pub(crate) fn rnea_core<const VEL: bool, const ACC: bool>(
    bodies: &[Body],
    xs: &[Iso],
    gravity: &Vector3<f64>,
    qd: &[f64],
    qdd: &[f64],
    f: &mut [Force],
    tau: &mut [f64],
) {
    let n = bodies.len();
    let mut v = Motion::ZERO;
    let mut a = Motion { w: Vector3::zeros(), v: -gravity };
    for i in 0..n {
        let b = &bodies[i];
        let x = &xs[i];
        a = x.motion_to_child(&a);
        if VEL {
            v = x.motion_to_child(&v);
            let s = qd[i];
            // a += v x (S s); uses only v.w.xy (and v.v.xy), which S s leaves alone.
            match b.kind {
                JointKind::Revolute => {
                    a.w.x += v.w.y * s;
                    a.w.y -= v.w.x * s;
                    a.v.x += v.v.y * s;
                    a.v.y -= v.v.x * s;
                    v.w.z += s;
                }
                JointKind::Prismatic => {
                    a.v.x += v.w.y * s;
                    a.v.y -= v.w.x * s;
                    v.v.z += s;
                }
            }
        }
        if ACC {
            match b.kind {
                JointKind::Revolute => a.w.z += qdd[i],
                JointKind::Prismatic => a.v.z += qdd[i],
            }
        }
        let mut fi = b.inertia.mul_motion(&a);
        if VEL {
            fi = fi.add(&v.cross_force(&b.inertia.mul_motion(&v)));
        }
        f[i] = fi;
    }
    for i in (0..n).rev() {
        let b = &bodies[i];
        let mut t = match b.kind {
            JointKind::Revolute => f[i].n.z,
            JointKind::Prismatic => f[i].f.z,
        };
        if ACC {
            t += b.armature * qdd[i];
        }
        tau[i] = t;
        if i > 0 {
            let fp = xs[i].force_to_parent(&f[i]);
            f[i - 1] = f[i - 1].add(&fp);
        }
    }
}

#[inline(always)]
pub(crate) fn fixed_run<const N: usize, const VEL: bool, const ACC: bool>(m: &FixedModel<N>, q: &SVector<f64, N>, qd: &[f64], qdd: &[f64], g: &Vector3<f64>) -> SVector<f64, N> {
    let xs = m.joint_transforms(q);
    let mut f = [Force::ZERO; N];
    let mut tau = SVector::<f64, N>::zeros();
    rnea_core::<VEL, ACC>(&m.bodies, &xs, g, qd, qdd, &mut f, tau.as_mut_slice());
    tau
}

impl<const N: usize> FixedModel<N> {
    /// Inverse dynamics: the joint torques or forces `tau` (N m or N) that
    /// give accelerations `qdd` at `q`, `qd`: `tau = M qdd + C qd + G`,
    /// armature included.
    pub fn rnea(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>, qdd: &SVector<f64, N>) -> SVector<f64, N> {
        fixed_run::<N, true, true>(self, q, qd.as_slice(), qdd.as_slice(), &self.gravity)
    }

    /// Bias torque `C(q, qd) qd + G(q)` (N m or N): `tau` at `qdd = 0`.
    pub fn bias(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SVector<f64, N> {
        fixed_run::<N, true, false>(self, q, qd.as_slice(), &[], &self.gravity)
    }

    /// Coriolis and centrifugal torque `C(q, qd) qd` alone (gravity off).
    pub fn coriolis(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SVector<f64, N> {
        fixed_run::<N, true, false>(self, q, qd.as_slice(), &[], &Vector3::zeros())
    }
}

impl Model {
    pub(crate) fn run<'d, const VEL: bool, const ACC: bool>(&self, data: &'d mut Data, q: &DVector<f64>, qd: &[f64], qdd: &[f64], g: Vector3<f64>) -> &'d DVector<f64> {
        data.check(self);
        self.check_len("q", q);
        joint_transforms(&self.bodies, q.as_slice(), &mut data.xs);
        rnea_core::<VEL, ACC>(&self.bodies, &data.xs, &g, qd, qdd, &mut data.f, data.tau.as_mut_slice());
        &data.tau
    }

    /// Inverse dynamics into `data` (see [`FixedModel::rnea`]).
    pub fn rnea<'d>(&self, data: &'d mut Data, q: &DVector<f64>, qd: &DVector<f64>, qdd: &DVector<f64>) -> &'d DVector<f64> {
        self.check_len("qd", qd);
        self.check_len("qdd", qdd);
        self.run::<true, true>(data, q, qd.as_slice(), qdd.as_slice(), self.gravity)
    }

    /// `C(q, qd) qd + G(q)` into `data` (see [`FixedModel::bias`]).
    pub fn bias<'d>(&self, data: &'d mut Data, q: &DVector<f64>, qd: &DVector<f64>) -> &'d DVector<f64> {
        self.check_len("qd", qd);
        self.run::<true, false>(data, q, qd.as_slice(), &[], self.gravity)
    }

    /// `C(q, qd) qd` into `data` (see [`FixedModel::coriolis`]).
    pub fn coriolis<'d>(&self, data: &'d mut Data, q: &DVector<f64>, qd: &DVector<f64>) -> &'d DVector<f64> {
        self.check_len("qd", qd);
        self.run::<true, false>(data, q, qd.as_slice(), &[], Vector3::zeros())
    }
}
