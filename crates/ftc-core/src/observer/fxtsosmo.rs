//! Fixed-time second-order (super-twisting) sliding-mode observer (21)-(22).

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use super::{AdaptiveGain, AdaptiveGainParams, Observer, ObserverInput};
use crate::math::{sign, Power};

/// What a controller driven by the FxTSOSMO subtracts (SPEC section 4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Compensation {
    /// The continuous estimate xi (default).
    Xi,
    /// `u_stw = mu1 [e_o]^(1/2) + xi`, as (50) prints.
    UStw,
}

/// The FxTSOSMO's gains (section 5 and SPEC section 4).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FxtsosmoParams {
    /// kappa1 of the `[e_o]^(1/2)` term of (21), (rad/s^2) / (rad/s)^(1/2).
    pub kappa1: f64,
    /// kappa2 of the `[e_o]^g2` term of (21), (rad/s^2) / (rad/s)^g2.
    pub kappa2: f64,
    /// mu1 of u_stw (22), (rad/s^2) / (rad/s)^(1/2).
    pub mu1: f64,
    /// g2 > 2 (stated with (21)); g1 = 1/2 is fixed by Theorem 2.
    pub g2: f64,
    /// Explicit Euler sub-steps per sample.
    pub substeps: usize,
    /// What a driven controller subtracts.
    pub compensation: Compensation,
    /// The adaptive gain k(t) of (22), law (26).
    pub adaptive: AdaptiveGainParams,
}

impl Default for FxtsosmoParams {
    fn default() -> Self {
        Self { kappa1: 10.0, kappa2: 20.0, mu1: 10.0, g2: 2.5, substeps: 10, compensation: Compensation::Xi, adaptive: AdaptiveGainParams::default() }
    }
}

/// FxTSOSMO (21)-(22): `v' = M^-1 tau + f + u_stw + kappa1 [e_o]^(1/2) + kappa2 [e_o]^g2`,
/// `u_stw = mu1 [e_o]^(1/2) + xi`, `xi' = k sign(e_o)`, Omega_hat = xi.
#[derive(Clone, Debug)]
pub struct FixedTimeSuperTwistingObserver<const N: usize> {
    p: FxtsosmoParams,
    half: Power,
    pow2: Power,
    v: SVector<f64, N>,
    xi: SVector<f64, N>,
    gain: AdaptiveGain<N>,
}

impl<const N: usize> FixedTimeSuperTwistingObserver<N> {
    /// The observer at rest; [`Observer::reset`] gives it v(0) = q'(0).
    pub fn new(p: FxtsosmoParams) -> Self {
        Self { p, half: Power::new(0.5), pow2: Power::new(p.g2), v: SVector::zeros(), xi: SVector::zeros(), gain: AdaptiveGain::new(p.adaptive) }
    }
}

impl<const N: usize> Observer<N> for FixedTimeSuperTwistingObserver<N> {
    fn fork(&self) -> Option<Box<dyn Observer<N>>> {
        Some(Box::new(self.clone()))
    }

    fn name(&self) -> &'static str {
        "fxtsosmo"
    }

    fn reset(&mut self, qd0: &SVector<f64, N>) {
        self.v = *qd0;
        self.xi = SVector::zeros();
        self.gain.reset();
    }

    fn estimate(&self) -> SVector<f64, N> {
        self.xi
    }

    fn compensation(&self, qd: &SVector<f64, N>) -> SVector<f64, N> {
        match self.p.compensation {
            Compensation::Xi => self.xi,
            Compensation::UStw => SVector::from_fn(|i, _| self.p.mu1 * self.half.signed(qd[i] - self.v[i]) + self.xi[i]),
        }
    }

    fn gain(&self) -> SVector<f64, N> {
        self.gain.k
    }

    fn adaptive_gain(&self) -> Option<&AdaptiveGain<N>> {
        Some(&self.gain)
    }

    fn hold_gain_growth(&mut self, joints: &[bool; N]) {
        self.gain.held = *joints;
    }

    fn advance(&mut self, h: f64, input: &ObserverInput<'_, N>) {
        let (qd, a_nom) = (input.qd, input.nominal_acceleration);
        let dt = h / self.p.substeps as f64;
        let lam = self.p.kappa1 + self.p.mu1;
        for _ in 0..self.p.substeps {
            for i in 0..N {
                let e = qd[i] - self.v[i];
                let s = sign(e);
                let k = self.gain.k[i];
                // mu1 [e]^1/2 of u_stw and kappa1 [e]^1/2 of (21) share the root.
                let dv = a_nom[i] + self.xi[i] + lam * self.half.signed(e) + self.p.kappa2 * self.pow2.signed(e);
                self.gain.euler_step(i, k * s, dt);
                self.v[i] += dt * dv;
                self.xi[i] += dt * k * s;
            }
        }
    }

    fn is_finite(&self) -> bool {
        self.v.iter().chain(self.xi.iter()).all(|x| x.is_finite()) && self.gain.is_finite()
    }
}
