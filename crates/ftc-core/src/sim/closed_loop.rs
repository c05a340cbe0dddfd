//! Sampled controller and observers with zero-order hold, RK4 plant sub-steps (SPEC section 3).

use nalgebra::SVector;
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use super::recording::{ColumnSpec, Recording};
use crate::fault::SensorFaults;
use crate::observer::{AlarmKind, DetectionScore, DetectionSummary, IdentifiedKind};
use crate::online::{FaultTolerantController, ObserverSlot, Status, StepError};
use crate::plant::{JointState, Plant};
use crate::robot::RobotModel;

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
}

/// Divergence guard: a run stops when the state leaves these bounds.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    /// rad.
    pub max_abs_position: f64,
    /// rad/s.
    pub max_abs_velocity: f64,
}

impl Default for Limits {
    fn default() -> Self {
        Self { max_abs_position: 100.0, max_abs_velocity: 1000.0 }
    }
}

/// Seeded Gaussian noise on the measured q and q' that the controller and observers see
/// (the plant and the recorded errors use the true state). Each run restarts the generator
/// from the seed, so a run is reproducible on its own.
#[derive(Clone, Debug, PartialEq)]
pub struct MeasurementNoise<const N: usize> {
    pub seed: u64,
    pub position_std: SVector<f64, N>,
    pub velocity_std: SVector<f64, N>,
}

impl<const N: usize> MeasurementNoise<N> {
    pub fn new(seed: u64, position_std: SVector<f64, N>, velocity_std: SVector<f64, N>) -> Self {
        Self { seed, position_std, velocity_std }
    }

    fn measure(&self, rng: &mut rand::rngs::ChaCha8Rng, x: &JointState<N>) -> JointState<N> {
        let mut m = *x;
        for i in 0..N {
            let (a, b): (f64, f64) = (StandardNormal.sample(rng), StandardNormal.sample(rng));
            m.q[i] += self.position_std[i] * a;
            m.qd[i] += self.velocity_std[i] * b;
        }
        m
    }
}

/// Why a run ended before its duration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StopReason {
    /// Sample time at which the problem was seen, s.
    pub time: f64,
    /// Signal name as in the recording, e.g. `qd2`, `tau3`, `fxtsosmo`.
    pub signal: String,
    pub value: f64,
    pub message: String,
}

pub struct SimResult<const N: usize> {
    pub recording: Recording,
    pub stop: Option<StopReason>,
    /// Per observer, in slot order: its name and detection summary.
    pub detection: Vec<(&'static str, DetectionSummary<N>)>,
    /// The plant model's joint ranges (qlim), for the metrics' `limit_violations`.
    pub joint_limits: [Option<[f64; 2]>; N],
}

struct Layout {
    obs_base: usize,
    cart_base: usize,
    sensor_base: usize,
}

const JOINT_GROUPS: [(&str, &str); 6] =
    [("q", "rad"), ("q_d", "rad"), ("e", "rad"), ("qd", "rad/s"), ("tau", "N m"), ("omega", "rad/s^2")];

/// Per observer: omega_hat, k, alarm, then the identification (kind code, loss, its std).
const OBSERVER_GROUPS: usize = 6;

fn columns<const N: usize>(observers: &[ObserverSlot<N>]) -> (Vec<ColumnSpec>, Layout) {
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
    for c in ["x", "y", "z", "x_d", "y_d", "z_d"] {
        cols.push(ColumnSpec { name: c.into(), unit: "m" });
    }
    let sensor_base = cols.len();
    joint(&mut cols, "sensor.residual", "rad");
    joint(&mut cols, "sensor.alarm", "1");
    for slot in observers {
        joint(&mut cols, &format!("{}.alarm_kind", slot.name()), "code");
    }
    (cols, Layout { obs_base, cart_base, sensor_base })
}

/// k multiplies sign(e_o) in v' for the FxTSMO (acceleration) and in xi' for the FxTSOSMO.
fn slot_gain_unit(name: &str) -> &'static str {
    if name == "fxtsosmo" {
        "rad/s^3"
    } else {
        "rad/s^2"
    }
}

fn check_state<const N: usize>(t: f64, x: &JointState<N>, lim: &Limits) -> Option<StopReason> {
    for i in 0..N {
        for (name, v, bound) in [("q", x.q[i], lim.max_abs_position), ("qd", x.qd[i], lim.max_abs_velocity)] {
            if !v.is_finite() || v.abs() > bound {
                let signal = format!("{name}{}", i + 1);
                let what = if v.is_finite() { format!("left the bound |{signal}| <= {bound}") } else { "is not finite".into() };
                return Some(StopReason { time: t, message: format!("state diverged at t = {t:.4} s: {signal} = {v:.4e} {what}"), signal, value: v });
            }
        }
    }
    None
}

/// Why the online block refused a step, as a stop of the run.
fn stop_reason<M: RobotModel<N>, const N: usize>(t: f64, h: f64, online: &FaultTolerantController<M, N>, e: &StepError<N>) -> StopReason {
    let (signal, message) = match e.status {
        Status::NonFiniteTorque => {
            let signal = format!("tau{}", e.index + 1);
            let message = format!("controller {} produced {signal} = {} at t = {t:.4} s", online.controller_name(), e.value);
            (signal, message)
        }
        Status::SingularMassMatrix => ("M".into(), format!("nominal mass matrix is not positive definite at t = {t:.4} s")),
        Status::ObserverDiverged => {
            let name = online.observers()[e.index].name();
            (name.into(), format!("observer {name} state turned non-finite over [{t:.4}, {:.4}] s", t + h))
        }
        Status::NonFiniteMeasurement | Status::MeasurementOutOfRange | Status::Ok => {
            let signal = format!("measured joint {}", e.index + 1);
            (signal, format!("the controller refused the measurement at t = {t:.4} s: {e}"))
        }
    };
    StopReason { time: t, signal, value: e.value, message }
}

/// Runs the closed loop from x0 and records every control sample.
///
/// Each sample t_k: the online block measures, computes tau_k and its diagnosis, and advances
/// its observers over [t_k, t_k + h]; the plant integrates RK4 over the same interval with
/// tau_k held. Stops at the first non-finite or out-of-bound signal, keeping every sample
/// before it. `fault_times` (true onsets per joint) only score the detector's alarms.
pub fn simulate<P: Plant<N>, M: RobotModel<N>, const N: usize>(
    plant: &mut P,
    online: &mut FaultTolerantController<M, N>,
    timing: &Timing,
    limits: &Limits,
    x0: JointState<N>,
    noise: Option<&MeasurementNoise<N>>,
    sensor_faults: &mut SensorFaults<N>,
    fault_times: [Option<f64>; N],
) -> SimResult<N> {
    let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(noise.map_or(0, |n| n.seed));
    let (cols, lay) = columns(online.observers());
    let intervals = timing.intervals();
    let mut rec = Recording::with_capacity(cols, intervals + 1);
    let h = timing.sample_period;
    let mut scores: Vec<DetectionScore<N>> = online.observers().iter().map(|_| DetectionScore::new(fault_times)).collect();
    online.reset_with(&x0.qd);
    plant.reset();
    sensor_faults.reset();
    let mut x = x0;
    let mut stop = None;

    for k in 0..=intervals {
        let t = k as f64 * h;
        if let Some(s) = check_state(t, &x, limits) {
            stop = Some(s);
            break;
        }
        let meas = match noise {
            Some(n) => n.measure(&mut rng, &x),
            None => x,
        };
        let meas = sensor_faults.corrupt(t, &meas);
        let step = online.step(t, &meas);
        let diverged = match &step {
            Ok(_) => false,
            Err(e) if e.status == Status::ObserverDiverged => true,
            Err(e) => {
                stop = Some(stop_reason(t, h, online, e));
                break;
            }
        };
        let out = *online.output();
        let (tau, r) = (out.tau, out.reference);
        // The plant's first RK4 stage is q''(t_k): the true Omega comes from it for free.
        let (x_next, qdd) = if k < intervals {
            plant.advance(t, &x, &tau, h, timing.plant_substeps)
        } else {
            (x, plant.acceleration(t, &x, &tau))
        };
        // Omega is defined on the true state; with noise the observers' a_nom is not that.
        let omega = match noise {
            None => qdd - out.nominal_acceleration,
            Some(_) => qdd - online.nominal().dynamics(&x.q, &x.qd).nominal_acceleration(&tau).unwrap_or(out.nominal_acceleration),
        };

        let row = rec.push_row();
        row[0] = t;
        for i in 0..N {
            let vals = [x.q[i], r.q[i], x.q[i] - r.q[i], x.qd[i], tau[i], omega[i]];
            for (g, v) in vals.iter().enumerate() {
                row[1 + g * N + i] = *v;
            }
        }
        for (j, slot) in online.observers().iter().enumerate() {
            let d = slot.diagnosis();
            scores[j].record(t, &d.raised);
            let base = lay.obs_base + j * OBSERVER_GROUPS * N;
            for i in 0..N {
                let id = &d.identification[i];
                let vals = [d.estimate[i], d.gain[i], if d.alarm[i] { 1.0 } else { 0.0 }, IdentifiedKind::code(id.kind), id.loss, id.loss_std];
                for (g, v) in vals.iter().enumerate() {
                    row[base + g * N + i] = *v;
                }
            }
        }
        let p = plant.tool_position(&x.q);
        let pd = plant.tool_position(&r.q);
        row[lay.cart_base..lay.cart_base + 3].copy_from_slice(p.as_slice());
        row[lay.cart_base + 3..lay.sensor_base].copy_from_slice(pd.as_slice());
        let sensor = online.sensor_monitor();
        for i in 0..N {
            row[lay.sensor_base + i] = sensor.residual()[i];
            row[lay.sensor_base + N + i] = if sensor.alarm()[i] { 1.0 } else { 0.0 };
            for (j, slot) in online.observers().iter().enumerate() {
                row[lay.sensor_base + (2 + j) * N + i] = AlarmKind::code(slot.diagnosis().kind[i]);
            }
        }

        if k == intervals {
            break;
        }
        if diverged {
            if let Err(e) = &step {
                stop = Some(stop_reason(t, h, online, e));
            }
            break;
        }
        x = x_next;
    }
    let detection = online.observers().iter().zip(&scores).map(|(s, sc)| (s.name(), sc.summary().clone())).collect();
    SimResult { recording: rec, stop, detection, joint_limits: online.nominal().joint_limits() }
}
