//! Sensor faults: each corrupts only the measurement, the consistency
//! residual alarms on its joint, and alarms are labelled `sensor`; the paper's actuator faults
//! stay `actuator`.

use ftc_core::run::BuiltRun;
use ftc_core::fault::{SensorFault, SensorFaultKind};
use ftc_core::metrics::{self, RunMetrics};
use ftc_core::observer::AlarmKind;
use ftc_core::scenario::{RunSpec, Scenario};
use ftc_core::sim::SimResult;

/// The six kinds with the agreed file example's parameters.
fn kinds() -> [SensorFaultKind; 6] {
    [
        SensorFaultKind::Bias { value: 0.01 },
        SensorFaultKind::Stuck,
        SensorFaultKind::Drift { rate: 0.01 },
        SensorFaultKind::Scale { factor: 0.05 },
        SensorFaultKind::Dropout { duration: 0.5 },
        SensorFaultKind::VelocityNoise { std: 0.5, duration: 1.0, seed: 7 },
    ]
}

/// paper-fault without its actuator faults, `duration` s, one sensor fault on joint 2 at 15 s.
fn sensor_scenario(kind: Option<SensorFaultKind>, duration: f64) -> Scenario {
    let mut s = Scenario::paper_fault();
    s.faults.clear();
    s.timing.duration = duration;
    s.windows = vec![[0.0, 10.0], [10.0, 15.0], [15.0, duration]];
    s.sensor_faults = kind.into_iter().map(|kind| SensorFault { joint: 2, onset: 15.0, kind }).collect();
    s
}

fn run(s: &Scenario, controller: &str) -> (SimResult<3>, RunMetrics) {
    crate::common::run_law(s, controller, false)
}

/// Measured sensor alarm time and label per joint for every kind, as in the README table.
#[test]
fn each_sensor_fault_kind_alarms_on_its_joint_and_every_alarm_is_labelled_sensor() {
    for kind in kinds() {
        let s = sensor_scenario(Some(kind), 20.0);
        let (r, m) = run(&s, "gfxtsmc");
        assert!(r.stop.is_none(), "{kind:?}: {:?}", r.stop);
        assert_online_labels_are_the_metrics(&r, &m);
        let t = m.sensor_detection.time[1].unwrap_or_else(|| panic!("{kind:?}: no sensor alarm on joint 2"));
        assert!((15.0..15.1).contains(&t), "{kind:?}: sensor alarm at {t}");
        assert_eq!((m.sensor_detection.time[0], m.sensor_detection.time[2]), (None, None), "{kind:?}: joints 1 and 3 stay consistent");
        for (name, d) in &m.detection {
            assert_eq!(d.kind[1], Some(AlarmKind::Sensor), "{kind:?} {name}");
            assert!(d.kind.iter().flatten().all(|&k| k == AlarmKind::Sensor), "{kind:?} {name}: {:?}", d.kind);
        }
    }
}

#[test]
fn the_papers_actuator_faults_are_labelled_actuator_and_never_alarm_the_sensor_monitor() {
    for controller in ["gfxtsmc", "nftsmc", "ctc"] {
        let (r, m) = run(&Scenario::paper_fault(), controller);
        assert_online_labels_are_the_metrics(&r, &m);
        assert_eq!(m.sensor_detection.time, vec![None; 3], "{controller}");
        for (name, d) in &m.detection {
            for i in 0..3 {
                assert!(d.time[i].is_some(), "{controller} {name}: joint {} detected", i + 1);
                assert_eq!(d.kind[i], Some(AlarmKind::Actuator), "{controller} {name} joint {}", i + 1);
            }
        }
    }
}

/// paper-fault with a joint-2 bias at 15 s: joint 1's additive fault (10 s) stays `actuator`;
/// the losses of joints 2-3 at 20 s come after the sensor alarm and are labelled `sensor`
/// (the rule trusts no observer alarm after a sensor fault, README).
#[test]
fn an_actuator_alarm_before_a_sensor_fault_keeps_its_label() {
    let mut s = Scenario::paper_fault();
    s.timing.duration = 22.0;
    s.windows = vec![[0.0, 10.0], [10.0, 22.0]];
    s.sensor_faults = vec![SensorFault { joint: 2, onset: 15.0, kind: SensorFaultKind::Bias { value: 0.01 } }];
    let (r, m) = run(&s, "gfxtsmc");
    assert_online_labels_are_the_metrics(&r, &m);
    assert_eq!(m.sensor_detection.time, vec![None, Some(15.0), None]);
    for (name, d) in &m.detection {
        assert!(d.time[0].is_some_and(|t| t < 11.0), "{name}: {:?}", d.time);
        assert_eq!(d.kind, vec![Some(AlarmKind::Actuator), Some(AlarmKind::Sensor), Some(AlarmKind::Sensor)], "{name}");
    }
}

/// Recorded q is the plant's true q (replaying the recorded torques on the plant gives it back
/// bit for bit), and with a bias the true error settles at minus the bias while the controller
/// drives the measured error to zero.
#[test]
fn a_biased_run_records_and_scores_the_true_state() {
    use ftc_core::plant::Plant;
    let s = sensor_scenario(Some(SensorFaultKind::Bias { value: 0.01 }), 20.0);
    let spec = RunSpec::of(&s);
    let mut p = BuiltRun::akb(&s, &spec).unwrap();
    let result = p.simulate();
    let rec = &result.recording;
    let col = |n: &str| rec.column(n).unwrap();
    let joints = |g: &str| -> Vec<Vec<f64>> { (1..=3).map(|i| col(&format!("{g}{i}"))).collect() };
    let (q, qd, tau) = (joints("q"), joints("qd"), joints("tau"));
    let v = |c: &[Vec<f64>], k: usize| nalgebra::Vector3::new(c[0][k], c[1][k], c[2][k]);
    p.plant.reset();
    let mut x = p.x0;
    let h = s.timing.sample_period;
    for k in 0..rec.rows() - 1 {
        assert_eq!((x.q, x.qd), (v(&q, k), v(&qd, k)), "sample {k}");
        x = p.plant.advance(k as f64 * h, &x, &v(&tau, k), h, s.timing.plant_substeps).0;
    }
    let (t, e2) = (col("t"), col("e2"));
    let late: Vec<f64> = t.iter().zip(&e2).filter(|(t, _)| **t >= 18.0).map(|(_, e)| *e).collect();
    let mean = late.iter().sum::<f64>() / late.len() as f64;
    assert!((mean + 0.01).abs() < 1e-3, "true e2 settles at -bias: mean {mean}");
    let m = metrics::compute(&spec, &s, &result);
    let rms = m.tracking_rms[1][2].unwrap();
    assert!(rms > 0.005, "the metrics see the true error, not the measured one: {rms}");
}

/// The agreed file form reads; a dump without sensor faults has no `[[sensor_faults]]`, and its
/// `[detection]` names the residual's defaults (so sweeps and Python can address them).
#[test]
fn the_file_form_reads_and_dumps_without_sensor_faults_keep_their_bytes() {
    let base = Scenario::paper_fault().to_toml();
    assert!(!base.contains("sensor_faults"), "no sensor faults in a dump without them");
    assert!(base.contains("sensor_window = 0.1\nsensor_threshold = 0.0001\n"), "{base}");
    let text = format!("{base}\n[[sensor_faults]]\nkind = \"bias\"\njoint = 2\nonset = 15.0\nvalue = 0.01\n\n[[sensor_faults]]\nkind = \"dropout\"\njoint = 1\nonset = 3.0\nduration = 0.5\n");
    let s = Scenario::from_toml(&text, "t.toml").unwrap();
    let want = vec![SensorFault { joint: 2, onset: 15.0, kind: SensorFaultKind::Bias { value: 0.01 } }, SensorFault { joint: 1, onset: 3.0, kind: SensorFaultKind::Dropout { duration: 0.5 } }];
    assert_eq!(s.sensor_faults, want);
    assert_eq!(Scenario::from_toml(&s.to_toml(), "t.toml").unwrap(), s);
    let bad = Scenario::from_toml(&format!("{base}\n[[sensor_faults]]\nkind = \"stuck\"\njoint = 2\nonset = 1.0\nrate = 3.0\n"), "t.toml").unwrap_err().to_string();
    assert!(bad.contains("rate"), "{bad}");
}

#[test]
fn bad_sensor_faults_and_settings_are_all_reported_at_once() {
    let mut s = sensor_scenario(None, 20.0);
    let f = |joint, onset, kind| SensorFault { joint, onset, kind };
    s.sensor_faults = vec![
        f(4, 1.0, SensorFaultKind::Bias { value: 0.01 }),
        f(2, -1.0, SensorFaultKind::Dropout { duration: -0.5 }),
        f(1, 1.0, SensorFaultKind::VelocityNoise { std: -1.0, duration: 0.0, seed: 1 }),
        f(1, 1.0, SensorFaultKind::Drift { rate: f64::NAN }),
        f(3, 1.0, SensorFaultKind::Scale { factor: -1.0 }),
    ];
    s.detection.sensor_window = 1e-4;
    s.detection.sensor_threshold = 0.0;
    let msg = s.validate().unwrap_err().to_string();
    for want in [
        "sensor_faults[0].joint = 4: must be a joint number 1..=3",
        "sensor_faults[1].onset = -1: must be a finite number >= 0",
        "sensor_faults[1].duration = -0.5: must be a finite number > 0",
        "sensor_faults[2].std = -1: must be a finite number >= 0",
        "sensor_faults[2].duration = 0: must be a finite number > 0",
        "sensor_faults[3].rate = NaN: must be finite",
        "sensor_faults[4].factor = -1: must be > -1",
        "detection.sensor_window = 0.0001: must lie in [timing.sample_period = 0.001, 10] s",
        "detection.sensor_threshold = 0: must be a finite number > 0",
    ] {
        assert!(msg.contains(want), "missing '{want}' in:\n{msg}");
    }
}

mod corruption {
    use ftc_core::fault::{SensorFault, SensorFaultKind as K, SensorFaults};
    use ftc_core::state::JointState;
    use nalgebra::Vector1;

    /// Measured (q, q') of one joint under `kind` at onset 1 s, for a true q = t, q' = 1.
    fn measure(kind: K, times: &[f64]) -> Vec<(f64, f64)> {
        let mut f = SensorFaults::<1>::new(&[SensorFault { joint: 0, onset: 1.0, kind }]);
        times.iter().map(|&t| f.corrupt(t, &JointState { q: Vector1::new(t), qd: Vector1::new(1.0) })).map(|m| (m.q[0], m.qd[0])).collect()
    }

    #[test]
    fn bias_drift_and_scale_change_the_position_from_onset_only() {
        assert_eq!(measure(K::Bias { value: 0.25 }, &[0.5, 1.0, 2.0]), vec![(0.5, 1.0), (1.25, 1.0), (2.25, 1.0)]);
        let d = measure(K::Drift { rate: 0.2 }, &[0.5, 1.0, 3.0]);
        assert_eq!((d[0], d[1]), ((0.5, 1.0), (1.0, 1.0)));
        assert!((d[2].0 - 3.4).abs() < 1e-12 && d[2].1 == 1.0, "{d:?}");
        assert_eq!(measure(K::Scale { factor: 0.5 }, &[0.5, 2.0]), vec![(0.5, 1.0), (3.0, 1.0)]);
    }

    #[test]
    fn stuck_holds_the_position_at_onset_forever() {
        assert_eq!(measure(K::Stuck, &[0.5, 1.25, 2.0, 50.0]), vec![(0.5, 1.0), (1.25, 1.0), (1.25, 1.0), (1.25, 1.0)]);
    }

    #[test]
    fn dropout_holds_both_channels_then_resumes() {
        let mut f = SensorFaults::<1>::new(&[SensorFault { joint: 0, onset: 1.0, kind: K::Dropout { duration: 0.5 } }]);
        let mut at = |t: f64| {
            let m = f.corrupt(t, &JointState { q: Vector1::new(t), qd: Vector1::new(2.0 * t) });
            (m.q[0], m.qd[0])
        };
        assert_eq!(at(0.75), (0.75, 1.5));
        assert_eq!(at(0.875), (0.875, 1.75));
        assert_eq!(at(1.0), (0.875, 1.75), "the last values before onset");
        assert_eq!(at(1.25), (0.875, 1.75));
        assert_eq!(at(1.5), (1.5, 3.0), "live again at onset + duration");
    }

    #[test]
    fn the_noise_burst_is_seeded_zero_outside_its_window_and_restarts_on_reset() {
        let kind = K::VelocityNoise { std: 0.5, duration: 1.0, seed: 7 };
        let times: Vec<f64> = (0..300).map(|k| k as f64 * 0.01).collect();
        let a = measure(kind, &times);
        assert_eq!(a, measure(kind, &times), "same seed, same burst");
        assert_ne!(a, measure(K::VelocityNoise { std: 0.5, duration: 1.0, seed: 8 }, &times));
        for (t, (q, qd)) in times.iter().zip(&a) {
            assert_eq!(*q, *t, "position untouched");
            if !(1.0..2.0).contains(t) {
                assert_eq!(*qd, 1.0, "no noise at t = {t}");
            }
        }
        let inside: Vec<f64> = a.iter().zip(&times).filter(|(_, t)| (1.0..2.0).contains(*t)).map(|((_, qd), _)| qd - 1.0).collect();
        let std = (inside.iter().map(|x| x * x).sum::<f64>() / inside.len() as f64).sqrt();
        assert!(inside.iter().all(|x| *x != 0.0) && (0.3..0.7).contains(&std), "std {std}");
        let mut f = SensorFaults::<1>::new(&[SensorFault { joint: 0, onset: 1.0, kind }]);
        let x = JointState { q: Vector1::new(0.0), qd: Vector1::new(1.0) };
        let first = f.corrupt(1.5, &x);
        let mut copy = f.clone();
        assert_eq!(copy.corrupt(1.6, &x), f.corrupt(1.6, &x), "a copy continues the same burst");
        f.reset();
        assert_eq!(f.corrupt(1.5, &x), first);
    }
}

mod residual {
    use ftc_core::observer::{ConsistencyParams, SensorConsistencyMonitor};
    use nalgebra::Vector1;
    use proptest::prelude::*;

    fn residuals(q: impl Fn(f64) -> f64, qd: impl Fn(f64) -> f64, samples: usize) -> Vec<f64> {
        let h = 1e-3;
        let mut m = SensorConsistencyMonitor::<1>::new(ConsistencyParams { window: 0.1, threshold: Vector1::new(1e-4) }, h);
        (0..samples).map(|k| k as f64 * h).map(|t| m.update(t, &Vector1::new(q(t)), &Vector1::new(qd(t)))[0]).collect()
    }

    proptest! {
        /// The trapezoid rule is exact for a linear q', so r vanishes for q of degree <= 2.
        #[test]
        fn vanishes_on_consistent_quadratics(a in -3.0..3.0f64, b in -3.0..3.0f64, c in -3.0..3.0f64) {
            let r = residuals(|t| a + b * t + c * t * t, |t| b + 2.0 * c * t, 400);
            prop_assert!(r.iter().all(|r| r.abs() < 1e-12), "{:?}", r.iter().fold(0.0f64, |m, x| m.max(x.abs())));
        }
    }

    /// For q = t^3 the residual is the trapezoid error -W h^2 q''' / 12 once the window is full.
    #[test]
    fn equals_the_trapezoid_error_on_a_cubic() {
        let r = residuals(|t| t * t * t, |t| 3.0 * t * t, 400);
        let expect = -0.1 * 1e-6 * 6.0 / 12.0;
        for v in &r[100..] {
            assert!((v - expect).abs() < 1e-12, "{v} vs {expect}");
        }
    }

    #[test]
    fn a_velocity_offset_grows_the_residual_by_the_window() {
        let r = residuals(|t| t, |t| if t >= 0.2 { 1.001 } else { 1.0 }, 400);
        assert!(r[199].abs() < 1e-12 && (r[399] + 1e-4).abs() < 1e-9, "{} {}", r[199], r[399]);
    }
}

/// The online block's label at the last sample (CSV `NAME.alarm_kind`) is the metrics' label.
fn assert_online_labels_are_the_metrics(r: &SimResult<3>, m: &RunMetrics) {
    let last = r.recording.rows() - 1;
    for (name, d) in &m.detection {
        for i in 0..3 {
            let online = r.recording.column(&format!("{name}.alarm_kind{}", i + 1)).unwrap()[last];
            assert_eq!(online, AlarmKind::code(d.kind[i]), "{name} joint {}", i + 1);
        }
    }
}
