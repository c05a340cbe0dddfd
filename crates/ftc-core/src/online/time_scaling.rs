//! Graceful degradation under torque limits (beyond the paper): the reference is slowed down
//! along its own path until the torque it needs fits the limits the block knows, sped back up
//! when it fits again, and brought to rest when no speed fits (Hollerbach's dynamic time
//! scaling, ASME JDSMC 1984).
//!
//! The reference runs on a path time s with speed r = ds/dt: `q_d(s)`, `q_d' = r q_s`,
//! `q_d'' = r^2 q_ss + r' q_s`. At a constant r the torque the path needs is
//! `r^2 a + b` with `a = M(q_d) q_ss + C(q_d, q_s) q_s` and `b = G(q_d) - M(q_d) Omega_c`:
//! gravity and the compensation of an identified additive fault (the controller's `-M Omega_c`)
//! do not scale, the rest scales with r^2. The torque joint i has is `limit_i (1 - loss_i)`
//! (its identified loss of effectiveness); the motion may use `margin` of it, the rest is the
//! feedback's and pays for r'. The largest r that fits on every joint, at each of `points`
//! path times over the next `lookahead` s of path, is the target; r falls towards it at
//! `rate_down` and rises at `rate_up` (per second). When the target is below `min_speed`, no
//! scaling fits: r falls to 0 at `rate_down` and the reference holds where it stopped (a safe
//! stop) until the block is reset. Whether the hold itself fits the whole limit (`b` alone) is said:
//! where it does not, no law can hold the arm there.

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use crate::control::Reference;
use crate::robot::RobotModel;
use crate::trajectory::{AnyTrajectory, Trajectory};

/// Whether the block slows its reference under torque limits (scenario `online.time_scaling`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TimeScalingMode {
    /// The reference runs on the clock (the paper's).
    #[default]
    Off,
    /// Dynamic time scaling and a safe stop.
    Dynamic,
}

impl TimeScalingMode {
    /// The default.
    pub fn is_off(&self) -> bool {
        *self == TimeScalingMode::Off
    }
}

/// Settings (scenario `[online]`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeScalingParams {
    /// Share of each joint's limit the feedforward may use; the rest is the feedback's.
    pub margin: f64,
    /// How fast the speed may fall, 1/s.
    pub rate_down: f64,
    /// How fast it may rise, 1/s.
    pub rate_up: f64,
    /// Below this target speed the block stops.
    pub min_speed: f64,
    /// How far ahead along the path the demand is checked, s of path time.
    pub lookahead: f64,
    /// Path times checked over the lookahead (at least 2).
    pub points: usize,
}

/// Where the scaled reference stands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScalingState {
    /// Path time s, s.
    pub path_time: f64,
    /// r = ds/dt.
    pub speed: f64,
    /// r' over the last step, 1/s^2.
    pub acceleration: f64,
    /// The largest speed that fits over the lookahead at the last step.
    pub target: f64,
    /// No speed fits: the reference is being brought to rest and held.
    pub stopping: bool,
    /// The torque at rest where the reference stands, `b`, fits each joint's whole limit (its
    /// loss of effectiveness applied): a hold there is within the limits.
    pub hold_fits: bool,
}

impl ScalingState {
    /// As a recording's row holds it: path time, speed, stopping (0/1), hold fits (0/1).
    pub fn row(&self) -> [f64; 4] {
        [self.path_time, self.speed, if self.stopping { 1.0 } else { 0.0 }, if self.hold_fits { 1.0 } else { 0.0 }]
    }
}

impl Default for ScalingState {
    fn default() -> Self {
        Self { path_time: 0.0, speed: 1.0, acceleration: 0.0, target: 1.0, stopping: false, hold_fits: true }
    }
}

/// The time-scaled reference. Fixed size; nothing allocates.
#[derive(Clone, Debug)]
pub struct DynamicTimeScaling {
    p: TimeScalingParams,
    state: ScalingState,
    started: bool,
    /// t - s: the path time is the sample time less this lag, so that at full speed it is t
    /// exactly (no sum of intervals drifts), s.
    lag: f64,
}

impl DynamicTimeScaling {
    /// At path time 0, full speed.
    pub fn new(p: TimeScalingParams) -> Self {
        Self { p, state: ScalingState::default(), started: false, lag: 0.0 }
    }

    /// Back to path time 0 at full speed.
    pub fn reset(&mut self) {
        self.state = ScalingState::default();
        self.started = false;
        self.lag = 0.0;
    }

    /// A clock jump of `interval` s: the path does not move over it (the block restarts its
    /// observers; the reference stays where it stood, a stop stays a stop).
    pub fn skip(&mut self, interval: f64) {
        if interval.is_finite() {
            self.lag += interval;
        }
    }

    /// Where the reference stands.
    pub fn state(&self) -> &ScalingState {
        &self.state
    }

    /// The largest speed in [0, 1] at which the path's torque at path time s, `r^2 a + b`, fits
    /// `available` on every joint (0 when `b` alone does not), and whether `b` fits `limit`.
    pub fn fitting_speed<M: RobotModel<N>, const N: usize>(model: &M, trajectory: &AnyTrajectory<N>, s: f64, available: &SVector<f64, N>, limit: &SVector<f64, N>, compensation: &SVector<f64, N>) -> (f64, bool) {
        let r = trajectory.at(s);
        let d = model.dynamics(&r.q, &r.qd);
        let g = model.gravity(&r.q);
        let a = d.m * r.qdd + d.bias - g;
        let b = g - d.m * compensation;
        let hold_fits = (0..N).all(|i| b[i].abs() <= limit[i]);
        let mut speed: f64 = 1.0;
        for i in 0..N {
            // |r^2 a + b| <= A: r^2 |a| <= A - sign(a) b, with A - |b| >= 0 for r = 0 to fit.
            let room = available[i] - a[i].signum() * b[i];
            if b[i].abs() > available[i] || room <= 0.0 {
                return (0.0, hold_fits);
            }
            if a[i] != 0.0 {
                speed = speed.min((room / a[i].abs()).sqrt());
            }
        }
        (speed, hold_fits)
    }

    /// The reference at sample time t, `dt` s after the last accepted sample (0: the clock
    /// refuses this one, the speed does not change), given each joint's torque limit, the
    /// identified effectiveness (1 - loss) and the compensation of what is not a loss, rad/s^2.
    #[allow(clippy::too_many_arguments)]
    pub fn reference<M: RobotModel<N>, const N: usize>(&mut self, t: f64, dt: f64, model: &M, trajectory: &AnyTrajectory<N>, limit: &SVector<f64, N>, effectiveness: &SVector<f64, N>, compensation: &SVector<f64, N>) -> Reference<N> {
        let p = self.p;
        let whole = limit.component_mul(effectiveness);
        let available = whole * p.margin;
        let st = &mut self.state;
        let last_speed = st.speed;
        if self.started && dt > 0.0 {
            let mut target: f64 = 1.0;
            let here = t - self.lag;
            for j in 0..p.points {
                let s = here + p.lookahead * j as f64 / (p.points - 1) as f64;
                let (fits, hold) = Self::fitting_speed(model, trajectory, s, &available, &whole, compensation);
                target = target.min(fits);
                if j == 0 {
                    st.hold_fits = hold;
                }
            }
            st.target = target;
            // The stop holds until the block is reset: a fault that ebbs and returns (the
            // paper's sinusoids) would otherwise restart the motion into poses where its next
            // peak does not fit.
            st.stopping = st.stopping || target < p.min_speed;
            let goal = if st.stopping { 0.0 } else { target };
            st.speed = if goal < st.speed { (st.speed - p.rate_down * dt).max(goal) } else { (st.speed + p.rate_up * dt).min(goal) };
            st.acceleration = (st.speed - last_speed) / dt;
            if st.speed == 0.0 && last_speed == 0.0 {
                // At rest the path time stays as it is, bit for bit.
                self.lag = t - st.path_time;
            } else {
                self.lag += dt * (1.0 - 0.5 * (last_speed + st.speed));
                st.path_time = t - self.lag;
            }
        } else if !self.started {
            st.path_time = t - self.lag;
        }
        self.started = true;
        let r = trajectory.at(st.path_time);
        Reference { q: r.q, qd: r.qd * st.speed, qdd: r.qdd * (st.speed * st.speed) + r.qd * st.acceleration }
    }
}
