//! Nonsingular fast terminal sliding-mode control (ref. \[40\]) with the spec's reaching term.

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use super::{Controller, Reference};
use crate::math::{sat, Power};
use crate::state::JointState;
use crate::robot::DynamicsTerms;

/// The NFTSMC's gains (SPEC section 5): the surface's are ref. \[40\]'s, K and c_s the spec's
/// choice.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NftsmcParams {
    /// k1 of `s = e + k1 [e]^lam + k2 [e']^(p/q)`, rad^(1-lam).
    pub k1: f64,
    /// k2 of the surface, rad / (rad/s)^(p/q).
    pub k2: f64,
    /// lam > p/q.
    pub lam: f64,
    /// Numerator of the exponent p/q of e'; p and q are odd integers with 1 < p/q < 2.
    pub p: u32,
    /// Denominator of p/q.
    pub q: u32,
    /// Reaching gain K, rad/s^2 (51 = Gamma + a of the GFxTSMC, for a fair comparison).
    pub k: f64,
    /// Boundary layer c_s of `sat_cs(s)`, rad.
    pub c_s: f64,
}

impl Default for NftsmcParams {
    fn default() -> Self {
        Self { k1: 10.0, k2: 5.0, lam: 1.4, p: 9, q: 7, k: 51.0, c_s: 0.05 }
    }
}

/// `s = e + k1 [e]^lam + k2 [e']^(p/q)`,
/// `tau = C q' + G + M (q_d'' - (q/(p k2)) [e']^(2-p/q) (1 + k1 lam |e|^(lam-1)) - K sat(s))`.
#[derive(Clone, Debug)]
pub struct NonsingularFastTerminalSmc {
    p: NftsmcParams,
    pow_lam: Power,
    pow_lam1: Power,
    pow_pq: Power,
    pow_2pq: Power,
}

impl NonsingularFastTerminalSmc {
    /// The law with its exponents classified once ([`Power`]).
    pub fn new(p: NftsmcParams) -> Self {
        let pq = p.p as f64 / p.q as f64;
        Self { p, pow_lam: Power::new(p.lam), pow_lam1: Power::new(p.lam - 1.0), pow_pq: Power::new(pq), pow_2pq: Power::new(2.0 - pq) }
    }

    /// The sliding variable s, rad, of one joint's e (rad) and e' (rad/s).
    pub fn surface(&self, e: f64, ed: f64) -> f64 {
        e + self.p.k1 * self.pow_lam.signed(e) + self.p.k2 * self.pow_pq.signed(ed)
    }

    /// Commanded error acceleration e'', rad/s^2 (before the nominal model maps it to torque).
    pub fn error_acceleration(&self, e: f64, ed: f64) -> f64 {
        let p = &self.p;
        let s = self.surface(e, ed);
        -(p.q as f64 / (p.p as f64 * p.k2)) * self.pow_2pq.signed(ed) * (1.0 + p.k1 * p.lam * self.pow_lam1.abs_pow(e)) - p.k * sat(s, p.c_s)
    }
}

impl<const N: usize> Controller<N> for NonsingularFastTerminalSmc {
    fn fork(&self) -> Option<Box<dyn Controller<N>>> {
        Some(Box::new(self.clone()))
    }

    fn name(&self) -> &'static str {
        "nftsmc"
    }

    fn uses_compensation(&self) -> bool {
        false
    }

    fn torque(&mut self, x: &JointState<N>, r: &Reference<N>, d: &DynamicsTerms<N>, _c: &SVector<f64, N>) -> SVector<f64, N> {
        let v = SVector::<f64, N>::from_fn(|i, _| r.qdd[i] + self.error_acceleration(x.q[i] - r.q[i], x.qd[i] - r.qd[i]));
        d.m * v + d.bias
    }
}
