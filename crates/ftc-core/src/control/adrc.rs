//! Active disturbance rejection control (Han, "From PID to active disturbance rejection
//! control", IEEE TIE 56(3), 2009) with a linear extended state observer per joint and
//! Gao's bandwidth parameterisation ("Scaling and bandwidth-parameterization based controller
//! tuning", ACC 2003).
//!
//! The nominal model is the input gain and the known part of the drift: each joint obeys
//! `q'' = a + f` with `a = M^-1 (tau - C q' - G)` (b0 = M^-1) and f the total disturbance the
//! ESO estimates as x3. ESO, with `e_o = x1_hat - q` and `beta = (3 w_o, 3 w_o^2, w_o^3)` so that
//! its error's characteristic polynomial is `(s + w_o)^3`:
//! `x1_hat' = x2_hat - beta1 e_o`, `x2_hat' = x3_hat + a - beta2 e_o`, `x3_hat' = -beta3 e_o`.
//! Law: `a = q_d'' - 2 w_c (x2_hat - q_d') - w_c^2 (x1_hat - q_d) - x3_hat`,
//! `tau = M a + C q' + G`: with the estimate converged the error obeys `(s + w_c)^2`.
//! The ESO is integrated by the law, forward Euler from the previous sample's derivatives over
//! the interval since it (h on a regular clock), from `(q, q', 0)` at the first sample after
//! a reset. No observer compensation: x3 is the
//! law's own estimate.

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use super::{Controller, Reference};
use crate::robot::DynamicsTerms;
use crate::state::JointState;

/// The ADRC's bandwidths. Defaults: w_c = 15 1/s, near the CTC's natural frequency
/// sqrt(200) = 14.1 1/s; w_o = 5 w_c = 75 1/s, Gao's rule of three to five times w_c, so the
/// ESO settles in about 0.1 s and its forward-Euler step `1 - h w_o` = 0.925 at h = 1 ms.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdrcParams {
    /// Controller bandwidth w_c: the error's double pole at -w_c, 1/s.
    pub omega_c: f64,
    /// Observer bandwidth w_o: the ESO's triple pole at -w_o, 1/s.
    pub omega_o: f64,
}

impl Default for AdrcParams {
    fn default() -> Self {
        Self { omega_c: 15.0, omega_o: 75.0 }
    }
}

/// Per joint (x1_hat, x2_hat, x3_hat), or their derivatives.
pub type EsoVector<const N: usize> = [SVector<f64, N>; 3];

/// The ADRC with its ESO state (x1_hat, x2_hat, x3_hat) per joint.
#[derive(Clone, Debug)]
pub struct Adrc<const N: usize> {
    p: AdrcParams,
    dt: f64,
    /// (x1_hat, x2_hat, x3_hat) and their derivatives at the previous sample.
    eso: Option<(EsoVector<N>, EsoVector<N>)>,
}

impl<const N: usize> Adrc<N> {
    /// The law, its ESO started at the first sample, integrated over `h`, s, until told
    /// otherwise.
    pub fn new(p: AdrcParams, h: f64) -> Self {
        Self { p, dt: h, eso: None }
    }

    /// The ESO's (x1_hat rad, x2_hat rad/s, x3_hat rad/s^2) the last sample used; None before
    /// the first.
    pub fn estimate(&self) -> Option<&EsoVector<N>> {
        self.eso.as_ref().map(|(x, _)| x)
    }
}

impl<const N: usize> Controller<N> for Adrc<N> {
    fn fork(&self) -> Option<Box<dyn Controller<N>>> {
        Some(Box::new(self.clone()))
    }

    fn name(&self) -> &'static str {
        "adrc"
    }

    fn uses_compensation(&self) -> bool {
        false
    }

    fn reset(&mut self) {
        self.eso = None;
    }

    fn set_interval(&mut self, dt: f64) {
        self.dt = dt;
    }

    fn torque(&mut self, x: &JointState<N>, r: &Reference<N>, d: &DynamicsTerms<N>, _c: &SVector<f64, N>) -> SVector<f64, N> {
        let (wc, wo, dt) = (self.p.omega_c, self.p.omega_o, self.dt);
        let (xh, rate) = self.eso.get_or_insert_with(|| ([x.q, x.qd, SVector::zeros()], [SVector::zeros(); 3]));
        for (xi, di) in xh.iter_mut().zip(rate.iter()) {
            *xi += di * dt;
        }
        let [x1, x2, x3] = *xh;
        let a = r.qdd - (x2 - r.qd) * (2.0 * wc) - (x1 - r.q) * (wc * wc) - x3;
        let eo = x1 - x.q;
        *rate = [x2 - eo * (3.0 * wo), x3 + a - eo * (3.0 * wo * wo), -eo * (wo * wo * wo)];
        d.m * a + d.bias
    }
}
