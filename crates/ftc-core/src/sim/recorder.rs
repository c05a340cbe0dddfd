//! What the closed loop hands out at each control sample, and the full-table recorder of it.
//!
//! The loop knows its output only through [`Recorder`]: `ftc run` keeps every signal in a
//! [`Recording`] ([`RecordingSink`]); a sweep keeps only its metrics, accumulated as the
//! samples go by (`metrics::MetricsAccumulator`), which spares it the table (73 columns for
//! three joints and two observers).

use nalgebra::{SVector, Vector3};

use super::recording::{ColumnSpec, Recording};
use crate::observer::{AlarmKind, IdentifiedKind, SensorConsistencyMonitor};
use crate::online::{JointReconstruction, ObserverSlot, ReconstructedChannel, ScalingState};
use crate::state::JointState;

/// The signals of one control sample t_k, true state and true Omega (not the measurement).
pub struct Sample<'a, const N: usize> {
    /// t_k, s.
    pub t: f64,
    /// The true q (rad) and q' (rad/s) at t_k.
    pub x: &'a JointState<N>,
    /// q_d(t_k).
    pub reference: &'a SVector<f64, N>,
    /// tau_k, held over [t_k, t_k + h].
    pub tau: &'a SVector<f64, N>,
    /// Omega(t_k) = q''(t_k) - a_nom on the true state.
    pub omega: &'a SVector<f64, N>,
    /// Wrist centre p(q) and p(q_d), m.
    pub tool: &'a Vector3<f64>,
    /// p(q_d), m.
    pub tool_reference: &'a Vector3<f64>,
    /// The observers after the step, in slot order (driver first).
    pub observers: &'a [ObserverSlot<N>],
    /// The sensor-consistency residual after the step.
    pub sensor: &'a SensorConsistencyMonitor<N>,
    /// Which channels the step reconstructed; None: accommodation off.
    pub reconstruction: Option<&'a [JointReconstruction; N]>,
    /// Where the time-scaled reference stands; None: it runs on the clock.
    pub time_scaling: Option<&'a ScalingState>,
}

/// Receives every sample of a run, in time order. Called inside the sample loop: an
/// implementation must not allocate, lock or print (its buffers are sized before the run).
pub trait Recorder<const N: usize> {
    /// Takes sample t_k, once the step and the plant's integration over [t_k, t_k + h] are done.
    fn record(&mut self, s: &Sample<'_, N>);
}

/// Two recorders fed the same samples (a campaign's metrics and its threshold grid).
impl<const N: usize, A: Recorder<N>, B: Recorder<N>> Recorder<N> for (A, B) {
    fn record(&mut self, s: &Sample<'_, N>) {
        self.0.record(s);
        self.1.record(s);
    }
}

const JOINT_GROUPS: [(&str, &str); 6] =
    [("q", "rad"), ("q_d", "rad"), ("e", "rad"), ("qd", "rad/s"), ("tau", "N m"), ("omega", "rad/s^2")];

/// Per observer: omega_hat, k, alarm, then the identification (kind code, loss, its std).
const OBSERVER_GROUPS: usize = 6;

/// The time scaling's columns, in the order of `ScalingState::row`.
pub const SCALING_COLUMNS: [(&str, &str); 4] = [("scaling.path_time", "s"), ("scaling.speed", "1"), ("scaling.stopping", "1"), ("scaling.hold_fits", "1")];

const CARTESIAN: [&str; 6] = ["x", "y", "z", "x_d", "y_d", "z_d"];

/// Every signal of every sample, as `ftc run` writes it.
pub struct RecordingSink {
    /// The table: `t`, then per joint q, q_d, e, qd, tau, omega; per observer omega_hat, k,
    /// alarm, kind, loss, loss_std; x, y, z, x_d, y_d, z_d; sensor residual and alarm; per
    /// observer the alarms' kind; with the sensor accommodation on, each joint's reconstructed
    /// channels (code of `ReconstructedChannel`).
    pub recording: Recording,
    obs_base: usize,
    cart_base: usize,
    sensor_base: usize,
    reconstruction_base: Option<usize>,
    scaling_base: Option<usize>,
}

impl RecordingSink {
    /// Columns for these observers (and the reconstruction's when `accommodated`, the time
    /// scaling's when `scaled`), room for `rows` samples.
    pub fn new<const N: usize>(observers: &[ObserverSlot<N>], accommodated: bool, scaled: bool, rows: usize) -> Self {
        let mut cols = vec![ColumnSpec { name: "t".into(), unit: "s" }];
        let joint = |cols: &mut Vec<ColumnSpec>, prefix: &str, unit: &'static str| {
            for i in 1..=N {
                cols.push(ColumnSpec { name: format!("{prefix}{i}"), unit });
            }
        };
        for (p, u) in JOINT_GROUPS {
            joint(&mut cols, p, u);
        }
        let obs_base = cols.len();
        for slot in observers {
            let n = slot.name();
            joint(&mut cols, &format!("{n}.omega_hat"), "rad/s^2");
            joint(&mut cols, &format!("{n}.k"), slot_gain_unit(n));
            joint(&mut cols, &format!("{n}.alarm"), "1");
            joint(&mut cols, &format!("{n}.kind"), "code");
            joint(&mut cols, &format!("{n}.loss"), "1");
            joint(&mut cols, &format!("{n}.loss_std"), "1");
        }
        let cart_base = cols.len();
        for c in CARTESIAN {
            cols.push(ColumnSpec { name: c.into(), unit: "m" });
        }
        let sensor_base = cols.len();
        joint(&mut cols, "sensor.residual", "rad");
        joint(&mut cols, "sensor.alarm", "1");
        for slot in observers {
            joint(&mut cols, &format!("{}.alarm_kind", slot.name()), "code");
        }
        let reconstruction_base = accommodated.then_some(cols.len());
        if accommodated {
            joint(&mut cols, "sensor.reconstructed", "code");
        }
        let scaling_base = scaled.then_some(cols.len());
        if scaled {
            for (name, unit) in SCALING_COLUMNS {
                cols.push(ColumnSpec { name: name.into(), unit });
            }
        }
        Self { recording: Recording::with_capacity(cols, rows), obs_base, cart_base, sensor_base, reconstruction_base, scaling_base }
    }
}

/// k multiplies sign(e_o) in v' for the FxTSMO (acceleration) and in xi' for the FxTSOSMO.
fn slot_gain_unit(name: &str) -> &'static str {
    match name {
        "fxtsosmo" => "rad/s^3",
        // The momentum observer's K_O.
        "momentum" => "1/s",
        _ => "rad/s^2",
    }
}

impl<const N: usize> Recorder<N> for RecordingSink {
    fn record(&mut self, s: &Sample<'_, N>) {
        let (x, r) = (s.x, s.reference);
        let row = self.recording.push_row();
        row[0] = s.t;
        for i in 0..N {
            let vals = [x.q[i], r[i], x.q[i] - r[i], x.qd[i], s.tau[i], s.omega[i]];
            for (g, v) in vals.iter().enumerate() {
                row[1 + g * N + i] = *v;
            }
        }
        for (j, slot) in s.observers.iter().enumerate() {
            let d = slot.diagnosis();
            let base = self.obs_base + j * OBSERVER_GROUPS * N;
            for i in 0..N {
                let id = &d.identification[i];
                let vals = [d.estimate[i], d.gain[i], if d.alarm[i] { 1.0 } else { 0.0 }, IdentifiedKind::code(id.kind), id.loss, id.loss_std];
                for (g, v) in vals.iter().enumerate() {
                    row[base + g * N + i] = *v;
                }
            }
        }
        let c = self.cart_base;
        row[c..c + 3].copy_from_slice(s.tool.as_slice());
        row[c + 3..c + 6].copy_from_slice(s.tool_reference.as_slice());
        let b = self.sensor_base;
        for i in 0..N {
            row[b + i] = s.sensor.residual()[i];
            row[b + N + i] = if s.sensor.alarm()[i] { 1.0 } else { 0.0 };
            for (j, slot) in s.observers.iter().enumerate() {
                row[b + (2 + j) * N + i] = AlarmKind::code(slot.diagnosis().kind[i]);
            }
        }
        if let (Some(base), Some(joints)) = (self.reconstruction_base, s.reconstruction) {
            for i in 0..N {
                row[base + i] = ReconstructedChannel::code(joints[i].channel);
            }
        }
        if let (Some(base), Some(ts)) = (self.scaling_base, s.time_scaling) {
            row[base..base + 4].copy_from_slice(&ts.row());
        }
    }
}
