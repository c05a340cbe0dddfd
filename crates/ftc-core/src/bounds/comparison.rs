//! Settling of each bound's comparison system from one initial error, measured by simulation.
//!
//! Integration is adaptive Dormand-Prince 5(4) with relative error control (rtol 1e-10), so
//! the step follows `|z| / |z'|` from z0 = 1e8 (time scale ~1e-7 s) down to the tolerance, and
//! the instant the tolerance set is entered is located by bisection (see `integrate`). The
//! scalar laws are monotone, so there the first entry is the settling time; the super-twisting
//! error system spirals, so its settling time is the last entry, found by integrating on until
//! the state is 1e6 times deeper inside (it cannot come back out from there: the system is
//! homogeneous and its revolutions contract).

use serde::Serialize;

use super::integrate::{settle, Options, System};
use super::lemma::lemma1_time;
use super::phases::{fxtsmo_observer, fxtsosmo_observer, reaching_g_threshold, reaching_phase, sliding_phase};
use super::GainError;
use crate::control::GfxtsmcParams;
use crate::math::sign;
use crate::observer::{FxtsmoParams, FxtsosmoParams};

/// `z' = -sum_j c_j [z]^e_j`, or per component of a vector of equal laws.
struct Scalar<'a>(&'a [(f64, f64)]);

fn law(terms: &[(f64, f64)], z: f64) -> f64 {
    -terms.iter().map(|&(c, e)| c * z.abs().powf(e) * sign(z)).sum::<f64>()
}

impl<const D: usize> System<D> for Scalar<'_> {
    fn rhs(&self, y: &[f64; D], _: &[f64; D]) -> [f64; D] {
        std::array::from_fn(|i| law(self.0, y[i]))
    }
}

/// FxTSOSMO error (24) with `sigma = Omega - xi`:
/// `e' = -lam1 [e]^(1/2) - kappa2 [e]^g2 + sigma`, `sigma' = -k sign(e) + d(t)`, and the
/// worst-case-like disturbance rate `d = L sign(sigma)`: it weakens xi's gain to k - L while
/// |sigma| shrinks and strengthens it to k + L while |sigma| grows (the m and M of (23)).
struct SuperTwisting {
    lam1: f64,
    kappa2: f64,
    g2: f64,
    k: f64,
    l: f64,
}

impl System<2> for SuperTwisting {
    fn rhs(&self, y: &[f64; 2], mode: &[f64; 2]) -> [f64; 2] {
        let e = y[0];
        let de = -self.lam1 * e.abs().sqrt() * sign(e) - self.kappa2 * e.abs().powf(self.g2) * sign(e) + y[1];
        [de, -self.k * mode[0] + self.l * mode[1]]
    }

    /// A component at exactly 0 takes the sign it is about to have.
    fn mode(&self, y: &[f64; 2]) -> [f64; 2] {
        let me = if y[0] != 0.0 { sign(y[0]) } else { sign(y[1]) };
        let ms = if y[1] != 0.0 { sign(y[1]) } else { -me };
        [me, ms]
    }
}

/// Which comparison system.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Law {
    /// `z' = -a [z]^p - b [z]^r` (Lemma 1): sliding phase (46), FxTSMO error (15).
    FixedTime {
        /// Gain of the term with p < 1.
        a: f64,
        /// 0 < p < 1.
        p: f64,
        /// Gain of the term with r > 1.
        b: f64,
        /// r > 1.
        r: f64,
    },
    /// `z' = -k [z]^gam`, 0 < gam < 1: settles in `|z0|^(1-gam) / (k (1-gam))`.
    FiniteTime {
        /// Gain.
        k: f64,
        /// 0 < gam < 1.
        gam: f64,
    },
    /// `z' = -k z`: never settles to 0; reaches |z| = tol after `ln(|z0|/tol)/k`.
    Asymptotic {
        /// Rate, 1/s.
        k: f64,
    },
    /// Reaching phase with g = 1: `s_i' = -lam1 [s_i]^m1 - lam2 [s_i]^m2`, s(0) = z0 (1, -1, 1).
    Reaching {
        /// lambda_1 of (52).
        lam1: f64,
        /// 0 < m1 < 1.
        m1: f64,
        /// lambda_2 of (52).
        lam2: f64,
        /// m2 > 1.
        m2: f64,
    },
    /// FxTSOSMO error (24) with e(0) = z0, sigma(0) = 0 and `d = L sign(sigma)`.
    SuperTwisting {
        /// lambda_1 = kappa1 + mu1 of (23).
        lam1: f64,
        /// kappa2 of (21).
        kappa2: f64,
        /// g2 of (21).
        g2: f64,
        /// The constant sliding gain k, rad/s^3.
        k: f64,
        /// L, the bound on |dOmega/dt| (8), rad/s^3.
        l: f64,
    },
}

/// One simulated settling.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Settling {
    /// Time to enter the tolerance set and stay, s; None if not within the time limit.
    pub time: Option<f64>,
    /// Upper bound on the time left from the tolerance to exactly 0 (scalar laws with a
    /// term of exponent < 1: `tol^(1-p) / (a (1-p))`), s.
    pub tail: Option<f64>,
    /// Integration steps tried, rejected ones included.
    pub steps: usize,
}

impl Law {
    /// The reaching law of the controller's gains, with g = 1.
    pub fn reaching(g: &GfxtsmcParams) -> Self {
        Law::Reaching { lam1: g.lam1, m1: g.m1, lam2: g.lam2, m2: g.m2 }
    }

    /// Sliding phase (46).
    pub fn sliding(g: &GfxtsmcParams) -> Self {
        Law::FixedTime { a: g.k2, p: g.gam, b: g.k1, r: g.alpha }
    }

    /// Simulates from z0 (> 0) until `|z| < tol` for good (for the super-twisting error: until
    /// `|e| < tol` and `|sigma| < lam1 tol^(1/2)`, the balance of its first line), or `t_end`.
    pub fn settle(&self, z0: f64, tol: f64, t_end: f64) -> Settling {
        let opt = Options { rtol: 1e-10, atol: 1e-9 * tol, h_max: (t_end / 200.0).max(1e-3), t_end };
        let smallest = |terms: &[(f64, f64)]| terms.iter().filter(|t| t.1 < 1.0).map(|&(c, e)| tol.powf(1.0 - e) / (c * (1.0 - e))).reduce(f64::min);
        match *self {
            Law::FixedTime { a, p, b, r } => scalar(&[(a, p), (b, r)], z0, tol, &opt, smallest),
            Law::FiniteTime { k, gam } => scalar(&[(k, gam)], z0, tol, &opt, smallest),
            Law::Asymptotic { k } => scalar(&[(k, 1.0)], z0, tol, &opt, smallest),
            Law::Reaching { lam1, m1, lam2, m2 } => {
                let terms = [(lam1, m1), (lam2, m2)];
                let inside = |y: &[f64; 3]| y.iter().all(|v| v.abs() < tol);
                let out = settle(&Scalar(&terms), [z0, -z0, z0], &opt, &inside, &inside);
                Settling { time: out.settle.filter(|_| out.done), tail: smallest(&terms), steps: out.steps }
            }
            Law::SuperTwisting { lam1, kappa2, g2, k, l } => {
                let sys = SuperTwisting { lam1, kappa2, g2, k, l };
                let tol_s = lam1 * tol.sqrt();
                // The stop criterion lies 1e6 times inside the tolerance: keep relative control there.
                let opt = Options { atol: 1e-15 * tol, ..opt };
                let inside = |y: &[f64; 2]| y[0].abs() < tol && y[1].abs() < tol_s;
                let deep = |y: &[f64; 2]| y[0].abs() < 1e-6 * tol && y[1].abs() < 1e-3 * tol_s;
                let out = settle(&sys, [z0, 0.0], &opt, &inside, &deep);
                Settling { time: out.settle.filter(|_| out.done), tail: None, steps: out.steps }
            }
        }
    }
}

impl Law {
    /// The time from z0 to the tolerance in closed form or by quadrature, where there is one
    /// (not for the super-twisting error), s: an independent check of [`Law::settle`].
    pub fn reference_time(&self, z0: f64, tol: f64) -> Option<f64> {
        match *self {
            Law::FixedTime { a, p, b, r } => Some(lemma1_time(a, p, b, r, tol, z0)),
            Law::Reaching { lam1, m1, lam2, m2 } => Some(lemma1_time(lam1, m1, lam2, m2, tol, z0)),
            Law::FiniteTime { k, gam } => Some((z0.powf(1.0 - gam) - tol.powf(1.0 - gam)) / (k * (1.0 - gam))),
            Law::Asymptotic { k } => Some((z0 / tol).ln() / k),
            Law::SuperTwisting { .. } => None,
        }
    }
}

/// One comparison system of the study with the bound it is checked against.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ComparisonSystem {
    /// Short key, e.g. `sliding`.
    pub name: &'static str,
    /// One line with its equation number and gains.
    pub description: String,
    /// The system simulated.
    pub law: Law,
    /// s; None for the finite-time and asymptotic laws, whose settling grows with z0.
    pub bound: Option<f64>,
    /// The supremum of its settling time where the bound gives one in closed form, s.
    pub exact_worst_case: Option<f64>,
    /// Simulation horizon, s.
    pub t_end: f64,
}

/// The study's systems for the given gains: the four phases of the fixed-time proof, then a
/// finite-time law and an asymptotic one with the sliding phase's k2 and gam for contrast.
/// `l` and `k` set the FxTSOSMO error's disturbance rate bound and constant gain.
pub fn paper_systems(g: &GfxtsmcParams, o1: &FxtsmoParams, o2: &FxtsosmoParams, l: f64, k: f64) -> Result<Vec<ComparisonSystem>, GainError> {
    let sys = |name, description: String, law, b: Option<super::Bound>, t_end| ComparisonSystem {
        name,
        description,
        law,
        bound: b.as_ref().and_then(|b| b.value),
        exact_worst_case: b.as_ref().and_then(|b| b.exact_worst_case),
        t_end,
    };
    let lam1 = o2.kappa1 + o2.mu1;
    Ok(vec![
        sys("sliding", "sliding phase (46)".into(), Law::sliding(g), Some(sliding_phase(g)?), 50.0),
        sys("fxtsmo", "FxTSMO error (15), sign term cancelled by Omega".into(), Law::FixedTime { a: o1.kappa1, p: o1.g1, b: o1.kappa2, r: o1.g2 }, Some(fxtsmo_observer(o1)?), 50.0),
        sys(
            "fxtsosmo",
            format!("FxTSOSMO error (24), L = {l:.2}, k = {k:.2}, d = L sign(Omega - xi)"),
            Law::SuperTwisting { lam1, kappa2: o2.kappa2, g2: o2.g2, k, l },
            Some(fxtsosmo_observer(o2, k, l)?),
            50.0,
        ),
        sys("reaching", "reaching phase (40), g = 1, 3 joints".into(), Law::reaching(g), Some(reaching_phase(g, 3)?), 50.0),
        sys("finite_time", format!("finite time z' = -{} [z]^{}", g.k2, g.gam), Law::FiniteTime { k: g.k2, gam: g.gam }, None, 400.0),
        sys("asymptotic", format!("asymptotic z' = -{} z", g.k2), Law::Asymptotic { k: g.k2 }, None, 100.0),
    ])
}

fn scalar(terms: &[(f64, f64)], z0: f64, tol: f64, opt: &Options, tail: impl Fn(&[(f64, f64)]) -> Option<f64>) -> Settling {
    let inside = |y: &[f64; 1]| y[0].abs() < tol;
    let out = settle(&Scalar(terms), [z0], opt, &inside, &inside);
    Settling { time: out.settle.filter(|_| out.done), tail: tail(terms), steps: out.steps }
}

/// `per_decade` log-spaced values from lo to hi, both included.
pub fn log_space(lo: f64, hi: f64, per_decade: usize) -> Vec<f64> {
    let decades = (hi / lo).log10();
    let n = (decades * per_decade as f64).round().max(1.0) as usize;
    (0..=n).map(|i| lo * 10f64.powf(decades * i as f64 / n as f64)).collect()
}

/// |e| at which the reaching phase's premise g >= 1 stops holding on approach to s = 0
/// (there |T| = k2 |e|^gam): `(T*/k2)^(1/gam)`, rad (25.6 by default).
pub fn reaching_g_error(g: &GfxtsmcParams) -> f64 {
    (reaching_g_threshold(g) / g.k2).powf(1.0 / g.gam)
}
