//! The plant of Fig. 1, as the closed loop sees it: a state advanced one sample with the
//! torque held. ftc's own model ([`FaultyPlant`]) is one plant; an independent physics engine
//! (MuJoCo, through the Python package) is another.

mod delay;
mod faulty;
mod rk4;

use nalgebra::{SVector, Vector3};

use crate::lanes::LANES;
use crate::state::JointState;

pub use delay::DelayLine;
pub use faulty::FaultyPlant;

/// A plant driven with zero-order hold (SPEC section 3).
pub trait Plant<const N: usize> {
    /// Forgets what it kept between samples (an actuation delay's queue), before a run.
    fn reset(&mut self) {}

    /// `x(t + h)` from `x(t)` with the command `tau` held over `[t, t + h)` in `substeps` steps,
    /// and `q''(t)` (the true acceleration at the sample, from which the loop records Omega).
    fn advance(
        &mut self,
        t: f64,
        x: &JointState<N>,
        tau: &SVector<f64, N>,
        h: f64,
        substeps: usize,
    ) -> (JointState<N>, SVector<f64, N>);

    /// [`Plant::advance`] of several plants over one sample, result l bit for bit that of
    /// `plants[l]` alone, for plants that keep nothing between samples and can integrate
    /// together (SIMD lanes); None otherwise, and the loop advances each alone.
    #[allow(clippy::type_complexity)]
    fn advance_lanes(_plants: &[&Self], _t: f64, _x: &[JointState<N>], _tau: &[SVector<f64, N>], _h: f64, _substeps: usize) -> Option<[(JointState<N>, SVector<f64, N>); LANES]>
    where
        Self: Sized,
    {
        None
    }

    /// `q''(t)` under the command `tau`, without advancing (the last sample of a run).
    fn acceleration(&self, t: f64, x: &JointState<N>, tau: &SVector<f64, N>) -> SVector<f64, N>;

    /// The tracked point (the PUMA's wrist centre), base frame, m.
    fn tool_position(&self, q: &SVector<f64, N>) -> Vector3<f64>;
}

impl<P: Plant<N> + ?Sized, const N: usize> Plant<N> for &mut P {
    fn reset(&mut self) {
        (**self).reset()
    }

    #[inline]
    fn advance(
        &mut self,
        t: f64,
        x: &JointState<N>,
        tau: &SVector<f64, N>,
        h: f64,
        substeps: usize,
    ) -> (JointState<N>, SVector<f64, N>) {
        (**self).advance(t, x, tau, h, substeps)
    }

    fn acceleration(&self, t: f64, x: &JointState<N>, tau: &SVector<f64, N>) -> SVector<f64, N> {
        (**self).acceleration(t, x, tau)
    }

    fn tool_position(&self, q: &SVector<f64, N>) -> Vector3<f64> {
        (**self).tool_position(q)
    }
}
