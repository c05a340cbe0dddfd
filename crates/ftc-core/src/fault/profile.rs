//! Fault time profile (4).

use serde::{Deserialize, Serialize};

/// `gamma(t) = 0` before `onset`, else `1 - exp(-rate (t - onset))` (4).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeProfile {
    /// T_f, s.
    pub onset: f64,
    /// r, 1/s; large is abrupt, small is incipient.
    pub rate: f64,
}

impl TimeProfile {
    /// gamma_i(t) of (4), in [0, 1].
    #[inline(always)]
    pub fn gamma(&self, t: f64) -> f64 {
        if t < self.onset {
            return 0.0;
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
        let p = TimeProfile { onset: 10.0, rate: 10.0 };
        assert_eq!(p.gamma(9.999), 0.0);
        assert_eq!(p.gamma(10.0), 0.0);
        assert!((p.gamma(10.1) - (1.0 - (-1.0f64).exp())).abs() < 1e-12);
        assert!((p.gamma(20.0) - 1.0).abs() < 1e-15);
    }
}
