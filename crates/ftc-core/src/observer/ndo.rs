//! The nonlinear disturbance observer of Chen, Ballance, Gawthrop and O'Reilly ("A nonlinear
//! disturbance observer for robotic manipulators", IEEE TIE 47(4), 2000), written for the
//! lumped term Omega of (1) in the paper's units: the arm obeys
//! `q'' = a + Omega`, a = M^-1 (tau - C q' - G) the nominal acceleration, and with the
//! auxiliary variable z and p(q') = L q' (their design function, here linear with a constant
//! diagonal gain L, which makes their L(q, q') = dp/dq' constant):
//!
//!   Omega_hat = z + L q',   z' = -L z - L (L q' + a),
//!
//! so that `Omega_hat' = L (Omega - Omega_hat)`: a first-order filter of Omega that needs no
//! q''. Sampled with the loop's zero-order hold, `Omega_hat_k = z_k + L q'_k`,
//! `z_(k+1) = z_k - h L (Omega_hat_k + a_k)`: for a constant Omega on an arm whose a and Omega
//! stay constant over each sample, `Omega_hat_k = Omega (1 - (1 - L h)^k)` exactly.
//! z starts at `-L q'(0)`, so Omega_hat(0) = 0.

use nalgebra::SVector;

use super::{MomentumParams, Observer, ObserverInput};

/// The observer's one gain L, 1/s, the estimate's bandwidth, in the momentum observer's table
/// shape: 50 1/s as its K_O by default, so the two classical detectors are compared at a like
/// speed.
pub type NdoParams = MomentumParams;

/// The nonlinear disturbance observer and its auxiliary variable z.
#[derive(Clone, Debug)]
pub struct NonlinearDisturbanceObserver<const N: usize> {
    p: NdoParams,
    /// z, rad/s^2.
    z: SVector<f64, N>,
    /// Omega_hat at the last sample, rad/s^2.
    omega: SVector<f64, N>,
}

impl<const N: usize> NonlinearDisturbanceObserver<N> {
    /// The observer at Omega_hat = 0 for q' = 0 (reset it with the first measured q').
    pub fn new(p: NdoParams) -> Self {
        Self { p, z: SVector::zeros(), omega: SVector::zeros() }
    }
}

impl<const N: usize> Observer<N> for NonlinearDisturbanceObserver<N> {
    fn fork(&self) -> Option<Box<dyn Observer<N>>> {
        Some(Box::new(self.clone()))
    }

    fn name(&self) -> &'static str {
        "ndo"
    }

    fn reset(&mut self, qd0: &SVector<f64, N>) {
        self.z = -self.p.gain * qd0;
        self.omega = SVector::zeros();
    }

    fn estimate(&self) -> SVector<f64, N> {
        self.omega
    }

    /// L on every joint, 1/s (the observer has no adaptive gain).
    fn gain(&self) -> SVector<f64, N> {
        SVector::repeat(self.p.gain)
    }

    fn hold_gain_growth(&mut self, _joints: &[bool; N]) {}

    /// L: the residual is a first-order filter of Omega.
    fn residual_bandwidth(&self) -> Option<f64> {
        Some(self.p.gain)
    }

    fn advance(&mut self, h: f64, input: &ObserverInput<'_, N>) {
        let l = self.p.gain;
        self.omega = self.z + l * input.qd;
        self.z -= h * l * (self.omega + input.nominal_acceleration);
    }

    fn is_finite(&self) -> bool {
        self.z.iter().chain(self.omega.iter()).all(|x| x.is_finite())
    }
}
