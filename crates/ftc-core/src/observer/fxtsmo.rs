//! Fixed-time sliding-mode observer (14) with the low-pass filter (20) on its injection.

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use super::{AdaptiveGain, AdaptiveGainParams, Observer, ObserverInput};
use crate::math::{sign, Power};

/// The FxTSMO's gains (section 5 and SPEC section 4). Its sliding gain rho of (14) is the
/// adaptive k(t) of (26), as in the paper's comparison.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FxtsmoParams {
    /// kappa1 of the `[e_o]^g1` term of (14), (rad/s^2) / (rad/s)^g1.
    pub kappa1: f64,
    /// kappa2 of the `[e_o]^g2` term of (14), (rad/s^2) / (rad/s)^g2.
    pub kappa2: f64,
    /// 0 < g1 < 1.
    pub g1: f64,
    /// g2 > 1.
    pub g2: f64,
    /// The small constant epsilon added to the sliding gain in (14), rad/s^2.
    pub eps: f64,
    /// Low-pass filter time constant phi of (20), s.
    pub phi_f: f64,
    /// Explicit Euler sub-steps per sample.
    pub substeps: usize,
    /// The adaptive gain (26) that stands for rho.
    pub adaptive: AdaptiveGainParams,
}

impl Default for FxtsmoParams {
    fn default() -> Self {
        Self { kappa1: 20.0, kappa2: 20.0, g1: 0.75, g2: 1.5, eps: 0.1, phi_f: 0.02, substeps: 10, adaptive: AdaptiveGainParams::default() }
    }
}

/// FxTSMO (14): `v' = M^-1 tau + f + (k + eps) sign(e_o) + kappa1 [e_o]^g1 + kappa2 [e_o]^g2`,
/// with Omega_hat = z_f, `phi z_f' + z_f = (k + eps) sign(e_o)` (20).
#[derive(Clone, Debug)]
pub struct FixedTimeSlidingModeObserver<const N: usize> {
    p: FxtsmoParams,
    pow1: Power,
    pow2: Power,
    v: SVector<f64, N>,
    z_f: SVector<f64, N>,
    gain: AdaptiveGain<N>,
}

impl<const N: usize> FixedTimeSlidingModeObserver<N> {
    /// The observer at rest; [`Observer::reset`] gives it v(0) = q'(0).
    pub fn new(p: FxtsmoParams) -> Self {
        Self {
            p,
            pow1: Power::new(p.g1),
            pow2: Power::new(p.g2),
            v: SVector::zeros(),
            z_f: SVector::zeros(),
            gain: AdaptiveGain::new(p.adaptive),
        }
    }
}

impl<const N: usize> Observer<N> for FixedTimeSlidingModeObserver<N> {
    fn fork(&self) -> Option<Box<dyn Observer<N>>> {
        Some(Box::new(self.clone()))
    }

    fn name(&self) -> &'static str {
        "fxtsmo"
    }

    fn reset(&mut self, qd0: &SVector<f64, N>) {
        self.v = *qd0;
        self.z_f = SVector::zeros();
        self.gain.reset();
    }

    fn estimate(&self) -> SVector<f64, N> {
        self.z_f
    }

    fn gain(&self) -> SVector<f64, N> {
        self.gain.k
    }

    fn hold_gain_growth(&mut self, joints: &[bool; N]) {
        self.gain.held = *joints;
    }

    fn advance(&mut self, h: f64, input: &ObserverInput<'_, N>) {
        let (qd, a_nom) = (input.qd, input.nominal_acceleration);
        let dt = h / self.p.substeps as f64;
        for _ in 0..self.p.substeps {
            for i in 0..N {
                let e = qd[i] - self.v[i];
                let injection = (self.gain.k[i] + self.p.eps) * sign(e);
                let dv = a_nom[i] + injection + self.p.kappa1 * self.pow1.signed(e) + self.p.kappa2 * self.pow2.signed(e);
                let dz = (injection - self.z_f[i]) / self.p.phi_f;
                self.gain.euler_step(i, injection, dt);
                self.v[i] += dt * dv;
                self.z_f[i] += dt * dz;
            }
        }
    }

    fn is_finite(&self) -> bool {
        self.v.iter().chain(self.z_f.iter()).all(|x| x.is_finite()) && self.gain.is_finite()
    }
}
