//! Fault time profile (4), and the linear ramp and step the field's fault classes use
//! beside it.

use serde::{Deserialize, Serialize};

/// `gamma(t) = 0` before `onset`; after it `1 - exp(-rate (t - onset))` (4), or, with a
/// `ramp`, a linear rise to 1 over `ramp` s (a ramp of 0 is a step).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeProfile {
    /// T_f, s.
    pub onset: f64,
    /// r of (4), 1/s; large is abrupt, small is incipient (unused with a ramp).
    pub rate: f64,
    /// Rise time of a linear ramp, s (0: a step at the onset); None: the profile (4).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ramp: Option<f64>,
}

impl TimeProfile {
    /// The profile (4).
    pub fn exponential(onset: f64, rate: f64) -> Self {
        Self { onset, rate, ramp: None }
    }

    /// gamma_i(t) of (4) (or the ramp), in [0, 1].
    #[inline(always)]
    pub fn gamma(&self, t: f64) -> f64 {
        if t < self.onset {
            return 0.0;
        }
        if let Some(ramp) = self.ramp {
            return if ramp > 0.0 { ((t - self.onset) / ramp).min(1.0) } else { 1.0 };
        }
        let x = self.rate * (t - self.onset);
        // exp(-x) < 2^-54 for x > 37.5, so 1 - exp(-x) rounds to exactly 1.0: skip the exp.
        if x > SATURATED {
            1.0
        } else {
            1.0 - (-x).exp()
        }
    }
}

/// Beyond this exponent `1 - exp(-x)` is 1.0 in double precision.
const SATURATED: f64 = 38.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn saturation_shortcut_is_exact() {
        for k in 0..2000 {
            let x = SATURATED + k as f64 * 0.01;
            assert_eq!(1.0 - (-x).exp(), 1.0, "x = {x}");
        }
        let x = SATURATED - 1e-9;
        assert_eq!(1.0 - (-x).exp(), 1.0);
    }

    #[test]
    fn profile_is_zero_before_onset_and_tends_to_one() {
        let p = TimeProfile::exponential(10.0, 10.0);
        assert_eq!(p.gamma(9.999), 0.0);
        assert_eq!(p.gamma(10.0), 0.0);
        assert!((p.gamma(10.1) - (1.0 - (-1.0f64).exp())).abs() < 1e-12);
        assert!((p.gamma(20.0) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn a_ramp_rises_linearly_and_a_step_at_once() {
        let ramp = TimeProfile { onset: 10.0, rate: 0.0, ramp: Some(2.0) };
        assert_eq!((ramp.gamma(9.5), ramp.gamma(10.0), ramp.gamma(11.0), ramp.gamma(12.0), ramp.gamma(30.0)), (0.0, 0.0, 0.5, 1.0, 1.0));
        let step = TimeProfile { onset: 10.0, rate: 0.0, ramp: Some(0.0) };
        assert_eq!((step.gamma(9.999), step.gamma(10.0), step.gamma(10.001)), (0.0, 1.0, 1.0));
    }
}
