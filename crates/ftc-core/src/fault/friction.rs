//! Joint friction of the form of (61), torque units, inside `M^-1`.

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

/// `F_i = viscous q'_i + position_amplitude sin(position_frequency q_j) + velocity_sine sin(q'_i)`
/// with `j = position_joint` (1-based in a scenario, 0-based in [`Friction`]); (61) couples
/// joint 2 to q1 this way.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionTerm {
    /// Coefficient of q'_i, N m s/rad (negative for joint 3 of (61), as printed).
    pub viscous: f64,
    /// Amplitude of the position sine, N m.
    pub position_amplitude: f64,
    /// Multiplies q_j inside the position sine, 1/rad.
    pub position_frequency: f64,
    /// j, the joint whose position the sine reads.
    pub position_joint: usize,
    /// Amplitude of sin(q'_i), N m.
    pub velocity_sine: f64,
}

/// F(q, q') of (61): one [`FrictionTerm`] per joint, position joints 0-based.
#[derive(Clone, Debug, PartialEq)]
pub struct Friction<const N: usize> {
    /// Joint i's term.
    pub joints: [FrictionTerm; N],
}

impl<const N: usize> Friction<N> {
    /// F(q, q'), N m.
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
    /// Viscous coefficient per joint, N m s/rad.
    pub damping: SVector<f64, N>,
    /// Dry (Coulomb) friction level per joint, N m.
    pub frictionloss: SVector<f64, N>,
    /// Velocity scale of the tanh, rad/s (> 0).
    pub coulomb_velocity: f64,
}

impl<const N: usize> JointFriction<N> {
    /// F(q'), N m.
    #[inline]
    pub fn torque(&self, qd: &SVector<f64, N>) -> SVector<f64, N> {
        SVector::from_fn(|i, _| self.damping[i] * qd[i] + self.frictionloss[i] * (qd[i] / self.coulomb_velocity).tanh())
    }
}
