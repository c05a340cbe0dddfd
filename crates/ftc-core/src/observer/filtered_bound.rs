//! The healthy bound of a linear observer's residual, with the delay's part computed rather
//! than bounded (beyond the paper).
//!
//! The momentum observer's residual obeys `r_(k+1) = (1 - K h) r_k + K h x_k`, x_k the torque
//! the model error puts in over [t_k, t_(k+1)] (`momentum`); the NDO's estimate the same with x
//! the lumped term Omega (`ndo`). Being linear, r is the sum of the responses to each part of
//! x. The model's part (inertia, payload, friction) is bounded and held as for every observer
//! ([`HealthyResidualBound`]). The delay's part is known up to d: a plant d samples late
//! received `tau_(k-d)` where the observers were fed `tau_k`, so its input is exactly
//! `x_d,k = tau_(k-d) - tau_k` (`M^-1` of it for the NDO), and its response is that input
//! through the same filter, signed:
//!
//! `F_d,(k+1) = (1 - K h) F_d,k + K h x_d,k`,   F_d,0 = 0 (both observers start at r = 0),
//!
//! so the bound adds `max_(d <= D) |F_d|` (d = 0 adds nothing). A held `|tau_k - tau_(k-1)|`
//! keeps the peaks of the controller's torque chatter, which measurement noise makes several
//! times larger; the residual sees their filtered sum, in which the chatter's signs cancel.
//!
//! Alignment: the residual tested at step j is the one the observer computed at step j - 1
//! (from x up to x_(j-2)), so the delay's part at step j is F_(j-1), built from x up to x_(j-2).

use nalgebra::SVector;

use super::healthy_bound::{in_unit, is_torque_unit};
use super::HealthyResidualBound;
use crate::robot::RobotModel;

/// One possible delay d's response in the residual: its pending inputs and the filter's state.
#[derive(Clone, Copy, Debug)]
struct LateResponse<const N: usize> {
    /// x_d,(j-2) and x_d,(j-1), in the residual's unit.
    pending: [SVector<f64, N>; 2],
    filtered: SVector<f64, N>,
}

/// [`HealthyResidualBound`] for one observer whose residual is a first-order filter.
#[derive(Clone, Debug)]
pub struct FilteredResidualBound<const N: usize> {
    /// K h.
    step: f64,
    /// The residual is in N m (the momentum observer); otherwise in rad/s^2 (the NDO).
    torque_residual: bool,
    /// d = 1 ..= D.
    late: Vec<LateResponse<N>>,
    torque: SVector<f64, N>,
    acceleration: SVector<f64, N>,
}

impl<const N: usize> FilteredResidualBound<N> {
    /// For a residual of bandwidth `k` (1/s) in `unit`, sampled every `h` s, on a plant up to
    /// `delay` samples late (the uncertainty's `actuation_delay`).
    pub fn new(k: f64, h: f64, unit: &str, delay: usize) -> Self {
        let late = vec![LateResponse { pending: [SVector::zeros(); 2], filtered: SVector::zeros() }; delay];
        Self { step: k * h, torque_residual: is_torque_unit(unit), late, torque: SVector::zeros(), acceleration: SVector::zeros() }
    }

    /// No delay's response: the observer restarts at r = 0.
    pub fn reset(&mut self) {
        for l in &mut self.late {
            *l = LateResponse { pending: [SVector::zeros(); 2], filtered: SVector::zeros() };
        }
        self.torque = SVector::zeros();
        self.acceleration = SVector::zeros();
    }

    /// One step, after `bound` was updated at this sample (with the same `actuation_delay`).
    pub fn update<R: RobotModel<N>>(&mut self, bound: &HealthyResidualBound<R, N>) {
        let (keep, step) = ((1.0 - self.step).abs(), self.step);
        let mut worst = SVector::<f64, N>::zeros();
        for (l, x) in self.late.iter_mut().zip(bound.late_torques()) {
            l.filtered = keep * l.filtered + step * l.pending[0];
            l.pending[0] = l.pending[1];
            l.pending[1] = if self.torque_residual { *x } else { bound.inverse() * x };
            worst = worst.sup(&l.filtered.abs());
        }
        if self.torque_residual {
            self.torque = bound.model_torque() + worst;
            self.acceleration = bound.model_acceleration() + bound.inverse().abs() * worst;
        } else {
            self.acceleration = bound.model_acceleration() + worst;
            self.torque = bound.model_torque() + bound.mass().abs() * worst;
        }
    }

    /// The bound on the observer's estimate of Omega, rad/s^2.
    pub fn acceleration(&self) -> &SVector<f64, N> {
        &self.acceleration
    }

    /// The bound on the observer's fault torque, N m.
    pub fn torque(&self) -> &SVector<f64, N> {
        &self.torque
    }

    /// The bound in `unit` (the observer's `residual_unit`).
    pub fn in_unit(&self, unit: &str) -> &SVector<f64, N> {
        in_unit(unit, &self.torque, &self.acceleration)
    }
}
