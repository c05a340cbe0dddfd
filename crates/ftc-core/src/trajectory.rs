//! Desired joint trajectories, e.g. the paper's (60).

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use crate::control::Reference;

/// q_d(t) with its first two derivatives.
pub trait Trajectory<const N: usize>: Send + Sync {
    fn at(&self, t: f64) -> Reference<N>;
}

/// One joint of a harmonic trajectory:
/// `q_d = cos_amp cos(omega t + phase) + sin_amp sin(omega t + phase) + offset`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HarmonicJoint {
    #[serde(default)]
    pub cos_amp: f64,
    #[serde(default)]
    pub sin_amp: f64,
    #[serde(default)]
    pub phase: f64,
    #[serde(default)]
    pub offset: f64,
}

/// All joints share the frequency omega (rad/s), as in (60).
#[derive(Clone, Debug, PartialEq)]
pub struct HarmonicTrajectory<const N: usize> {
    pub omega: f64,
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

#[cfg(test)]
mod tests {
    use super::*;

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
