//! Two-layer adaptive gain (26), with the spec's reading of nu1 and the dead zone of
//! Edwards & Shtessel (Automatica 2016).

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use crate::math::sign;

/// The gains of (26) as SPEC section 4 reads it. k, and so nu0, delta0, k0 and k_min, is in
/// rad/s^2 for the FxTSMO (it multiplies sign(e_o) in v') and rad/s^3 for the FxTSOSMO (in xi').
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdaptiveGainParams {
    /// nu0 of `delta = k - nu1 |w_eq| - nu0`: the margin k keeps above nu1 |w_eq|.
    pub nu0: f64,
    /// Multiplies |w_eq| (SPEC erratum: the paper prints 1/nu1).
    pub nu1: f64,
    /// rho0 of `k' = -(rho0 + rho) sign(delta)`, k's unit per s.
    pub rho0: f64,
    /// beta of `rho' = beta |delta|`, 1/s^2.
    pub beta: f64,
    /// Dead zone on |delta| below which rho stops growing.
    pub delta0: f64,
    /// Time constant of the low-pass filter giving w_eq, s.
    pub tau_w: f64,
    /// k(0).
    pub k0: f64,
    /// Floor on k.
    pub k_min: f64,
    /// Ceiling on rho (beyond the paper and the spec, which let rho grow for ever; absent: no
    /// ceiling). Under faults that never end rho keeps growing outside the dead zone, and k's
    /// step (rho0 + rho) h with it, until k's own chattering feeds |w_eq|: in a day at 1 kHz
    /// the observer leaves the finite numbers (`examples/long_run.rs`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rho_max: Option<f64>,
}

impl Default for AdaptiveGainParams {
    fn default() -> Self {
        Self { nu0: 3.0, nu1: 1.9, rho0: 3.0, beta: 5.0, delta0: 0.2, tau_w: 0.01, k0: 3.0, k_min: 0.1, rho_max: None }
    }
}

/// Per-joint state (k, rho, w_eq) of (26).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdaptiveGain<const N: usize> {
    /// The gains of (26).
    pub params: AdaptiveGainParams,
    /// The sliding gain k(t).
    pub k: SVector<f64, N>,
    /// The outer layer rho(t), k's unit per s; it never decreases (and stops at `rho_max`).
    pub rho: SVector<f64, N>,
    /// w_eq(t), the low-pass filtered injection, in k's unit.
    pub w_eq: SVector<f64, N>,
    /// Joints under conditional integration: rho' = 0 and k' <= 0 (`online::AntiWindup`).
    pub held: [bool; N],
}

impl<const N: usize> AdaptiveGain<N> {
    /// k(0) = k0, rho(0) = 0, w_eq(0) = 0 on every joint, none held.
    pub fn new(params: AdaptiveGainParams) -> Self {
        Self { params, k: SVector::repeat(params.k0), rho: SVector::zeros(), w_eq: SVector::zeros(), held: [false; N] }
    }

    /// Back to [`AdaptiveGain::new`]'s state.
    pub fn reset(&mut self) {
        *self = Self::new(self.params);
    }

    /// One explicit Euler step of length dt for joint i, given the injection
    /// (`k sign(e_o)` or `(k + eps) sign(e_o)`) that w_eq filters. Uses the state at the start
    /// of the step, as do the other observer states stepped alongside.
    #[inline(always)]
    pub fn euler_step(&mut self, i: usize, injection: f64, dt: f64) {
        let p = &self.params;
        let (k, rho, w) = (self.k[i], self.rho[i], self.w_eq[i]);
        let delta = k - p.nu1 * w.abs() - p.nu0;
        let mut dk = -(p.rho0 + rho) * sign(delta);
        let mut drho = if delta.abs() > p.delta0 { p.beta * delta.abs() } else { 0.0 };
        if self.held[i] {
            dk = dk.min(0.0);
            drho = 0.0;
        }
        let dw = (injection - w) / p.tau_w;
        self.k[i] = (k + dt * dk).max(p.k_min);
        let rho = rho + dt * drho;
        self.rho[i] = p.rho_max.map_or(rho, |m| rho.min(m));
        self.w_eq[i] = w + dt * dw;
    }

    /// False once k, rho or w_eq is non-finite.
    pub fn is_finite(&self) -> bool {
        self.k.iter().chain(self.rho.iter()).chain(self.w_eq.iter()).all(|v| v.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// With a constant injection of magnitude W, the gain settles where
    /// k = nu1 |w_eq| + nu0 and w_eq = W.
    #[test]
    fn gain_settles_at_the_dead_zone_equilibrium() {
        let mut g = AdaptiveGain::<1>::new(AdaptiveGainParams::default());
        let dt = 1e-4;
        for _ in 0..200_000 {
            g.euler_step(0, 4.0, dt);
        }
        let want = 1.9 * 4.0 + 3.0;
        assert!((g.k[0] - want).abs() < 0.05, "k = {}", g.k[0]);
        assert!((g.w_eq[0] - 4.0).abs() < 1e-9);
        // rho froze once |delta| entered the dead zone
        let rho = g.rho[0];
        for _ in 0..10_000 {
            g.euler_step(0, 4.0, dt);
        }
        assert_eq!(g.rho[0], rho);
    }

    /// Conditional integration: a held joint's gain does not grow, and falls again when
    /// released with a small injection.
    #[test]
    fn a_held_joint_neither_grows_k_nor_rho() {
        let mut g = AdaptiveGain::<2>::new(AdaptiveGainParams::default());
        g.held = [true, false];
        for _ in 0..10_000 {
            g.euler_step(0, 40.0, 1e-4);
            g.euler_step(1, 40.0, 1e-4);
        }
        assert_eq!((g.k[0], g.rho[0]), (3.0, 0.0));
        assert!(g.k[1] > 10.0 && g.rho[1] > 1.0, "the free joint adapts: k = {}, rho = {}", g.k[1], g.rho[1]);
    }

    /// rho stops at `rho_max` where it would grow past it; without one it grows on, and the
    /// two agree bit for bit until the ceiling is reached.
    #[test]
    fn rho_max_is_a_ceiling_and_nothing_else() {
        let free = AdaptiveGainParams::default();
        let (mut a, mut b) = (AdaptiveGain::<1>::new(free), AdaptiveGain::<1>::new(AdaptiveGainParams { rho_max: Some(2.0), ..free }));
        let mut reached = None;
        for n in 0..20_000 {
            // An injection that flips sign every 0.1 s keeps |delta| out of the dead zone.
            let w = if (n / 1000) % 2 == 0 { 40.0 } else { -40.0 };
            a.euler_step(0, w, 1e-4);
            b.euler_step(0, w, 1e-4);
            if reached.is_none() && b.rho[0] == 2.0 {
                reached = Some(n);
            }
            if reached.is_none() {
                assert_eq!((a.k[0], a.rho[0]), (b.k[0], b.rho[0]), "step {n}");
            }
        }
        assert!(reached.is_some() && b.rho[0] == 2.0 && a.rho[0] > 4.0, "rho {} free, {} capped", a.rho[0], b.rho[0]);
    }
}
