//! Nonsingular global fixed-time sliding-mode control (45)-(52) with the boundary method (58),
//! as corrected and regularised in SPEC section 5.

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use super::{Controller, Reference};
use crate::math::{sat, Power};
use crate::state::JointState;
use crate::robot::DynamicsTerms;

/// The GFxTSMC's gains (SPEC section 5: the paper's k1, k2, alpha, gam, Gamma, a, c_s; the
/// spec's lam1, lam2, m1, m2, T_min, which the paper does not give).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GfxtsmcParams {
    /// k1 of `T = e' + k1 [e]^alpha` (45), (rad/s) / rad^alpha.
    pub k1: f64,
    /// k2 of (45) as corrected, so that on s = 0 `e' = -k1 [e]^alpha - k2 [e]^gam` (46),
    /// (rad/s) / rad^gam.
    pub k2: f64,
    /// alpha > 1.
    pub alpha: f64,
    /// 1/2 < gam < 1.
    pub gam: f64,
    /// Gamma, the bound on the estimation error (28), rad/s^2.
    pub big_gamma: f64,
    /// The small constant a of (52) added to Gamma, rad/s^2.
    pub a: f64,
    /// Boundary layer c_s of `sat_cs(s)` (58), rad.
    pub c_s: f64,
    /// lambda_1 of (52), (rad/s^2) / rad^m1.
    pub lam1: f64,
    /// lambda_2 of (52), (rad/s^2) / rad^m2.
    pub lam2: f64,
    /// 0 < m1 < 1.
    pub m1: f64,
    /// m2 > 1.
    pub m2: f64,
    /// Floor on |T| in the negative power `|T|^(1 - 1/gam)`, rad/s.
    pub t_min: f64,
}

impl Default for GfxtsmcParams {
    fn default() -> Self {
        Self { k1: 3.0, k2: 3.0, alpha: 1.75, gam: 0.75, big_gamma: 50.0, a: 1.0, c_s: 0.05, lam1: 5.0, lam2: 5.0, m1: 0.5, m2: 1.5, t_min: 1e-3 }
    }
}

/// Surface (45, corrected) `s = e + k2^(-1/gam) [T]^(1/gam)`, `T = e' + k1 [e]^alpha`, and the
/// law `e'' = -k1 alpha |e|^(alpha-1) e' - gam k2^(1/gam) max(|T|, T_min)^(1-1/gam) e' -
/// (Gamma + a) sat(s) - lam1 [s]^m1 - lam2 [s]^m2` ((50)-(52) and (58) as corrected and
/// regularised by SPEC section 5), mapped to torque through M after subtracting f and the
/// observer's compensation.
#[derive(Clone, Debug)]
pub struct NonsingularFixedTimeSmc {
    p: GfxtsmcParams,
    pow_alpha: Power,
    pow_alpha1: Power,
    pow_inv_gam: Power,
    pow_inv_gam1: Power,
    pow_neg: Power,
    pow_m1: Power,
    pow_m2: Power,
    k2_inv: f64,
    damping: f64,
}

/// The sliding variable and its parts, per joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceValue {
    /// s of (45), rad.
    pub s: f64,
    /// `T = e' + k1 [e]^alpha`, rad/s.
    pub t: f64,
    /// g = (1/gam) k2^(-1/gam) |T|^(1/gam - 1) >= 0, the gain of s' on e'', s^2.
    pub g: f64,
}

impl NonsingularFixedTimeSmc {
    /// The law with its exponents classified and constant factors formed once.
    pub fn new(p: GfxtsmcParams) -> Self {
        let ig = 1.0 / p.gam;
        Self {
            p,
            pow_alpha: Power::new(p.alpha),
            pow_alpha1: Power::new(p.alpha - 1.0),
            pow_inv_gam: Power::new(ig),
            pow_inv_gam1: Power::new(ig - 1.0),
            pow_neg: Power::new(1.0 - ig),
            pow_m1: Power::new(p.m1),
            pow_m2: Power::new(p.m2),
            k2_inv: p.k2.powf(-ig),
            damping: p.gam * p.k2.powf(ig),
        }
    }

    /// The gains it was built with.
    pub fn params(&self) -> &GfxtsmcParams {
        &self.p
    }

    /// s, T and g of (45) as corrected by SPEC section 5, for one joint's e (rad), e' (rad/s).
    #[inline]
    pub fn surface(&self, e: f64, ed: f64) -> SurfaceValue {
        let t = ed + self.p.k1 * self.pow_alpha.signed(e);
        let s = e + self.k2_inv * self.pow_inv_gam.signed(t);
        let g = self.k2_inv / self.p.gam * self.pow_inv_gam1.abs_pow(t);
        SurfaceValue { s, t, g }
    }

    /// Exact s' for a given e'' (rad/s^2): (47) as corrected by SPEC section 5, rad/s.
    pub fn surface_rate(&self, e: f64, ed: f64, edd: f64) -> f64 {
        let sv = self.surface(e, ed);
        ed + sv.g * (edd + self.p.k1 * self.p.alpha * self.pow_alpha1.abs_pow(e) * ed)
    }

    /// The reaching law `R(s) = (Gamma + a) sat_cs(s) + lam1 [s]^m1 + lam2 [s]^m2` of (52)
    /// with the boundary method (58), rad/s^2.
    #[inline]
    pub fn reaching(&self, s: f64) -> f64 {
        let p = &self.p;
        (p.big_gamma + p.a) * sat(s, p.c_s) + p.lam1 * self.pow_m1.signed(s) + p.lam2 * self.pow_m2.signed(s)
    }

    /// Commanded e'', rad/s^2: everything inside M(...) of the spec's law except
    /// -f - Omega_c + q_d''.
    #[inline]
    pub fn error_acceleration(&self, e: f64, ed: f64) -> f64 {
        let sv = self.surface(e, ed);
        let t_reg = sv.t.abs().max(self.p.t_min);
        -self.p.k1 * self.p.alpha * self.pow_alpha1.abs_pow(e) * ed - self.damping * self.pow_neg.abs_pow(t_reg) * ed - self.reaching(sv.s)
    }
}

impl<const N: usize> Controller<N> for NonsingularFixedTimeSmc {
    fn fork(&self) -> Option<Box<dyn Controller<N>>> {
        Some(Box::new(self.clone()))
    }

    fn name(&self) -> &'static str {
        "gfxtsmc"
    }

    fn uses_compensation(&self) -> bool {
        true
    }

    #[inline]
    fn torque(&mut self, x: &JointState<N>, r: &Reference<N>, d: &DynamicsTerms<N>, comp: &SVector<f64, N>) -> SVector<f64, N> {
        let v = SVector::<f64, N>::from_fn(|i, _| r.qdd[i] - comp[i] + self.error_acceleration(x.q[i] - r.q[i], x.qd[i] - r.qd[i]));
        // M (-f + v) with f = M^-1 (-C q' - G).
        d.m * v + d.bias
    }
}
