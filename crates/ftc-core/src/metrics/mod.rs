//! Numbers that stand for the paper's figures: RMS/max tracking error per window, estimation
//! RMS, control effort and chatter, detection times (SPEC section 7).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::observer::{classify, AlarmKind, ConsistencyParams, DetectionSummary, IdentifiedKind};
use crate::online::ReconstructedChannel;
use crate::robot::range_excess;
use crate::scenario::{RunSpec, Scenario};
use crate::sim::{SimResult, StopReason, SCALING_COLUMNS};

mod stream;
mod threshold_grid;
pub use stream::MetricsAccumulator;
pub use threshold_grid::{GridDetector, GridStatistic, ThresholdGridRecorder, ThresholdOutcome};
use stream::SumSq;

/// One observer's fault detection (Remark 3) per joint.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DetectionMetrics {
    /// First alarm at or after the joint's true fault time, s.
    pub time: Vec<Option<f64>>,
    /// Alarms raised before the true fault time (or at all, on a joint without fault).
    pub false_alarms: Vec<u32>,
    /// What the joint's alarm is attributed to (`observer::classify`); null: no alarm.
    #[serde(default)]
    pub kind: Vec<Option<AlarmKind>>,
}

/// The sensor-consistency monitor per joint (observer::consistency).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SensorDetectionMetrics {
    /// First sample with |r| above the threshold, s; null: never.
    pub time: Vec<Option<f64>>,
    /// Largest |r| over the run, rad.
    pub residual_max: Vec<f64>,
    /// With `online.sensor_accommodation` on: per joint, the first sample at which a channel
    /// was reconstructed, s; null: never. Absent with it off or when no joint was.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub reconstructed_at: Vec<Option<f64>>,
    /// The channels last reconstructed on the joint (`position`, `velocity`, `both`); null:
    /// none. Absent with the accommodation off.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub reconstructed: Vec<Option<ReconstructedChannel>>,
}

/// The time scaling of the reference under torque limits (`online.time_scaling = "dynamic"`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TimeScalingMetrics {
    /// How far along its path the reference got, s of path time (the run's duration when it
    /// was never slowed).
    pub path_time: f64,
    /// The slowest speed ds/dt of the run (0: it stopped).
    pub slowest_speed: f64,
    /// When the safe stop began, s; null: it never did.
    pub stopped_at: Option<f64>,
    /// Whether the torque at rest where the reference stood fitted the limits at every sample
    /// of the run (false: somewhere not even a hold was within them).
    pub hold_fits: bool,
}

/// Folds one sample's `ScalingState::row` into the run's metrics so far.
pub(crate) fn fold_scaling(m: Option<TimeScalingMetrics>, t: f64, row: [f64; 4]) -> TimeScalingMetrics {
    let m = m.unwrap_or(TimeScalingMetrics { path_time: 0.0, slowest_speed: 1.0, stopped_at: None, hold_fits: true });
    TimeScalingMetrics { path_time: row[0], slowest_speed: m.slowest_speed.min(row[1]), stopped_at: m.stopped_at.or((row[2] != 0.0).then_some(t)), hold_fits: m.hold_fits && row[3] != 0.0 }
}

/// Fault identification per joint, from the recorded `NAME.kind` / `NAME.loss` columns.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct IdentificationMetrics {
    /// The last kind identified while the joint's alarm was raised (null: never).
    pub kind: Vec<Option<IdentifiedKind>>,
    /// Loss fraction c gamma at the end of the run, for joints identified as a loss.
    pub loss: Vec<Option<f64>>,
    /// Its standard error at the end of the run.
    pub loss_std: Vec<Option<f64>>,
    /// Time from which the loss estimate stays within 10 % of its final value, s.
    pub settled: Vec<Option<f64>>,
}

/// Samples of one joint's true q outside the model's joint range (qlim), whole run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LimitViolations {
    /// `[lower, upper]` rad; null if the model gives none (then nothing is counted).
    pub qlim: Option<[f64; 2]>,
    /// Samples with q outside qlim.
    pub samples: usize,
    /// Largest distance outside qlim, rad (0 if none).
    pub worst_excess: f64,
}

/// One run's entry of `metrics.json` (schema 1).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunMetrics {
    /// The run's id, e.g. `fault-gfxtsmc`.
    pub id: String,
    /// The scenario's name.
    pub scenario: String,
    /// The controller's name.
    pub controller: String,
    /// The driving observer's name; None: no compensation.
    pub observer: Option<String>,
    /// The watching observers' names.
    pub monitors: Vec<String>,
    /// Whether the run reached its duration.
    pub completed: bool,
    /// Time of the last recorded sample, s.
    pub t_end: f64,
    /// Why the run ended early.
    pub stop: Option<StopReason>,
    /// The scenario's metric windows `[start, end)`, s (the last one closed).
    pub windows: Vec<[f64; 2]>,
    /// RMS of e = q - q_d, rad, `[joint][window]` (null: no sample in the window).
    pub tracking_rms: Vec<Vec<Option<f64>>>,
    /// Largest |e|, rad, `[joint][window]`.
    pub tracking_max: Vec<Vec<Option<f64>>>,
    /// m, per window: RMS of |p - p_d| of the wrist centre.
    pub cartesian_rms: Vec<Option<f64>>,
    /// rad/s^2, observer -> `[joint][window]` RMS of Omega_hat - Omega.
    pub estimation_rms: BTreeMap<String, Vec<Vec<Option<f64>>>>,
    /// N m per joint, whole run.
    pub torque_rms: Vec<f64>,
    /// Largest |tau|, N m per joint, whole run.
    pub torque_max: Vec<f64>,
    /// RMS of the sample-to-sample torque difference, N m per joint.
    pub torque_chatter: Vec<f64>,
    /// The same per window, `[joint][window]` (separates a reaching transient from steady state).
    pub torque_chatter_windows: Vec<Vec<Option<f64>>>,
    /// Per observer by name.
    pub detection: BTreeMap<String, DetectionMetrics>,
    /// The sensor-fault residual's alarms, which label the observers' alarms in `detection`.
    #[serde(default)]
    pub sensor_detection: SensorDetectionMetrics,
    /// Per observer by name.
    pub identification: BTreeMap<String, IdentificationMetrics>,
    /// Per joint, on the true state.
    pub limit_violations: Vec<LimitViolations>,
    /// With `online.time_scaling = "dynamic"`: how the reference was slowed. Absent otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_scaling: Option<TimeScalingMetrics>,
}

/// Row ranges of each window: [start, end), the last window closed at its end.
fn window_rows(t: &[f64], windows: &[[f64; 2]]) -> Vec<Option<(usize, usize)>> {
    windows
        .iter()
        .enumerate()
        .map(|(w, &[a, b])| {
            let last = w + 1 == windows.len();
            let lo = t.partition_point(|&x| x < a);
            let hi = if last { t.partition_point(|&x| x <= b) } else { t.partition_point(|&x| x < b) };
            (hi > lo).then_some((lo, hi))
        })
        .collect()
}

fn rms(v: impl Iterator<Item = f64>) -> f64 {
    v.fold(SumSq::default(), |mut s, x| {
        s.add(x);
        s
    })
    .rms()
}

#[inline(always)]
fn grow_max(m: f64, x: f64) -> f64 {
    m.max(x.abs())
}

fn max_abs(v: impl Iterator<Item = f64>) -> f64 {
    v.fold(0.0, grow_max)
}

/// |p - p_d| of the wrist centre; one expression for both metric paths, so they round alike.
fn distance(p: [f64; 3], pd: [f64; 3]) -> f64 {
    ((0..3).map(|a| (p[a] - pd[a]).powi(2)).sum::<f64>()).sqrt()
}

/// Final kind and loss of one joint, and since when the loss stays within 10 % of it.
fn identification(t: &[f64], kind: &[f64], loss: &[f64], loss_std: &[f64]) -> (Option<IdentifiedKind>, Option<f64>, Option<f64>, Option<f64>) {
    let Some(last) = kind.iter().rposition(|&k| k != 0.0) else { return (None, None, None, None) };
    if kind[last] != IdentifiedKind::code(Some(IdentifiedKind::Loss)) {
        return (Some(IdentifiedKind::Additive), None, None, None);
    }
    let fin = loss[last];
    let within = |k: usize| kind[k] == kind[last] && (loss[k] - fin).abs() <= 0.1 * fin.abs();
    let mut first = last;
    while first > 0 && within(first - 1) {
        first -= 1;
    }
    (Some(IdentifiedKind::Loss), Some(fin), Some(loss_std[last]), Some(t[first]))
}

fn limit_violations(q: &[f64], qlim: Option<[f64; 2]>) -> LimitViolations {
    let excess: Vec<f64> = qlim.map_or_else(Vec::new, |lim| q.iter().map(|&v| range_excess(v, lim)).filter(|&x| x > 0.0).collect());
    LimitViolations { qlim, samples: excess.len(), worst_excess: excess.iter().copied().fold(0.0, f64::max) }
}

/// Time of the first sample at which a 0/1 column is 1.
fn first_alarm(t: &[f64], alarm: &[f64]) -> Option<f64> {
    alarm.iter().position(|&a| a != 0.0).map(|k| t[k])
}

fn col<const N: usize>(result: &SimResult<N>, name: &str) -> Vec<f64> {
    result.recording.column(name).unwrap_or_default()
}

/// The numbers of a run before they are named: per observer in slot order.
struct Computed {
    t_end: f64,
    tracking_rms: Vec<Vec<Option<f64>>>,
    tracking_max: Vec<Vec<Option<f64>>>,
    cartesian_rms: Vec<Option<f64>>,
    estimation_rms: Vec<Vec<Vec<Option<f64>>>>,
    torque_rms: Vec<f64>,
    torque_max: Vec<f64>,
    torque_chatter: Vec<f64>,
    torque_chatter_windows: Vec<Vec<Option<f64>>>,
    identification: Vec<IdentificationMetrics>,
    /// [observer slot][joint], by `observer::classify`.
    alarm_kind: Vec<Vec<Option<AlarmKind>>>,
    sensor_detection: SensorDetectionMetrics,
    limit_violations: Vec<LimitViolations>,
    time_scaling: Option<TimeScalingMetrics>,
}

/// The first time a joint's recorded channel code is not 0, and the last code that was not.
fn reconstruction(t: &[f64], code: &[f64]) -> (Option<f64>, Option<ReconstructedChannel>) {
    let first = t.iter().zip(code).find(|(_, &c)| c != 0.0).map(|(&t, _)| t);
    (first, code.iter().rev().find(|&&c| c != 0.0).and_then(|&c| ReconstructedChannel::from_code(c)))
}

/// How long after an observer alarm a sensor alarm still labels it `sensor`: the window W.
fn sensor_grace(scenario: &Scenario) -> f64 {
    let h = scenario.timing.sample_period;
    ConsistencyParams::<1>::intervals(scenario.detection.sensor_window, h) as f64 * h
}

fn assemble<const N: usize>(run: &RunSpec, scenario: &Scenario, stop: &Option<StopReason>, detected: &[(&'static str, DetectionSummary<N>)], c: Computed) -> RunMetrics {
    let mut estimation_rms = BTreeMap::new();
    let mut detection = BTreeMap::new();
    let mut identification = BTreeMap::new();
    for ((((name, summary), est), id), kind) in detected.iter().zip(c.estimation_rms).zip(c.identification).zip(c.alarm_kind) {
        estimation_rms.insert(name.to_string(), est);
        identification.insert(name.to_string(), id);
        detection.insert(name.to_string(), DetectionMetrics { time: summary.detection_time.to_vec(), false_alarms: summary.false_alarms.to_vec(), kind });
    }
    RunMetrics {
        id: run.id.clone(),
        scenario: run.scenario.clone(),
        controller: run.controller.clone(),
        observer: run.observer.clone(),
        monitors: run.monitors.clone(),
        completed: stop.is_none(),
        t_end: c.t_end,
        stop: stop.clone(),
        windows: scenario.windows.clone(),
        tracking_rms: c.tracking_rms,
        tracking_max: c.tracking_max,
        cartesian_rms: c.cartesian_rms,
        estimation_rms,
        torque_rms: c.torque_rms,
        torque_max: c.torque_max,
        torque_chatter: c.torque_chatter,
        torque_chatter_windows: c.torque_chatter_windows,
        detection,
        sensor_detection: c.sensor_detection,
        identification,
        limit_violations: c.limit_violations,
        time_scaling: c.time_scaling,
    }
}

fn identification_metrics(per: &[(Option<IdentifiedKind>, Option<f64>, Option<f64>, Option<f64>)]) -> IdentificationMetrics {
    IdentificationMetrics { kind: per.iter().map(|p| p.0).collect(), loss: per.iter().map(|p| p.1).collect(), loss_std: per.iter().map(|p| p.2).collect(), settled: per.iter().map(|p| p.3).collect() }
}

/// The metrics from a full recording, column by column: the reference that
/// [`MetricsAccumulator`] reproduces sample by sample.
pub fn compute<const N: usize>(run: &RunSpec, scenario: &Scenario, result: &SimResult<N>) -> RunMetrics {
    let t = col(result, "t");
    let wins = window_rows(&t, &scenario.windows);
    let per_window = |x: &[f64], f: &dyn Fn(&[f64]) -> f64| -> Vec<Option<f64>> { wins.iter().map(|w| w.map(|(a, b)| f(&x[a..b]))).collect() };
    let joints = |prefix: &str| -> Vec<Vec<f64>> { (1..=N).map(|i| col(result, &format!("{prefix}{i}"))).collect() };

    let e = joints("e");
    let tracking_rms = e.iter().map(|x| per_window(x, &|s| rms(s.iter().copied()))).collect();
    let tracking_max = e.iter().map(|x| per_window(x, &|s| max_abs(s.iter().copied()))).collect();

    let cart: Vec<Vec<f64>> = ["x", "y", "z", "x_d", "y_d", "z_d"].iter().map(|c| col(result, c)).collect();
    let dist: Vec<f64> = (0..t.len()).map(|k| distance([cart[0][k], cart[1][k], cart[2][k]], [cart[3][k], cart[4][k], cart[5][k]])).collect();
    let cartesian_rms = per_window(&dist, &|s| rms(s.iter().copied()));

    let sensor_alarm: Vec<Option<f64>> = joints("sensor.alarm").iter().map(|a| first_alarm(&t, a)).collect();
    let (reconstructed_at, reconstructed): (Vec<_>, Vec<_>) = match result.recording.column_index("sensor.reconstructed1") {
        Some(_) => joints("sensor.reconstructed").iter().map(|c| reconstruction(&t, c)).unzip(),
        None => (Vec::new(), Vec::new()),
    };
    // Nothing to say unless some joint was reconstructed: metrics of runs without a sensor
    // alarm read the same with the accommodation on or off.
    let (reconstructed_at, reconstructed) = if reconstructed_at.iter().any(Option::is_some) { (reconstructed_at, reconstructed) } else { (Vec::new(), Vec::new()) };
    let sensor_detection = SensorDetectionMetrics { time: sensor_alarm.clone(), residual_max: joints("sensor.residual").iter().map(|r| max_abs(r.iter().copied())).collect(), reconstructed_at, reconstructed };
    let grace = sensor_grace(scenario);
    let omega = joints("omega");
    let mut alarm_kind = Vec::new();
    let mut estimation_rms = Vec::new();
    let mut identified = Vec::new();
    for (name, _) in &result.detection {
        let (kind, loss, loss_std) = (joints(&format!("{name}.kind")), joints(&format!("{name}.loss")), joints(&format!("{name}.loss_std")));
        let per: Vec<_> = (0..N).map(|i| identification(&t, &kind[i], &loss[i], &loss_std[i])).collect();
        identified.push(identification_metrics(&per));
        let est = joints(&format!("{name}.omega_hat"));
        let err: Vec<Vec<Option<f64>>> = (0..N)
            .map(|i| {
                let d: Vec<f64> = est[i].iter().zip(&omega[i]).map(|(a, b)| a - b).collect();
                per_window(&d, &|s| rms(s.iter().copied()))
            })
            .collect();
        estimation_rms.push(err);
        alarm_kind.push(joints(&format!("{name}.alarm")).iter().enumerate().map(|(i, a)| classify(i, first_alarm(&t, a), &sensor_alarm, grace, !scenario.online.sensor_accommodation.is_off())).collect());
    }

    let time_scaling = result.recording.column_index(SCALING_COLUMNS[0].0).and_then(|_| {
        let cols: Vec<Vec<f64>> = SCALING_COLUMNS.iter().map(|(c, _)| col(result, c)).collect();
        (0..t.len()).fold(None, |m, k| Some(fold_scaling(m, t[k], std::array::from_fn(|c| cols[c][k]))))
    });
    let limit_violations = joints("q").iter().zip(result.joint_limits).map(|(q, lim)| limit_violations(q, lim)).collect();
    let tau = joints("tau");
    let torque_rms = tau.iter().map(|x| rms(x.iter().copied())).collect();
    let torque_max = tau.iter().map(|x| max_abs(x.iter().copied())).collect();
    let torque_chatter = tau.iter().map(|x| rms(x.windows(2).map(|w| w[1] - w[0]))).collect();
    let torque_chatter_windows = tau.iter().map(|x| per_window(x, &|s| rms(s.windows(2).map(|w| w[1] - w[0])))).collect();

    let c = Computed {
        t_end: t.last().copied().unwrap_or(0.0),
        tracking_rms,
        tracking_max,
        cartesian_rms,
        estimation_rms,
        torque_rms,
        torque_max,
        torque_chatter,
        torque_chatter_windows,
        alarm_kind,
        sensor_detection,
        identification: identified,
        limit_violations,
        time_scaling,
    };
    assemble(run, scenario, &result.stop, &result.detection, c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn windows_are_half_open_except_the_last() {
        let t: Vec<f64> = (0..=40).map(|k| k as f64).collect();
        let w = window_rows(&t, &[[0.0, 10.0], [10.0, 20.0], [20.0, 40.0], [50.0, 60.0]]);
        assert_eq!(w[0], Some((0, 10)));
        assert_eq!(w[1], Some((10, 20)));
        assert_eq!(w[3], None);
        let w = window_rows(&t, &[[0.0, 10.0], [20.0, 40.0]]);
        assert_eq!(w[1], Some((20, 41)));
    }

    #[test]
    fn identification_takes_the_last_kind_and_the_settling_of_the_loss() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        let kind = [0.0, 1.0, 2.0, 2.0, 2.0, 0.0];
        let loss = [0.0, 0.0, 0.2, 0.48, 0.5, 0.0];
        let std = [0.0, 0.0, 0.1, 0.02, 0.01, 0.0];
        assert_eq!(identification(&t, &kind, &loss, &std), (Some(IdentifiedKind::Loss), Some(0.5), Some(0.01), Some(3.0)));
        assert_eq!(identification(&t, &[0.0, 1.0, 1.0, 0.0, 0.0, 0.0], &loss, &std), (Some(IdentifiedKind::Additive), None, None, None));
        assert_eq!(identification(&t, &[0.0; 6], &loss, &std), (None, None, None, None));
    }

    #[test]
    fn limit_violations_count_samples_outside_and_the_worst_excess() {
        let q = [0.0, 1.2, 0.5, -0.75, -0.5, 1.0, 1.05];
        let v = limit_violations(&q, Some([-0.5, 1.0]));
        assert_eq!((v.samples, v.worst_excess), (3, 0.25));
        let none = limit_violations(&q, None);
        assert_eq!((none.qlim, none.samples, none.worst_excess), (None, 0, 0.0));
    }

    #[test]
    fn rms_and_max() {
        assert!((rms([3.0, -4.0].into_iter()) - (12.5f64).sqrt()).abs() < 1e-15);
        assert_eq!(max_abs([1.0, -7.0, 2.0].into_iter()), 7.0);
    }
}
