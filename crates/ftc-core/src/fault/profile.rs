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
    #[inline(always)]
    pub fn gamma(&self, t: f64) -> f64 {
        if t < self.onset {
            0.0
        } else {
            1.0 - (-self.rate * (t - self.onset)).exp()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profile_is_zero_before_onset_and_tends_to_one() {
        let p = TimeProfile { onset: 10.0, rate: 10.0 };
        assert_eq!(p.gamma(9.999), 0.0);
        assert_eq!(p.gamma(10.0), 0.0);
        assert!((p.gamma(10.1) - (1.0 - (-1.0f64).exp())).abs() < 1e-15);
        assert!((p.gamma(20.0) - 1.0).abs() < 1e-15);
    }
}
