//! Adaptive-gain sliding-mode control (Plestan, Shtessel, Brégeault and Poznyak, "New
//! methodologies for adaptive sliding mode control", Int. J. Control 83(9), 2010)
//! on the linear surface `s = e' + Lambda e`, e = q - q_d as in the CTC:
//! `tau = M (q_d'' - Lambda e' - Omega_c - K sat(s / phi)) + C q' + G`, each joint's gain
//! `K' = k_bar |s| sign(|s| - eps)` while K > mu and `K' = mu` at K <= mu (their gain law), held
//! in [mu, max_gain].
//!
//! Plestan et al. switch with sign(s); at ftc's h = 1 ms that chatters by about K h, which
//! keeps |s| above a small eps and the gain rising, so the switch is Slotine and Li's
//! boundary layer, inside which |s| settles at phi |d| / K and the gain stops once that is
//! below eps. The gain falls again when the disturbance does (unlike Huang, Kuo and Chang
//! 2008's K' = gamma |s|, which only grows). max_gain bounds it because noise and
//! unmodelled dynamics keep |s| above eps on a real arm: without the bound K grows until the
//! sampled layer's pole `1 - h K / phi` leaves the unit circle.

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use super::{linear_surface_torque, Controller, Reference};
use crate::math::{sat_layer, sign};
use crate::robot::DynamicsTerms;
use crate::state::JointState;

/// The adaptive SMC's gains. Defaults: Lambda = 10 1/s and phi = 0.5 rad/s as the
/// boundary-layer SMC, K starting at its K = 51 rad/s^2; eps = 0.05 rad/s, a tenth of the
/// layer (the steady |s| that stops the growth); k_bar = 100 1/s (|s| = phi adds 50 rad/s^2 a
/// second); mu = 1 rad/s^2; max_gain = 250 rad/s^2, so h K / phi <= 0.5 at h = 1 ms.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdaptiveSmcParams {
    /// Lambda of `s = e' + Lambda e`, 1/s.
    pub lam: f64,
    /// Boundary-layer width phi, rad/s.
    pub phi: f64,
    /// K at the first sample, rad/s^2.
    pub k0: f64,
    /// Adaptation rate k_bar of `K' = k_bar |s| sign(|s| - eps)`, 1/s.
    pub k_bar: f64,
    /// The |s| below which the gain decreases, rad/s.
    pub eps: f64,
    /// Lower bound mu of the gain, rad/s^2.
    pub mu: f64,
    /// Upper bound of the gain, rad/s^2.
    pub max_gain: f64,
}

impl Default for AdaptiveSmcParams {
    fn default() -> Self {
        Self { lam: 10.0, phi: 0.5, k0: 51.0, k_bar: 100.0, eps: 0.05, mu: 1.0, max_gain: 250.0 }
    }
}

/// The adaptive SMC with its gain K per joint; it subtracts a driving observer's
/// compensation.
#[derive(Clone, Debug)]
pub struct AdaptiveSmc<const N: usize> {
    p: AdaptiveSmcParams,
    dt: f64,
    k: SVector<f64, N>,
    /// K' at the previous sample, rad/s^3 (zero before the first).
    rate: SVector<f64, N>,
}

impl<const N: usize> AdaptiveSmc<N> {
    /// The law at K = k0, adapting over the sample period `h`, s, until told otherwise.
    pub fn new(p: AdaptiveSmcParams, h: f64) -> Self {
        Self { p, dt: h, k: SVector::repeat(p.k0), rate: SVector::zeros() }
    }

    /// Each joint's gain K, rad/s^2, the last sample used.
    pub fn gain(&self) -> &SVector<f64, N> {
        &self.k
    }
}

impl<const N: usize> Controller<N> for AdaptiveSmc<N> {
    fn fork(&self) -> Option<Box<dyn Controller<N>>> {
        Some(Box::new(self.clone()))
    }

    fn name(&self) -> &'static str {
        "asmc"
    }

    fn uses_compensation(&self) -> bool {
        true
    }

    fn reset(&mut self) {
        self.k = SVector::repeat(self.p.k0);
        self.rate = SVector::zeros();
    }

    fn set_interval(&mut self, dt: f64) {
        self.dt = dt;
    }

    fn torque(&mut self, x: &JointState<N>, r: &Reference<N>, d: &DynamicsTerms<N>, comp: &SVector<f64, N>) -> SVector<f64, N> {
        let (p, dt, k, rate) = (self.p, self.dt, &mut self.k, &mut self.rate);
        linear_surface_torque(x, r, d, comp, p.lam, |i, s| {
            k[i] = (k[i] + dt * rate[i]).clamp(p.mu, p.max_gain);
            rate[i] = if k[i] > p.mu { p.k_bar * s.abs() * sign(s.abs() - p.eps) } else { p.mu };
            -k[i] * sat_layer(s, p.phi)
        })
    }
}
