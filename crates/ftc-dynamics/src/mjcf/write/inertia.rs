//! Body inertias as MuJoCo will take them, for [`crate::to_mjcf`].
//!
//! MuJoCo refuses a moving body whose mass or any principal moment is below
//! `mjMINVAL` (1e-15), and any inertia breaking `A + B >= C` (checked
//! exactly on the written moments, so rounding alone can fail a plate).
//! Frame-only links, point masses, rods and plates (all of which the URDF and
//! MJCF loaders accept, like Pinocchio), the rotor-like links of DH tables and
//! RTB's non-physical PUMA link 3 would be refused, so each such body is
//! written changed in one of three ways, chosen so the joint-space dynamics
//! stay within 1e-9 (measured: 7e-13 at worst, README):
//!
//! 1. **Exactly** for the first body when its joint is revolute: its axis
//!    is fixed in the world and its origin is on the axis, so of its inertia
//!    only the moment about the axis, `Ibar_zz`, and the first moments `h_x`,
//!    `h_y` (gravity) enter `M` and `C qd + G` (its angular velocity is
//!    `qd_1 z`, so `z . (w x Ibar w) = 0`, and it moves no other joint). It
//!    is written with the same `h`, mass `max(m, eps_m)` and the tiny
//!    isotropic inertia `eps_I 1` about its centre of mass, and the
//!    difference in `Ibar_zz` goes into the joint's armature. This is what
//!    the rotor-like link 1 of the PUMA tables becomes (`diag(0, 0.35, 0)`
//!    is a motor, not a body).
//! 2. **Within a proven bound** otherwise: a point mass `eps_m` at the body
//!    origin (if `m < eps_m`) and `eps_I 1` added about the centre of mass.
//!    Adding a spatial inertia `dI` to body k changes `M` by `J_kᵀ dI J_k`,
//!    so `‖ΔM‖₂ <= Σ_k (eps_m |J_v,k|² + eps_I |J_w,k|²) <= n_k n (eps_m R² +
//!    eps_I)` with `R` the reach (sum of all joint-frame offsets and the
//!    tool: no point of the chain is farther from an axis; prismatic strokes
//!    are counted by their limits). With `eps_I = 1e-12 L / n²` and
//!    `eps_m = eps_I / R²` that is `<= 2e-12 L`, where
//!    `L = max_i (armature_i + S_iᵀ I_i S_i)` (the body's own part of
//!    `M_ii`, independent of q) is a lower bound of `‖M(q)‖₂` at every q: the
//!    change stays below 2e-12 of the matrix norm. Both values are at least
//!    1e-14, ten times MuJoCo's 1e-15 floor; where that floor decides (small
//!    arms: `L < 1e-2 n²` kg m²) the bound is the absolute
//!    `n_k n 1e-14 (R² + 1)` instead.
//!
//! 3. **Exactly**, before either, for a body `j > 1` whose inertia breaks
//!    `A + B >= C` (RTB's PUMA link 3 does: moments 0.066, 0.0125 about the
//!    axes across joint 3, 0.086 about it): a pure rotational inertia
//!    `dI = a (1 - z zᵀ)` (z the joint axis; `a 1` for a prismatic joint)
//!    is added to body j and taken from body j-1. `dI z = 0` and
//!    `Rz dI Rzᵀ = dI`, so its kinetic energy `½ ω_jᵀ dI ω_j` equals
//!    `½ ω_{j-1}ᵀ dI ω_{j-1}` at every state: the Lagrangian, hence M and
//!    `C qd + G`, is unchanged (the regrouping of base-parameter
//!    identification). `a` is found by bisection; body j-1 is then checked in
//!    turn, down to the first body and rule 1. Only if no `a` works is the
//!    body refused: MuJoCo cannot hold the arm.

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

use crate::error::ModelError;
use crate::model::{JointKind, Model};
use crate::spatial::Inertia;

/// Smallest mass and principal moment written (MuJoCo's floor is 1e-15).
const FLOOR: f64 = 1e-14;

/// One body's `<inertial>` and the armature of its joint.
pub(crate) struct Written {
    pub mass: f64,
    pub com: Vector3<f64>,
    pub quat: UnitQuaternion<f64>,
    pub diag: [f64; 3],
    pub armature: f64,
    /// What was changed, for a comment in the file.
    pub change: Option<&'static str>,
}

/// The tiny mass and inertia of the bound in the module docs.
fn epsilons(model: &Model) -> (f64, f64) {
    let n = model.dof() as f64;
    let own = |i: usize| {
        let b = &model.bodies[i];
        b.armature
            + match b.kind {
                JointKind::Revolute => b.inertia.ibar[(2, 2)],
                JointKind::Prismatic => b.inertia.m,
            }
    };
    let l = (0..model.dof()).map(own).fold(0.0, f64::max);
    let stroke = |i: usize| match (model.bodies[i].kind, model.joints[i].qlim) {
        (JointKind::Prismatic, Some([lo, hi])) => lo.abs().max(hi.abs()),
        _ => 0.0,
    };
    let offset = |i: usize| if model.bodies[i].kind == JointKind::Prismatic { model.bodies[i].offset.abs() } else { 0.0 };
    let reach: f64 = (0..model.dof()).map(|i| model.bodies[i].tree.trans.norm() + offset(i) + stroke(i)).sum::<f64>() + model.ee.trans.norm();
    let eps_i = (1e-12 * l / (n * n)).max(FLOOR);
    let eps_m = (eps_i / reach.max(1.0).powi(2)).max(FLOOR);
    (eps_m, eps_i)
}

/// Principal moments (ascending) and axes (a proper rotation), by cyclic
/// Jacobi rotations run to convergence: nalgebra's `SymmetricEigen` leaves
/// errors of 1e-11 relative in the rebuilt tensor when two moments nearly
/// coincide (Panda link 3: 0.041479, 0.041501), which would show in M.
fn principal(i: &Matrix3<f64>) -> ([f64; 3], Matrix3<f64>) {
    let mut a = *i;
    let mut v = Matrix3::identity();
    for _ in 0..100 {
        let off = a[(0, 1)].abs() + a[(0, 2)].abs() + a[(1, 2)].abs();
        if off <= f64::MIN_POSITIVE || off <= 1e-300 + 1e-20 * a.abs().max() {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[(p, q)] == 0.0 {
                continue;
            }
            let theta = (a[(q, q)] - a[(p, p)]) / (2.0 * a[(p, q)]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let c = 1.0 / (t * t + 1.0).sqrt();
            let mut j = Matrix3::identity();
            j[(p, p)] = c;
            j[(q, q)] = c;
            j[(p, q)] = t * c;
            j[(q, p)] = -t * c;
            a = j.transpose() * a * j;
            v *= j;
        }
    }
    let mut idx = [0usize, 1, 2];
    idx.sort_by(|&x, &y| a[(x, x)].total_cmp(&a[(y, y)]));
    let mut r = Matrix3::from_columns(&[v.column(idx[0]).into_owned(), v.column(idx[1]).into_owned(), v.column(idx[2]).into_owned()]);
    if r.determinant() < 0.0 {
        r.column_mut(2).neg_mut();
    }
    ([a[(idx[0], idx[0])], a[(idx[1], idx[1])], a[(idx[2], idx[2])]], r)
}

fn written(inertia: &Inertia, armature: f64, extra: f64, change: Option<&'static str>) -> Written {
    let (d, v) = principal(&inertia.i_com());
    let diag = [d[0] + extra, d[1] + extra, d[2] + extra];
    let quat = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(v));
    Written { mass: inertia.m, com: inertia.com(), quat, diag, armature, change }
}

/// Triangle margin `A + B - C`, less what MuJoCo's own sum of the written
/// moments may round away (it checks `A + B < C` exactly): >= 0 passes.
fn margin(i: &Matrix3<f64>) -> f64 {
    let (d, _) = principal(i);
    d[0] + d[1] - d[2] - 16.0 * f64::EPSILON * d[2].abs()
}

fn loads(inertia: &Inertia) -> bool {
    let (d, _) = principal(&inertia.i_com());
    inertia.m >= FLOOR && d[0] >= FLOOR && margin(&inertia.i_com()) >= 0.0
}

/// Rule 3 of the module docs on the bodies' inertias, last to second.
fn regroup(model: &Model, inertias: &mut [Inertia], eps_i: f64) -> Result<(), ModelError> {
    for j in (1..inertias.len()).rev() {
        let ic = inertias[j].i_com();
        // Rounding-size deficits (point masses, plates) are rule 2's.
        if margin(&ic) + eps_i >= 0.0 {
            continue;
        }
        let p = match model.bodies[j].kind {
            JointKind::Revolute => Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 0.0)),
            JointKind::Prismatic => Matrix3::identity(),
        };
        let mut hi = 4.0 * ic.trace().abs() + 1e-300;
        if margin(&(ic + p * hi)) < 1e-12 * ic.trace() {
            let (d, _) = principal(&ic);
            return Err(ModelError::MjcfExport {
                body: model.joints[j].link.clone(),
                problem: format!("its inertia about the centre of mass has principal moments {d:?}, which break A + B >= C, and no inertia across its joint axis moved from its parent fixes that; MuJoCo holds no such body"),
            });
        }
        let mut lo = 0.0;
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            // Any a keeps the dynamics; a margin of 1e-12 survives rounding.
            if margin(&(ic + p * mid)) >= 1e-12 * ic.trace() {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let d = p * hi;
        let r = model.bodies[j].tree.rot;
        inertias[j].ibar += d;
        inertias[j - 1].ibar -= r * d * r.transpose();
    }
    Ok(())
}

/// Every body's inertial as written (see the module docs).
pub(crate) fn inertials(model: &Model) -> Result<Vec<Written>, ModelError> {
    let (eps_m, eps_i) = epsilons(model);
    let mut inertias: Vec<Inertia> = model.bodies.iter().map(|b| b.inertia).collect();
    regroup(model, &mut inertias, eps_i)?;
    let mut out = Vec::with_capacity(model.dof());
    for (k, b) in model.bodies.iter().enumerate() {
        let own = inertias[k];
        let moved = own != b.inertia;
        if loads(&own) {
            out.push(written(&own, b.armature, 0.0, moved.then_some("inertia across the joint axis regrouped with the parent body (exact)")));
            continue;
        }
        if k == 0 && b.kind == JointKind::Revolute {
            let m = own.m.max(eps_m);
            let c = own.h / m;
            let exact = Inertia::from_com(m, c, Matrix3::identity() * eps_i);
            let armature = b.armature + own.ibar[(2, 2)] - exact.ibar[(2, 2)];
            if armature >= 0.0 {
                out.push(Written { armature, change: Some("moment about the fixed first axis moved into the armature (exact)"), ..written(&exact, 0.0, 0.0, None) });
                continue;
            }
        }
        let mut inertia = own;
        if inertia.m < eps_m {
            inertia = inertia.add(&Inertia::from_com(eps_m, Vector3::zeros(), Matrix3::zeros()));
        }
        if margin(&inertia.i_com()) + eps_i < 0.0 {
            let (d, _) = principal(&inertia.i_com());
            return Err(ModelError::MjcfExport { body: model.joints[k].link.clone(), problem: format!("its inertia about the centre of mass has principal moments {d:?}, which break A + B >= C; MuJoCo holds no such body") });
        }
        out.push(written(&inertia, b.armature, eps_i, Some("tiny mass and inertia added (see ftc_dynamics::to_mjcf): change in M below 2e-12 of its norm")));
    }
    Ok(out)
}
