//! Functions of time given as sums of sines and cosines: additive faults (59), disturbance (62).

use serde::{Deserialize, Serialize};

/// `sin * sin(omega t) + cos * cos(omega t)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrigTerm {
    /// Amplitude of the sine, in the series' unit.
    #[serde(default)]
    pub sin: f64,
    /// Amplitude of the cosine, in the series' unit.
    #[serde(default)]
    pub cos: f64,
    /// rad/s.
    pub omega: f64,
}

/// `offset + sum of terms`; terms are kept as printed, for the reader of a scenario.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrigSeries {
    /// Constant term, in the series' unit: rad/s^2 for an additive fault, N m for tau_d.
    #[serde(default)]
    pub offset: f64,
    /// The sine and cosine terms.
    #[serde(default)]
    pub terms: Vec<TrigTerm>,
}

impl TrigSeries {
    /// The value at t, s.
    #[inline]
    pub fn eval(&self, t: f64) -> f64 {
        let mut v = self.offset;
        for term in &self.terms {
            let (s, c) = (term.omega * t).sin_cos();
            v += term.sin * s + term.cos * c;
        }
        v
    }

    /// Same function with terms of equal frequency merged, so it costs one `sin_cos` per
    /// distinct frequency (exact up to the rounding of the summed amplitudes).
    pub fn merged(&self) -> Self {
        let mut terms: Vec<TrigTerm> = Vec::new();
        for t in &self.terms {
            match terms.iter_mut().find(|u| u.omega == t.omega) {
                Some(u) => {
                    u.sin += t.sin;
                    u.cos += t.cos;
                }
                None => terms.push(*t),
            }
        }
        Self { offset: self.offset, terms }
    }

    /// The largest |value| over time: |offset| plus each distinct frequency's amplitude (the
    /// length of its summed sine and cosine). Attained when the frequencies are incommensurate,
    /// an upper bound otherwise.
    pub fn envelope(&self) -> f64 {
        self.offset.abs() + self.merged().terms.iter().map(|t| t.sin.hypot(t.cos)).sum::<f64>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_envelope_bounds_the_series_and_is_reached() {
        let s = TrigSeries { offset: -0.5, terms: vec![TrigTerm { sin: 9.0, cos: 0.0, omega: 0.5 }, TrigTerm { sin: 0.0, cos: 20.5, omega: 0.5 }, TrigTerm { sin: 1.0, cos: 1.0, omega: 2.0f64.sqrt() }] };
        let e = s.envelope();
        assert_eq!(e, 0.5 + 9.0f64.hypot(20.5) + 2.0f64.sqrt());
        let peak = (0..2_000_000).map(|k| s.eval(k as f64 * 1e-3).abs()).fold(0.0, f64::max);
        assert!(peak <= e && peak > 0.99 * e, "{peak} of {e}");
    }

    #[test]
    fn merged_series_is_the_same_function() {
        let s = TrigSeries {
            offset: 0.75,
            terms: vec![
                TrigTerm { sin: 9.0, cos: 0.0, omega: 0.5 },
                TrigTerm { sin: 0.0, cos: 8.5, omega: 0.5 },
                TrigTerm { sin: 0.0, cos: 12.0, omega: 0.5 },
                TrigTerm { sin: 1.0, cos: 0.0, omega: 2.0 },
            ],
        };
        let m = s.merged();
        assert_eq!(m.terms.len(), 2);
        for i in 0..100 {
            let t = i as f64 * 0.37;
            let direct = 0.75 + 9.0 * (0.5 * t).sin() + 8.5 * (0.5 * t).cos() + 12.0 * (0.5 * t).cos() + (2.0 * t).sin();
            assert!((s.eval(t) - direct).abs() < 1e-12);
            assert!((m.eval(t) - direct).abs() < 1e-12);
        }
    }
}
