//! The generalized-momentum observer (De Luca and Mattone, ICRA 2003; Haddadin, De Luca and
//! Albu-Schaeffer, IEEE T-RO 2017): the fault detector used on real arms, beside the paper's
//! sliding-mode observers. It needs neither q'' nor M^-1 in its own law: with p = M(q) q', the
//! arm obeys p' = tau + C(q, q')^T q' - G(q) + tau_ext, so the residual
//!
//!   r = K_O (p(t) - p(0) - integral of (tau + C^T q' - G + r))
//!
//! follows tau_ext through a first-order filter, r' = K_O (tau_ext - r), r(0) = 0. Sampled with
//! the loop's zero-order hold it is `r_k = K_O (p_k - p_hat_k)`,
//! `p_hat_(k+1) = p_hat_k + h (tau_k + beta_k + r_k)` with beta = C^T q' - G, so for a constant
//! tau_ext on an arm whose beta stays constant over each sample, `r_k = tau_ext (1 - (1 -
//! K_O h)^k)`, the exact sampling of `1 - exp(-K_O t)` to first order in K_O h.
//!
//! In the loop it is an observer like the others: its residual r (N m) is what a threshold
//! on torque tests (the campaigns' grids), and its estimate is `M^-1 r` (rad/s^2), the lumped
//! term Omega of (1) in the paper's units, so the same detector thresholds, identification and
//! compensation apply.

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

use super::{Observer, ObserverInput};

/// The observer's one gain.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MomentumParams {
    /// K_O, 1/s: the residual's bandwidth. 50 1/s gives a 20 ms time constant, that of the
    /// FxTSMO's low-pass filter phi_f, so the detectors are compared at a like speed.
    pub gain: f64,
}

impl Default for MomentumParams {
    fn default() -> Self {
        Self { gain: 50.0 }
    }
}

/// The generalized-momentum observer and its residual r.
#[derive(Clone, Debug)]
pub struct GeneralizedMomentumObserver<const N: usize> {
    p: MomentumParams,
    /// The observed momentum p_hat, N m s.
    p_hat: SVector<f64, N>,
    /// The residual r, N m.
    r: SVector<f64, N>,
    /// M^-1 r at the last sample, rad/s^2.
    omega: SVector<f64, N>,
    /// p_hat starts from the first measured momentum after a reset.
    started: bool,
}

impl<const N: usize> GeneralizedMomentumObserver<N> {
    /// The observer before its first sample.
    pub fn new(p: MomentumParams) -> Self {
        Self { p, p_hat: SVector::zeros(), r: SVector::zeros(), omega: SVector::zeros(), started: false }
    }
}

impl<const N: usize> Observer<N> for GeneralizedMomentumObserver<N> {
    fn fork(&self) -> Option<Box<dyn Observer<N>>> {
        Some(Box::new(self.clone()))
    }

    fn name(&self) -> &'static str {
        "momentum"
    }

    /// r(0) = 0; p_hat(0) is the momentum at the first sample (the velocity alone does not
    /// give it).
    fn reset(&mut self, _qd0: &SVector<f64, N>) {
        self.p_hat = SVector::zeros();
        self.r = SVector::zeros();
        self.omega = SVector::zeros();
        self.started = false;
    }

    fn estimate(&self) -> SVector<f64, N> {
        self.omega
    }

    /// K_O on every joint, 1/s (the observer has no adaptive gain).
    fn gain(&self) -> SVector<f64, N> {
        SVector::repeat(self.p.gain)
    }

    fn hold_gain_growth(&mut self, _joints: &[bool; N]) {}

    /// K_O: the residual is a first-order filter of tau_ext.
    fn residual_bandwidth(&self) -> Option<f64> {
        Some(self.p.gain)
    }

    fn advance(&mut self, h: f64, input: &ObserverInput<'_, N>) {
        let p = input.dynamics.m * input.qd;
        if !self.started {
            self.p_hat = p;
            self.started = true;
        }
        self.r = self.p.gain * (p - self.p_hat);
        self.omega = input.dynamics.solve_mass(&self.r).unwrap_or(SVector::repeat(f64::NAN));
        // Without its drift term the observer cannot run; a loop that built it computes it.
        let beta = input.momentum_drift.copied().unwrap_or(SVector::repeat(f64::NAN));
        self.p_hat += h * (input.tau + beta + self.r);
    }

    fn residual(&self) -> SVector<f64, N> {
        self.r
    }

    /// r, not M M^-1 r: a torque threshold then gives a campaign grid's alarms on r bit for bit.
    fn fault_torque(&self, _m: &SMatrix<f64, N, N>) -> SVector<f64, N> {
        self.r
    }

    fn residual_unit(&self) -> &'static str {
        "N m"
    }

    fn needs_momentum_drift(&self) -> bool {
        true
    }

    fn is_finite(&self) -> bool {
        self.p_hat.iter().chain(self.r.iter()).chain(self.omega.iter()).all(|x| x.is_finite())
    }
}
