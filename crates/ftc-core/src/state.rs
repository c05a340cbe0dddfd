//! The state types every block shares: the arm's joint state, the run's timing and the
//! divergence guard. A leaf module, so that faults, plants, the online block and the closed
//! loop can all speak of a state without depending on each other.

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

/// Joint positions and velocities.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointState<const N: usize> {
    /// q, rad (m for a prismatic joint).
    pub q: SVector<f64, N>,
    /// q', rad/s.
    pub qd: SVector<f64, N>,
}

/// Rates and duration of a run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Timing {
    /// Controller and observer period h, s.
    pub sample_period: f64,
    /// RK4 steps of the plant per sample.
    pub plant_substeps: usize,
    /// Simulated time, s.
    pub duration: f64,
}

impl Default for Timing {
    fn default() -> Self {
        Self { sample_period: 1e-3, plant_substeps: 10, duration: 40.0 }
    }
}

impl Timing {
    /// Number of sample intervals; samples are taken at k h for k = 0..=intervals.
    pub fn intervals(&self) -> usize {
        (self.duration / self.sample_period).round() as usize
    }

    /// Samples that can be shared by runs alike before `t`: every plant stage time of each
    /// (up to t_k + h) lies a whole sample before t, a margin over the rounding of t_k + j dt/2.
    pub fn samples_before(&self, t: f64) -> usize {
        let whole = (t / self.sample_period).floor();
        if whole.is_finite() { (whole as usize).saturating_sub(1).min(self.intervals()) } else { self.intervals() }
    }
}

/// Divergence guard: a run stops when the true state leaves these bounds, and the online block
/// refuses a measurement outside them (the scenario's `[limits]` table).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DivergenceGuard {
    /// Largest |q_i|, rad.
    pub max_abs_position: f64,
    /// Largest |q'_i|, rad/s.
    pub max_abs_velocity: f64,
}

impl Default for DivergenceGuard {
    fn default() -> Self {
        Self { max_abs_position: 100.0, max_abs_velocity: 1000.0 }
    }
}
