//! Functions of time given as sums of sines and cosines: additive faults (59), disturbance (62).

use serde::{Deserialize, Serialize};

use crate::math::sin_cos_shifted;

/// `sin * sin(omega t) + cos * cos(omega t)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrigTerm {
    #[serde(default)]
    pub sin: f64,
    #[serde(default)]
    pub cos: f64,
    /// rad/s.
    pub omega: f64,
}

/// `offset + sum of terms`; terms are kept as printed, for the reader of a scenario.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrigSeries {
    #[serde(default)]
    pub offset: f64,
    #[serde(default)]
    pub terms: Vec<TrigTerm>,
}

impl TrigSeries {
    #[inline]
    pub fn eval(&self, t: f64) -> f64 {
        let mut v = self.offset;
        for term in &self.terms {
            let (s, c) = (term.omega * t).sin_cos();
            v += term.sin * s + term.cos * c;
        }
        v
    }

    /// `(sin, cos)` of omega t0 for each term, into `out` (one slot per term).
    pub fn anchor(&self, t0: f64, out: &mut [(f64, f64)]) {
        debug_assert_eq!(out.len(), self.terms.len());
        for (term, a) in self.terms.iter().zip(out) {
            *a = (term.omega * t0).sin_cos();
        }
    }

    /// [`TrigSeries::eval`] at t from the anchors at t0, by angle addition
    /// ([`sin_cos_shifted`]) where omega t lies close to omega t0; within a few ulp of `eval`.
    #[inline]
    pub fn eval_near(&self, t: f64, t0: f64, anchors: &[(f64, f64)]) -> f64 {
        debug_assert_eq!(anchors.len(), self.terms.len());
        let mut v = self.offset;
        for (term, &(s0, c0)) in self.terms.iter().zip(anchors) {
            let a = term.omega * t;
            let (s, c) = sin_cos_shifted(s0, c0, a - term.omega * t0).unwrap_or_else(|| a.sin_cos());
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
}

#[cfg(test)]
mod tests {
    use super::*;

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

    #[test]
    fn eval_near_an_anchor_is_eval() {
        let s = TrigSeries {
            offset: -0.5,
            terms: vec![TrigTerm { sin: 9.0, cos: 20.5, omega: 0.5 }, TrigTerm { sin: -3.0, cos: 1.0, omega: 40.0 }],
        };
        let mut anchors = [(0.0, 0.0); 2];
        for k in 0..400 {
            let t0 = k as f64 * 0.1;
            s.anchor(t0, &mut anchors);
            for j in 0..=20 {
                // The second term's step passes the angle-addition limit from j = 1: sin_cos.
                let t = t0 + j as f64 * 5e-5;
                let (near, direct) = (s.eval_near(t, t0, &anchors), s.eval(t));
                assert!((near - direct).abs() <= 4.0 * 33.0 * f64::EPSILON, "t {t}: {near} vs {direct}");
            }
        }
    }
}
