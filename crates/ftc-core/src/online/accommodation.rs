//! Sensor-fault accommodation (beyond the paper): once the consistency monitor declares a
//! joint's measurement bad, the channel at fault is replaced by a reconstruction, and the
//! controller, the observers and the identification run on the reconstructed measurement.
//!
//! Which channel is at fault. The consistency residual r = q - q(t - W) - integral of q' says
//! that q and q' of a joint disagree, not which one is wrong. From the residual's alarm and for
//! one window W after it, two signs of a bad velocity are looked for on that joint:
//! - a held velocity, q'_m(t_k) equal bit for bit to q'_m(t_k-1) (a frozen sensor or link
//!   repeats its last word; a moving arm's velocity never does), or
//! - a velocity surprise, `|q'_m(t_k) - q'_m(t_k-1) - h (a_nom + Omega_hat)| > velocity_jump`,
//!   a change of the measured velocity in one sample that the model (the nominal acceleration
//!   under the applied torque, plus the observer's lumped estimate) cannot explain.
//!
//! No sign: the position is at fault (bias, drift, scale, a stuck encoder). A sign and a held
//! position too (both words frozen): both are. A sign and a live position: the velocity is.
//!
//! The reconstruction of joint i, from the sample the channel is declared bad:
//! - position: `q_hat = q_m - r` at the declaration (the window's first position plus the
//!   integral of the measured velocity), then the trapezoid integral of q'_m. Its error grows
//!   only with the trapezoid error (W h^2 |q'''| / 12 per window) and the velocity's noise.
//! - velocity: a third-order tracking loop on q_m, driven between samples by the model's
//!   acceleration (a_nom + Omega_hat held at the declaration) plus its own estimate b of that
//!   acceleration's error: `e = q_m - q_pred`, `q_hat = q_pred + 3 w h e`,
//!   `qd_hat = qd_pred + 3 w^2 h e`, `b += w^3 h e` (poles at -w, w = `reconstruction_bandwidth`).
//!   No lag from differencing, noise cut above w, and no velocity error under a constant
//!   acceleration error (a second-order loop leaves `2 delta_a / w`: 0.4 rad/s for a 20 rad/s^2
//!   fault that starts after the declaration).
//! - both: the model alone, `qd_hat += h (a_nom + Omega_hat held)`, `q_hat += h` (trapezoid of
//!   qd_hat); open loop, so trusted for `reconstruction_model_horizon` s, after which the block
//!   asks for a safe stop (`safe_stop`).
//!
//! A channel declared bad because it repeated its value returns to the measurement when it
//! moves again (a dropout ends); every other declaration stands until `reset`.
//! The switch is bumpless for the arm: the reconstruction starts from where the true state
//! was (q_m - r for a position, else the last used state carried one sample on by the model),
//! not from the corrupted sample.

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use crate::observer::SensorConsistencyMonitor;
use crate::state::JointState;

/// Whether the online block reconstructs a bad sensor channel (scenario `online.sensor_accommodation`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SensorAccommodationMode {
    /// The measurement is used as it comes, bad or not (the paper's loop).
    #[default]
    Off,
    /// A channel declared bad is replaced by its reconstruction.
    Reconstruct,
}

impl SensorAccommodationMode {
    /// The default.
    pub fn is_off(&self) -> bool {
        *self == SensorAccommodationMode::Off
    }
}

/// Which channels of a joint are reconstructed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReconstructedChannel {
    /// q from the integral of the measured q'.
    Position,
    /// q' from the tracking loop on the measured q.
    Velocity,
    /// Both from the model.
    Both,
}

impl ReconstructedChannel {
    /// `position`, `velocity`, `both`.
    pub fn name(self) -> &'static str {
        match self {
            ReconstructedChannel::Position => "position",
            ReconstructedChannel::Velocity => "velocity",
            ReconstructedChannel::Both => "both",
        }
    }

    /// CSV / C code: 0 none, 1 position, 2 velocity, 3 both.
    pub fn code(c: Option<ReconstructedChannel>) -> f64 {
        match c {
            None => 0.0,
            Some(ReconstructedChannel::Position) => 1.0,
            Some(ReconstructedChannel::Velocity) => 2.0,
            Some(ReconstructedChannel::Both) => 3.0,
        }
    }

    /// The channels of a [`Self::code`]; None for 0 or any other number.
    pub fn from_code(c: f64) -> Option<Self> {
        [ReconstructedChannel::Position, ReconstructedChannel::Velocity, ReconstructedChannel::Both].into_iter().find(|&r| Self::code(Some(r)) == c)
    }

    fn from_signs(velocity: bool, position_held: bool) -> Self {
        match (velocity, position_held) {
            (false, _) => ReconstructedChannel::Position,
            (true, false) => ReconstructedChannel::Velocity,
            (true, true) => ReconstructedChannel::Both,
        }
    }
}

/// Settings (scenario `[online]`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AccommodationParams<const N: usize> {
    /// The velocity surprise that marks a bad velocity, rad/s, per joint.
    pub velocity_jump: SVector<f64, N>,
    /// w of the velocity tracking loop, rad/s.
    pub bandwidth: f64,
    /// How long a model-only reconstruction is trusted, s.
    pub model_horizon: f64,
}

/// One joint's reconstruction, as the diagnosis reports it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointReconstruction {
    /// The channels reconstructed now; None: the measurement is used.
    pub channel: Option<ReconstructedChannel>,
    /// When the reconstruction of this joint began, s.
    pub since: Option<f64>,
    /// The model-only reconstruction outlived its horizon: the block asks for a safe stop.
    pub safe_stop: bool,
    /// Signs seen since the declaration.
    velocity_sign: bool,
    position_held: bool,
    /// The channels were declared bad for repeating their values only.
    by_hold: bool,
    /// A held channel moved again: back on the measurement for good.
    released: bool,
    q: f64,
    qd: f64,
    omega: f64,
    /// The tracking loop's estimate of the model's acceleration error.
    bias: f64,
}

/// The reconstruction of every joint. Fixed size; nothing allocates.
#[derive(Clone, Debug)]
pub struct SensorAccommodation<const N: usize> {
    p: AccommodationParams<N>,
    h: f64,
    joints: [JointReconstruction; N],
    /// The raw and the used measurement of the last sample.
    last: Option<(JointState<N>, JointState<N>)>,
}

impl<const N: usize> SensorAccommodation<N> {
    /// Nothing reconstructed, samples nominally `sample_period` s apart.
    pub fn new(p: AccommodationParams<N>, sample_period: f64) -> Self {
        Self { p, h: sample_period, joints: [JointReconstruction::default(); N], last: None }
    }

    /// Nothing reconstructed.
    pub fn reset(&mut self) {
        self.joints = [JointReconstruction::default(); N];
        self.last = None;
    }

    /// Per joint, what is reconstructed.
    pub fn joints(&self) -> &[JointReconstruction; N] {
        &self.joints
    }

    /// Whether some joint's reconstruction asks for a safe stop.
    pub fn safe_stop(&self) -> bool {
        self.joints.iter().any(|j| j.safe_stop)
    }

    /// The measurement the block uses at sample time t, `interval` s after the last sample:
    /// `x` (raw, after the monitor has seen it) with each bad channel replaced. `acceleration`
    /// is the last step's nominal acceleration under its applied torque and `omega` the
    /// observer's lumped estimate then.
    pub fn update(&mut self, t: f64, interval: f64, x: &JointState<N>, monitor: &SensorConsistencyMonitor<N>, acceleration: &SVector<f64, N>, omega: &SVector<f64, N>) -> JointState<N> {
        let Some((raw, used)) = self.last else {
            self.last = Some((*x, *x));
            return *x;
        };
        let h = interval;
        let mut out = *x;
        for i in 0..N {
            let j = &mut self.joints[i];
            let Some(alarm) = monitor.alarm_time()[i] else { continue };
            if j.released {
                continue;
            }
            let q_held = x.q[i].to_bits() == raw.q[i].to_bits();
            let qd_held = x.qd[i].to_bits() == raw.qd[i].to_bits();
            if j.channel.is_some() && j.by_hold && !q_held && !qd_held {
                j.channel = None;
                j.released = true;
                continue;
            }
            let a = acceleration[i] + omega[i];
            let mut declared = false;
            if t <= alarm + monitor.window() + 0.5 * self.h {
                let surprise = (x.qd[i] - raw.qd[i] - h * a).abs() > self.p.velocity_jump[i];
                let first = j.channel.is_none();
                j.by_hold = if first { (qd_held || q_held) && !surprise } else { j.by_hold && !surprise };
                j.velocity_sign |= qd_held || surprise;
                j.position_held |= q_held;
                let want = ReconstructedChannel::from_signs(j.velocity_sign, j.position_held);
                if j.channel != Some(want) {
                    // The reconstruction starts where the true state was, not at the bad
                    // sample: the window's integral for a position, else the last used state
                    // carried over one sample by the model.
                    let qd_pred = used.qd[i] + h * a;
                    let (q0, qd0) = match want {
                        ReconstructedChannel::Position => (x.q[i] - monitor.residual()[i], x.qd[i]),
                        ReconstructedChannel::Velocity => (x.q[i], qd_pred),
                        ReconstructedChannel::Both => (used.q[i] + 0.5 * h * (used.qd[i] + qd_pred), qd_pred),
                    };
                    if first {
                        j.since = Some(t);
                        j.omega = omega[i];
                    }
                    *j = JointReconstruction { channel: Some(want), q: q0, qd: qd0, bias: 0.0, ..*j };
                    declared = true;
                }
            }
            let a = acceleration[i] + j.omega;
            match j.channel {
                _ if declared => {}
                None => {}
                Some(ReconstructedChannel::Position) => j.q += 0.5 * h * (raw.qd[i] + x.qd[i]),
                Some(ReconstructedChannel::Velocity) => {
                    let w = self.p.bandwidth;
                    let qd_pred = j.qd + h * (a + j.bias);
                    let q_pred = j.q + 0.5 * h * (j.qd + qd_pred);
                    let e = x.q[i] - q_pred;
                    j.q = q_pred + 3.0 * w * h * e;
                    j.qd = qd_pred + 3.0 * w * w * h * e;
                    j.bias += w * w * w * h * e;
                }
                Some(ReconstructedChannel::Both) => {
                    let qd_next = j.qd + h * a;
                    j.q += 0.5 * h * (j.qd + qd_next);
                    j.qd = qd_next;
                    if j.since.is_some_and(|s| t - s > self.p.model_horizon) {
                        j.safe_stop = true;
                    }
                }
            }
            if let Some(c) = j.channel {
                out.q[i] = if c == ReconstructedChannel::Velocity { x.q[i] } else { j.q };
                out.qd[i] = if c == ReconstructedChannel::Position { x.qd[i] } else { j.qd };
            }
        }
        self.last = Some((*x, out));
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observer::ConsistencyParams;
    use nalgebra::Vector1;

    const H: f64 = 1e-3;

    fn parts() -> (SensorAccommodation<1>, SensorConsistencyMonitor<1>) {
        let p = AccommodationParams { velocity_jump: Vector1::new(0.01), bandwidth: 100.0, model_horizon: 1.0 };
        (SensorAccommodation::new(p, H), SensorConsistencyMonitor::new(ConsistencyParams { window: 0.01, threshold: Vector1::new(1e-4) }, H))
    }

    fn x(q: f64, qd: f64) -> JointState<1> {
        JointState { q: Vector1::new(q), qd: Vector1::new(qd) }
    }

    /// A joint under constant acceleration `a`: the truth at sample k.
    fn truth(k: usize, a: f64) -> (f64, f64) {
        let t = k as f64 * H;
        (0.2 + 0.5 * t + 0.5 * a * t * t, 0.5 + a * t)
    }

    /// Feeds samples 0..n of the truth with `corrupt` applied from sample `onset`; the model
    /// says `model_a`. Returns the used measurement per sample.
    fn drive(n: usize, a: f64, model_a: f64, onset: usize, corrupt: &dyn Fn(usize, JointState<1>, JointState<1>) -> JointState<1>) -> (Vec<JointState<1>>, SensorAccommodation<1>) {
        let (mut acc, mut mon) = parts();
        let mut held = x(0.0, 0.0);
        let mut used = Vec::new();
        for k in 0..n {
            let (q, qd) = truth(k, a);
            let mut m = x(q, qd);
            if k < onset {
                held = m;
            } else {
                m = corrupt(k, m, held);
            }
            mon.update(k as f64 * H, &m.q, &m.qd);
            used.push(acc.update(k as f64 * H, H, &m, &mon, &Vector1::new(model_a), &Vector1::zeros()));
        }
        (used, acc)
    }

    #[test]
    fn a_bias_is_isolated_to_the_position_and_removed() {
        let (used, acc) = drive(400, 2.0, 2.0, 200, &|_, m, _| x(m.q[0] + 0.01, m.qd[0]));
        let j = acc.joints()[0];
        assert_eq!((j.channel, j.since, j.safe_stop), (Some(ReconstructedChannel::Position), Some(0.2), false));
        for (k, u) in used.iter().enumerate() {
            let (q, qd) = truth(k, 2.0);
            // The trapezoid integral of a linear velocity is exact.
            assert!((u.q[0] - q).abs() < 1e-12 && u.qd[0] == qd, "sample {k}: {u:?} for {q}");
        }
    }

    /// The tracking loop's poles at -w: under a model off by 3 rad/s^2 (a fault the
    /// declaration did not see) the velocity error dies out, where a second-order loop would
    /// keep 2 delta_a / w = 0.06 rad/s.
    #[test]
    fn a_noisy_velocity_is_reconstructed_from_the_position_without_a_steady_error() {
        let noise = |k: usize| 0.3 * ((k * 7919 % 101) as f64 / 50.0 - 1.0);
        let (used, acc) = drive(400, 2.0, -1.0, 200, &|k, m, _| x(m.q[0], m.qd[0] + noise(k)));
        assert_eq!(acc.joints()[0].channel, Some(ReconstructedChannel::Velocity));
        let (q, qd) = truth(399, 2.0);
        assert_eq!(used[399].q[0], q, "the position stays measured");
        assert!((used[399].qd[0] - qd).abs() < 1e-3, "{} for {qd}", used[399].qd[0]);
    }

    /// Both channels frozen: the model's constant acceleration integrated exactly (the
    /// trapezoid of a linear velocity), back on the measurement when the words move again.
    #[test]
    fn a_dropout_is_bridged_by_the_model_and_released_when_it_ends() {
        let (used, acc) = drive(400, 2.0, 2.0, 200, &|k, m, held| if k < 300 { held } else { m });
        let j = acc.joints()[0];
        assert_eq!((j.channel, j.since), (None, Some(0.2)));
        for (k, u) in used.iter().enumerate().take(300).skip(200) {
            let (q, qd) = truth(k, 2.0);
            assert!((u.q[0] - q).abs() < 1e-6 && (u.qd[0] - qd).abs() < 1e-9, "sample {k}: {u:?} for {q} {qd}");
        }
        let (q, qd) = truth(399, 2.0);
        assert_eq!((used[399].q[0], used[399].qd[0]), (q, qd));
    }

    #[test]
    fn a_model_only_reconstruction_asks_for_a_safe_stop_after_its_horizon() {
        let (_, acc) = drive(1400, 2.0, 2.0, 200, &|_, _, held| held);
        let j = acc.joints()[0];
        assert_eq!(j.channel, Some(ReconstructedChannel::Both));
        assert!(j.safe_stop && acc.safe_stop());
        let (_, acc) = drive(1150, 2.0, 2.0, 200, &|_, _, held| held);
        assert!(!acc.safe_stop(), "not before the horizon");
    }

    #[test]
    fn without_a_sensor_alarm_the_measurement_passes_untouched() {
        let (used, acc) = drive(300, 2.0, -5.0, usize::MAX, &|_, m, _| m);
        assert_eq!(acc.joints()[0], JointReconstruction::default());
        for (k, u) in used.iter().enumerate() {
            let (q, qd) = truth(k, 2.0);
            assert_eq!((u.q[0], u.qd[0]), (q, qd));
        }
    }
}
