//! What a link's mass and inertia may be, in one place so the URDF and MJCF
//! loaders accept and refuse the same bodies with the same words.

use nalgebra::{Matrix3, SymmetricEigen};

/// How strictly link inertias are checked.
///
/// Robot files people have are not all physical: CAD exports and hand-written
/// files hold frame-only links (no `<inertial>`, or mass and inertia zero),
/// point masses (a mass, zero inertia), rods (one principal moment zero) and
/// plates (`A + B = C` exactly, so rounding puts it a hair over). Pinocchio
/// and MuJoCo (after its bounds) simulate all of them, so the default
/// ([`InertiaChecks::Lenient`]) accepts them and says so in a note. What
/// no engine can use is refused, naming the value: a negative or non-finite
/// mass, an inertia with a negative principal moment beyond
/// [`PSD_TOLERANCE`] of the largest one, or one that breaks the triangle
/// inequality `A + B >= C` by more than [`TRIANGLE_TOLERANCE`] of `C`
/// (1e-6 admits inertias printed with six significant digits, as CAD tools
/// write them; a real body breaks it by far more, e.g. the rotor-like links of
/// DH tables: `A = B = 0`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum InertiaChecks {
    /// What robot files have (see above): mass >= 0, positive
    /// semidefinite inertia within [`PSD_TOLERANCE`], triangle inequality
    /// within [`TRIANGLE_TOLERANCE`].
    #[default]
    Lenient,
    /// A physical body (`--strict`): a link with mass has a positive-definite
    /// inertia obeying the triangle inequality (to 1e-9), a massless link
    /// has zero inertia.
    Strict,
    /// Only mass >= 0 and a positive semidefinite inertia: the rotor-like
    /// links of DH tables (RTB's PUMA link 1: m = 0, I = diag(0, 0.35, 0)),
    /// as a URDF exported from such a table holds them.
    PsdOnly,
}

/// A negative principal moment larger than this fraction of the largest
/// moment makes an inertia not positive semidefinite.
pub const PSD_TOLERANCE: f64 = 1e-9;

/// `A + B >= C (1 - TRIANGLE_TOLERANCE)` for sorted principal moments.
pub const TRIANGLE_TOLERANCE: f64 = 1e-6;

/// Why a mass or inertia was refused (the caller adds file and link names).
#[derive(Debug)]
pub enum Refusal {
    Mass(f64),
    Inertia(String),
}

/// Principal moments, ascending.
pub fn principal_moments(i: &Matrix3<f64>) -> [f64; 3] {
    let mut e = SymmetricEigen::new(*i).eigenvalues;
    e.as_mut_slice().sort_by(f64::total_cmp);
    [e[0], e[1], e[2]]
}

/// Checks mass `m` and inertia `i` (about the centre of mass); on success
/// returns a note for the degenerate kinds (frame only, point mass, rod,
/// plate, massless inertia) that the lenient checks let through.
pub fn check(m: f64, i: &Matrix3<f64>, checks: InertiaChecks) -> Result<Option<String>, Refusal> {
    if !m.is_finite() || m < 0.0 {
        return Err(Refusal::Mass(m));
    }
    if i.iter().any(|v| !v.is_finite()) {
        return Err(Refusal::Inertia("has a non-finite entry".into()));
    }
    if (i - i.transpose()).abs().max() > 1e-12 * i.abs().max() {
        return Err(Refusal::Inertia("is not symmetric".into()));
    }
    let zero = i.iter().all(|v| *v == 0.0);
    let e = principal_moments(i);
    match checks {
        InertiaChecks::Strict => {
            if m == 0.0 && !zero {
                return Err(Refusal::Mass(m));
            }
            if m > 0.0 {
                if e[0] <= 0.0 {
                    return Err(Refusal::Inertia(format!("is not positive definite: principal moments {e:?}")));
                }
                if e[0] + e[1] < e[2] * (1.0 - 1e-9) {
                    return Err(Refusal::Inertia(format!("violates the triangle inequality: principal moments {e:?}, {} + {} < {}", e[0], e[1], e[2])));
                }
            }
            Ok(None)
        }
        InertiaChecks::PsdOnly | InertiaChecks::Lenient => {
            if e[0] < -PSD_TOLERANCE * e[2].abs() || (e[2] <= 0.0 && !zero) {
                return Err(Refusal::Inertia(format!("is not positive semidefinite: principal moments {e:?} (allowed: each >= -{PSD_TOLERANCE:e} x the largest)")));
            }
            if checks == InertiaChecks::Lenient && e[0] + e[1] < e[2] * (1.0 - TRIANGLE_TOLERANCE) {
                return Err(Refusal::Inertia(format!(
                    "violates the triangle inequality: principal moments {e:?}, {} + {} < {} (allowed: A + B >= C (1 - {TRIANGLE_TOLERANCE:e}); no rigid body has such an inertia)",
                    e[0], e[1], e[2]
                )));
            }
            Ok(degenerate_note(m, zero, e))
        }
    }
}

fn degenerate_note(m: f64, zero: bool, e: [f64; 3]) -> Option<String> {
    let small = |x: f64| x <= 1e-12 * e[2];
    if m == 0.0 && zero {
        Some("no mass: a frame only".into())
    } else if m == 0.0 {
        Some(format!("zero mass but an inertia (principal moments {e:?}): a rotor-like link"))
    } else if zero {
        Some(format!("a point mass ({m} kg, zero inertia)"))
    } else if small(e[0]) {
        Some(format!("a rod-like inertia: principal moments {e:?}, one is zero"))
    } else if e[0] + e[1] <= e[2] * (1.0 + 1e-9) {
        Some(format!("a plate-like inertia: principal moments {e:?}, A + B = C"))
    } else {
        None
    }
}
