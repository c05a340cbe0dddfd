//! Joint friction of the form of (61), torque units, inside `M^-1`.

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

/// `F_i = viscous q'_i + position_amplitude sin(position_frequency q_j) + velocity_sine sin(q'_i)`
/// with `j = position_joint` (0-based); (61) couples joint 2 to q1 this way.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionTerm {
    pub viscous: f64,
    pub position_amplitude: f64,
    pub position_frequency: f64,
    pub position_joint: usize,
    pub velocity_sine: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Friction<const N: usize> {
    pub joints: [FrictionTerm; N],
}

impl<const N: usize> Friction<N> {
    #[inline]
    pub fn torque(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SVector<f64, N> {
        SVector::from_fn(|i, _| {
            let f = &self.joints[i];
            f.viscous * qd[i]
                + f.position_amplitude * (f.position_frequency * q[f.position_joint]).sin()
                + f.velocity_sine * qd[i].sin()
        })
    }
}

/// Joint friction the controllers' model does not know, MuJoCo's `damping` and `frictionloss`:
/// `F_i = damping_i q'_i + frictionloss_i tanh(q'_i / coulomb_velocity)`.
///
/// tanh rather than sign: a discontinuous right-hand side breaks RK4's order at every velocity
/// reversal and chatters at rest; below `coulomb_velocity` the dry friction acts as a steep
/// viscous one, as MuJoCo's soft frictionloss constraint also does (with its own regularisation,
/// so the two plants differ there).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointFriction<const N: usize> {
    pub damping: SVector<f64, N>,
    pub frictionloss: SVector<f64, N>,
    pub coulomb_velocity: f64,
}

impl<const N: usize> JointFriction<N> {
    #[inline]
    pub fn torque(&self, qd: &SVector<f64, N>) -> SVector<f64, N> {
        SVector::from_fn(|i, _| self.damping[i] * qd[i] + self.frictionloss[i] * (qd[i] / self.coulomb_velocity).tanh())
    }
}
