//! Super-twisting sliding-mode control (Levant, Int. J. Control 58(6), 1993; gains and their
//! Lyapunov proof: Moreno and Osorio, IEEE TAC 57(4), 2012) on the linear surface
//! `s = e' + Lambda e`: `v = -k1 |s|^(1/2) sign(s) + z`, `z' = -k2 sign(s)`,
//! `tau = M (q_d'' - Lambda e' - Omega_c + v) + C q' + G`, e = q - q_d as in the CTC.
//! With the exact model s' = v + d: s and s' reach zero in finite time when |d'| <= L and
//! k2 > L, k1^2 >= 4 L (k2 + L) / (k2 - L) (Levant 1993's sufficient condition).
//! z is integrated by the law itself, forward Euler from the previous sample's sign(s) over
//! the interval since it (h on a regular clock).

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use super::{linear_surface_torque, Controller, Reference};
use crate::math::sign;
use crate::robot::DynamicsTerms;
use crate::state::JointState;

/// The super-twisting SMC's gains. Defaults: Lambda = 10 1/s as the boundary-layer SMC
/// (the CTC's Kd); k1 = 1.5 L^(1/2) and k2 = 1.1 L, Levant's usual tuning, for an assumed
/// L = 100 rad/s^3 (a choice: no bound on the rate of `paper-fault`'s lumped term is derived;
/// these gains satisfy Levant's sufficient condition only up to L = 30 rad/s^3).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SuperTwistingParams {
    /// Lambda of `s = e' + Lambda e`, 1/s.
    pub lam: f64,
    /// k1 of `-k1 |s|^(1/2) sign(s)`, (rad/s^2) / (rad/s)^(1/2).
    pub k1: f64,
    /// k2 of `z' = -k2 sign(s)`, rad/s^3.
    pub k2: f64,
}

impl Default for SuperTwistingParams {
    fn default() -> Self {
        Self { lam: 10.0, k1: 15.0, k2: 110.0 }
    }
}

/// The super-twisting SMC with its integral term z per joint; it subtracts a driving
/// observer's compensation.
#[derive(Clone, Debug)]
pub struct SuperTwistingSmc<const N: usize> {
    p: SuperTwistingParams,
    dt: f64,
    z: SVector<f64, N>,
    /// z' = -k2 sign(s) at the previous sample, rad/s^3 (zero before the first).
    rate: SVector<f64, N>,
}

impl<const N: usize> SuperTwistingSmc<N> {
    /// The law at z = 0, integrating z over the sample period `h`, s, until told otherwise.
    pub fn new(p: SuperTwistingParams, h: f64) -> Self {
        Self { p, dt: h, z: SVector::zeros(), rate: SVector::zeros() }
    }

    /// The integral term z, rad/s^2, the last sample used.
    pub fn integral(&self) -> &SVector<f64, N> {
        &self.z
    }
}

impl<const N: usize> Controller<N> for SuperTwistingSmc<N> {
    fn fork(&self) -> Option<Box<dyn Controller<N>>> {
        Some(Box::new(self.clone()))
    }

    fn name(&self) -> &'static str {
        "stsmc"
    }

    fn uses_compensation(&self) -> bool {
        true
    }

    fn reset(&mut self) {
        self.z = SVector::zeros();
        self.rate = SVector::zeros();
    }

    fn set_interval(&mut self, dt: f64) {
        self.dt = dt;
    }

    fn torque(&mut self, x: &JointState<N>, r: &Reference<N>, d: &DynamicsTerms<N>, comp: &SVector<f64, N>) -> SVector<f64, N> {
        let (p, dt, z, rate) = (self.p, self.dt, &mut self.z, &mut self.rate);
        linear_surface_torque(x, r, d, comp, p.lam, |i, s| {
            z[i] += dt * rate[i];
            rate[i] = -p.k2 * sign(s);
            -p.k1 * s.abs().sqrt() * sign(s) + z[i]
        })
    }
}
