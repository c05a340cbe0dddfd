//! Desired joint trajectories, e.g. the paper's (60).

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use crate::control::Reference;

/// q_d(t) with its first two derivatives.
pub trait Trajectory<const N: usize>: Send + Sync {
    /// q_d (rad), q_d' (rad/s) and q_d'' (rad/s^2) at time t, s.
    fn at(&self, t: f64) -> Reference<N>;
}

/// One joint of a harmonic trajectory:
/// `q_d = cos_amp cos(omega t + phase) + sin_amp sin(omega t + phase) + offset`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HarmonicJoint {
    /// Amplitude of the cosine, rad.
    #[serde(default)]
    pub cos_amp: f64,
    /// Amplitude of the sine, rad.
    #[serde(default)]
    pub sin_amp: f64,
    /// Phase added to omega t, rad (pi/2 on joints 2 and 3 of (60)).
    #[serde(default)]
    pub phase: f64,
    /// Constant offset, rad (-1 on joints 1 and 3 of (60)).
    #[serde(default)]
    pub offset: f64,
}

/// All joints share the frequency omega (rad/s), as in (60).
#[derive(Clone, Debug, PartialEq)]
pub struct HarmonicTrajectory<const N: usize> {
    /// The common frequency, rad/s (pi/5 for (60), SPEC section 2).
    pub omega: f64,
    /// One harmonic per joint.
    pub joints: [HarmonicJoint; N],
}

impl<const N: usize> Trajectory<N> for HarmonicTrajectory<N> {
    #[inline]
    fn at(&self, t: f64) -> Reference<N> {
        let w = self.omega;
        let mut r = Reference { q: SVector::zeros(), qd: SVector::zeros(), qdd: SVector::zeros() };
        for (i, j) in self.joints.iter().enumerate() {
            let (s, c) = (w * t + j.phase).sin_cos();
            let base = j.cos_amp * c + j.sin_amp * s;
            r.q[i] = base + j.offset;
            r.qd[i] = w * (j.sin_amp * c - j.cos_amp * s);
            r.qdd[i] = -w * w * base;
        }
        r
    }
}

/// One sine of a [`SineSumTrajectory`] joint: `amplitude sin(omega t + phase)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SineTerm {
    /// rad.
    pub amplitude: f64,
    /// rad/s.
    pub omega: f64,
    /// rad.
    #[serde(default)]
    pub phase: f64,
}

/// One joint of a sum-of-sines trajectory: `offset + sum of terms`.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SineSumJoint {
    /// rad.
    #[serde(default)]
    pub offset: f64,
    /// The sines added to the offset.
    #[serde(default)]
    pub terms: Vec<SineTerm>,
}

/// Per joint `offset + sum_k a_k sin(w_k t + p_k)`, rich in frequencies for excitation.
#[derive(Clone, Debug, PartialEq)]
pub struct SineSumTrajectory<const N: usize> {
    /// One sum per joint.
    pub joints: [SineSumJoint; N],
}

impl<const N: usize> Trajectory<N> for SineSumTrajectory<N> {
    fn at(&self, t: f64) -> Reference<N> {
        let mut r = Reference { q: SVector::zeros(), qd: SVector::zeros(), qdd: SVector::zeros() };
        for (i, j) in self.joints.iter().enumerate() {
            r.q[i] = j.offset;
            for term in &j.terms {
                let (s, c) = (term.omega * t + term.phase).sin_cos();
                r.q[i] += term.amplitude * s;
                r.qd[i] += term.amplitude * term.omega * c;
                r.qdd[i] -= term.amplitude * term.omega * term.omega * s;
            }
        }
        r
    }
}

/// Rest-to-rest point-to-point motion: holds `start` until `t0`, moves along the quintic
/// `10 u^3 - 15 u^4 + 6 u^5` (zero velocity and acceleration at both ends) for `duration`,
/// then holds `goal`.
#[derive(Clone, Debug, PartialEq)]
pub struct QuinticTrajectory<const N: usize> {
    /// Position held until `t0`, rad.
    pub start: SVector<f64, N>,
    /// Position held from `t0 + duration` on, rad.
    pub goal: SVector<f64, N>,
    /// Start of the motion, s.
    pub t0: f64,
    /// Length of the motion, s (> 0).
    pub duration: f64,
}

impl<const N: usize> Trajectory<N> for QuinticTrajectory<N> {
    fn at(&self, t: f64) -> Reference<N> {
        let u = ((t - self.t0) / self.duration).clamp(0.0, 1.0);
        let moving = t > self.t0 && t < self.t0 + self.duration;
        let (p, dp, ddp) = if moving {
            (u * u * u * (10.0 + u * (-15.0 + 6.0 * u)), 30.0 * u * u * (1.0 - u) * (1.0 - u), 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u))
        } else {
            (u * u * u * (10.0 + u * (-15.0 + 6.0 * u)), 0.0, 0.0)
        };
        let span = self.goal - self.start;
        Reference { q: self.start + span * p, qd: span * (dp / self.duration), qdd: span * (ddp / (self.duration * self.duration)) }
    }
}

/// The trajectory kinds a scenario can name, dispatched once per sample.
#[derive(Clone, Debug, PartialEq)]
pub enum AnyTrajectory<const N: usize> {
    /// Scenario kind `harmonic`, e.g. (60).
    Harmonic(HarmonicTrajectory<N>),
    /// Scenario kind `sines`.
    SineSum(SineSumTrajectory<N>),
    /// Scenario kind `quintic`.
    Quintic(QuinticTrajectory<N>),
}

impl<const N: usize> Trajectory<N> for AnyTrajectory<N> {
    #[inline]
    fn at(&self, t: f64) -> Reference<N> {
        match self {
            Self::Harmonic(h) => h.at(t),
            Self::SineSum(s) => s.at(t),
            Self::Quintic(q) => q.at(t),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_fd<const N: usize>(tr: &dyn Trajectory<N>, times: impl Iterator<Item = f64>) {
        let h = 1e-5;
        for t in times {
            let (a, b, c) = (tr.at(t - h), tr.at(t), tr.at(t + h));
            for i in 0..N {
                assert!(((c.q[i] - a.q[i]) / (2.0 * h) - b.qd[i]).abs() < 1e-7, "t {t}");
                assert!(((c.qd[i] - a.qd[i]) / (2.0 * h) - b.qdd[i]).abs() < 1e-6, "t {t}");
            }
        }
    }

    #[test]
    fn sine_sum_and_quintic_derivatives_match_finite_differences() {
        let s = SineSumTrajectory::<2> {
            joints: [
                SineSumJoint { offset: 0.2, terms: vec![SineTerm { amplitude: 0.5, omega: 1.3, phase: 0.1 }, SineTerm { amplitude: 0.1, omega: 4.0, phase: 0.0 }] },
                SineSumJoint::default(),
            ],
        };
        check_fd(&s, (0..50).map(|k| 0.21 * k as f64));
        let q = QuinticTrajectory::<2> { start: SVector::from([0.0, 1.0]), goal: SVector::from([1.0, -1.0]), t0: 1.0, duration: 2.0 };
        check_fd(&q, (0..60).map(|k| 0.05 * k as f64 + 0.013));
        let end = q.at(5.0);
        assert_eq!(end.q, q.goal);
        assert_eq!(end.qd, SVector::<f64, 2>::zeros());
        assert_eq!(q.at(0.0).q, q.start);
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let tr = HarmonicTrajectory::<2> {
            omega: 0.7,
            joints: [
                HarmonicJoint { cos_amp: 1.0, sin_amp: 0.0, phase: 0.0, offset: -1.0 },
                HarmonicJoint { cos_amp: 0.3, sin_amp: -2.0, phase: 0.4, offset: 0.5 },
            ],
        };
        let h = 1e-5;
        for k in 0..20 {
            let t = 0.37 * k as f64;
            let (a, b, c) = (tr.at(t - h), tr.at(t), tr.at(t + h));
            for i in 0..2 {
                assert!(((c.q[i] - a.q[i]) / (2.0 * h) - b.qd[i]).abs() < 1e-8);
                assert!(((c.qd[i] - a.qd[i]) / (2.0 * h) - b.qdd[i]).abs() < 1e-8);
            }
        }
    }
}
