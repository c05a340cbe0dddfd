//! Input constraints of the online block (the paper's section 6 leaves them out): per-joint
//! torque magnitude and rate limits, which torque the diagnosis is fed, and how the adaptive
//! gain (26) avoids winding up while a joint is held on a limit.
//!
//! The control laws (CTC, NFTSMC, GFxTSMC) are static maps of the sample, with no integral
//! state, so the only integrator that can wind up is the outer layer rho of (26) (and k, which
//! it drives); the observer's xi is the estimate itself and must keep integrating.

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

/// Which torque the observers and the identification are given (`online.observer_torque`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ObserverTorque {
    /// The torque after the magnitude and rate limits: what the plant receives, so that
    /// Omega_hat estimates the lumped term and not the limits' cut.
    #[default]
    Applied,
    /// The law's output before the limits (the naive variant, for comparison): under
    /// saturation the observers see `M^-1 (tau_applied - tau_commanded)` as part of Omega.
    Commanded,
}

/// How the adaptive gain (26) behaves on a joint whose torque is on a limit
/// (`online.anti_windup`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AntiWindup {
    /// Conditional integration: while a joint's applied torque differs from the commanded one,
    /// its rho stops growing and its k may fall but not rise. Why: rho never decreases, so any
    /// mismatch that lasts through a saturation (the cut itself under `commanded`, the
    /// large tracking transient it causes) would ratchet the gain up for the rest of the run,
    /// and an oversized k is chatter in xi and false alarms after the joint leaves the limit.
    /// xi still integrates with the frozen k, so the estimate keeps moving. Freezing rho alone
    /// is not enough: k then still climbs at rate rho0 + rho (fed the commanded torque, 25 %
    /// limits, fault-free: k reached 1.6e5 and the run diverged). The cost, with the applied
    /// torque, is slower adaptation to a fault that acts while saturated (README, "Input and
    /// output constraints").
    #[default]
    Conditional,
    /// (26) unchanged, saturated or not.
    None,
}

/// Per-joint limits between the control law and the plant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct InputLimits<const N: usize> {
    /// |tau_i| <= torque_i, N m.
    pub torque: Option<SVector<f64, N>>,
    /// |tau_k - tau_(k-1)| <= rate_i h, N m/s.
    pub rate: Option<SVector<f64, N>>,
}

impl<const N: usize> InputLimits<N> {
    /// The applied torque for a commanded one, given the previous sample's applied torque
    /// (zero after a reset: the drive starts from rest), and per joint whether a limit cut it.
    /// The rate limit comes second: from a previous torque inside the magnitude limits it
    /// cannot leave them.
    #[inline]
    pub fn apply(&self, commanded: &SVector<f64, N>, previous: &SVector<f64, N>, h: f64) -> (SVector<f64, N>, [bool; N]) {
        let mut tau = *commanded;
        if let Some(lim) = &self.torque {
            tau = tau.zip_map(lim, |v, l| v.clamp(-l, l));
        }
        if let Some(rate) = &self.rate {
            for i in 0..N {
                let step = rate[i] * h;
                tau[i] = tau[i].clamp(previous[i] - step, previous[i] + step);
            }
        }
        (tau, std::array::from_fn(|i| tau[i] != commanded[i]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn magnitude_then_rate_and_the_saturated_joints() {
        let l = InputLimits { torque: Some(Vector2::new(10.0, 100.0)), rate: Some(Vector2::new(1e3, 1e3)) };
        let (tau, sat) = l.apply(&Vector2::new(50.0, 0.5), &Vector2::new(9.5, 0.0), 1e-3);
        assert_eq!(tau, Vector2::new(10.0, 0.5));
        assert_eq!(sat, [true, false]);
        let (tau, sat) = l.apply(&Vector2::new(-50.0, 3.0), &Vector2::new(10.0, 0.0), 1e-3);
        assert_eq!(tau, Vector2::new(9.0, 1.0));
        assert_eq!(sat, [true, true]);
        assert_eq!(InputLimits::<2>::default().apply(&Vector2::new(1e9, -1e9), &Vector2::zeros(), 1e-3), (Vector2::new(1e9, -1e9), [false; 2]));
    }
}
