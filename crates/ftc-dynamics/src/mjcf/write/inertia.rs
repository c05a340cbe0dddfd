//! Body inertias as MuJoCo will take them, for [`crate::to_mjcf`]: MuJoCo
//! refuses the degenerate inertias every loader here accepts, so each is
//! written changed, by three rules (two exact, one within a proven bound)
//! set out with the proof on [`to_mjcf`](crate::to_mjcf) under "Degenerate
//! inertias"; the code below refers to them by number.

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

/// The tiny mass and inertia of rule 2's bound (on `to_mjcf`).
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

/// Rule 3 (on `to_mjcf`) on the bodies' inertias, last to second.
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

/// Every body's inertial as written (the rules on `to_mjcf`).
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
