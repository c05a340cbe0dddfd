//! The online block on its own and as the simulator's only controller.

use ftc_core::run::BuiltRun;
use ftc_core::metrics;
use ftc_core::observer::IdentifiedKind;
use ftc_core::online::Status;
use ftc_core::state::JointState;
use ftc_core::scenario::{RunSpec, Scenario, CONTROLLERS};
use nalgebra::Vector3;
use proptest::prelude::*;

fn spec(id: &str) -> RunSpec {
    RunSpec::paper_runs().into_iter().find(|r| r.id == id).unwrap()
}

/// Every metric of `ftc paper`, byte for byte as the golden file `golden/paper_metrics.json`
/// holds them (the metrics.json `ftc paper` writes). A change meant to move them regenerates
/// the file with `FTC_BLESS=1 cargo test -p ftc-core --test suite online::`, and the diff shows what
/// moved.
#[test]
fn paper_metrics_equal_the_golden_file() {
    #[derive(serde::Serialize)]
    struct MetricsFile {
        schema: u32,
        runs: Vec<metrics::RunMetrics>,
    }
    let runs = RunSpec::paper_runs()
        .iter()
        .map(|run| {
            let s = Scenario::builtin(&run.scenario).unwrap();
            let result = BuiltRun::akb(&s, run).unwrap().simulate();
            metrics::compute(run, &s, &result)
        })
        .collect();
    let text = serde_json::to_string_pretty(&MetricsFile { schema: 1, runs }).unwrap() + "\n";
    ftc_test_support::golden::assert_golden(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/paper_metrics.json"), &text);
}

/// A run of `paper-fault` with the law `controller`, driven by the FxTSOSMO when the law uses
/// a compensation, the FxTSMO watching.
fn law_run(controller: &str) -> RunSpec {
    let s = Scenario::paper_fault();
    let uses = BuiltRun::akb(&s, &RunSpec { controller: controller.into(), observer: None, ..spec("fault-gfxtsmc") }).unwrap().online.controller_uses_compensation();
    RunSpec { id: format!("fault-{controller}"), controller: controller.into(), observer: uses.then(|| "fxtsosmo".into()), ..spec("fault-gfxtsmc") }
}

/// A loop written by hand against the online block (what a robot thread or the C example
/// does) reproduces the simulator's trajectory bit for bit, for every law by name (the
/// stateful ones reset with the block).
#[test]
fn a_hand_written_loop_through_the_block_equals_the_simulator() {
    let s = Scenario::paper_fault();
    for name in CONTROLLERS {
        let run = law_run(name);
        let rec = BuiltRun::akb(&s, &run).unwrap().simulate().recording;
        let mut p = BuiltRun::akb(&s, &run).unwrap();
        let (h, sub) = (p.timing.sample_period, p.timing.plant_substeps);
        let mut x = p.x0;
        p.online.reset();
        let cols: Vec<usize> = ["q1", "q2", "q3", "tau1", "tau2", "tau3"].iter().map(|c| rec.column_index(c).unwrap()).collect();
        for k in 0..rec.rows() {
            let t = k as f64 * h;
            let tau = p.online.step(t, &x).expect("paper-fault runs without a stop");
            let row = rec.row(k);
            let got = [x.q[0], x.q[1], x.q[2], tau[0], tau[1], tau[2]];
            for (c, g) in cols.iter().zip(got) {
                assert_eq!(row[*c].to_bits(), g.to_bits(), "{name}: sample {k}, column {}", rec.columns()[*c].name);
            }
            x = p.plant.integrate_sample(t, &x, &tau, h / sub as f64, sub).0;
        }
    }
}

/// The identification's target on `paper-fault`: from 2 s after each onset on (joint 1 at
/// 10 s, joints 2 and 3 at 20 s), joint 1 reads additive, joints 2 and 3 read losses within
/// 10 % of 0.5 and 0.35, sample after sample to the end.
#[test]
fn identification_names_the_paper_faults_and_sizes_the_losses_within_two_seconds() {
    let s = Scenario::paper_fault();
    let run = spec("fault-gfxtsmc");
    let result = BuiltRun::akb(&s, &run).unwrap().simulate();
    let m = metrics::compute(&run, &s, &result);
    let rec = &result.recording;
    let h = s.timing.sample_period;
    let additive = IdentifiedKind::code(Some(IdentifiedKind::Additive));
    let loss_code = IdentifiedKind::code(Some(IdentifiedKind::Loss));
    for obs in ["fxtsosmo", "fxtsmo"] {
        let id = &m.identification[obs];
        assert_eq!(id.kind, vec![Some(IdentifiedKind::Additive), Some(IdentifiedKind::Loss), Some(IdentifiedKind::Loss)], "{obs}");
        for (j, onset, truth) in [(0, 10.0, None), (1, 20.0, Some(0.5)), (2, 20.0, Some(0.35))] {
            let kind = rec.column(&format!("{obs}.kind{}", j + 1)).unwrap();
            let loss = rec.column(&format!("{obs}.loss{}", j + 1)).unwrap();
            let from = ((onset + 2.0) / h).round() as usize;
            for k in from..rec.rows() {
                match truth {
                    None => assert_eq!(kind[k], additive, "{obs} joint {} at {} s", j + 1, k as f64 * h),
                    Some(t) => {
                        assert_eq!(kind[k], loss_code, "{obs} joint {} at {} s", j + 1, k as f64 * h);
                        assert!((loss[k] - t).abs() <= 0.1 * t, "{obs} joint {} at {} s: loss {}, true {t}", j + 1, k as f64 * h, loss[k]);
                    }
                }
            }
            if truth.is_some() {
                assert!(id.loss_std[j].unwrap() < 0.05, "{obs} joint {}: std {:?}", j + 1, id.loss_std[j]);
            }
        }
    }
}

/// The identification, per observer, of a loss `c` on `joint` (1-based) at `onset` in
/// `paper-fault` under the harmonic reference with these per-joint (cos_amp, phase), and
/// optionally measurement noise: a run drawn by `campaigns/paper-identification.toml`.
fn identify_a_drawn_loss(joints: [(f64, f64); 3], joint: usize, onset: f64, c: f64, noise: Option<u64>) -> std::collections::BTreeMap<String, metrics::IdentificationMetrics> {
    use ftc_core::fault::{Fault, FaultKind, TimeProfile};
    use ftc_core::scenario::{SensorNoise, TrajectorySpec};
    use ftc_core::trajectory::HarmonicJoint;
    let mut s = Scenario::paper_fault();
    let offsets = [-1.0, 0.0, -1.0];
    let joints = joints.iter().zip(offsets).map(|(&(cos_amp, phase), offset)| HarmonicJoint { cos_amp, sin_amp: 0.0, phase, offset }).collect();
    s.trajectory = TrajectorySpec::Harmonic { omega: 0.6283185307179586, joints };
    s.faults = vec![Fault { joint, profile: TimeProfile { onset, rate: 0.0, ramp: Some(0.0) }, kind: FaultKind::LossOfEffectiveness { c } }];
    s.noise = noise.map(|seed| SensorNoise { seed, position_std: vec![1e-4; 3], velocity_std: vec![1e-3; 3] });
    let mut run = spec("fault-gfxtsmc");
    run.monitors = vec!["fxtsmo".into(), "momentum".into()];
    let result = BuiltRun::akb(&s, &run).unwrap().simulate();
    metrics::compute(&run, &s, &result).identification
}

/// A 0.377 loss on joint 3, held still while joints 1 and 2 move (run 1545 of
/// `paper-identification`), watched by the momentum observer. Its loss fit is nearly exact
/// over the window on the steady torque; weighed by that fit's own in-window variance, each
/// next small prediction error counted heavily against the loss and the test decided
/// "additive" (so it did before the test compared summed prediction errors).
#[test]
fn a_loss_on_a_joint_at_rest_is_not_read_as_additive() {
    let joints = [(0.9718208436568632, 0.6352990941851948), (0.7353981633974482, 3.493531940776301), (0.0, 3.91928460148879)];
    let id = &identify_a_drawn_loss(joints, 3, 6.840463089185334, 0.3770596147954135, None)["momentum"];
    assert_eq!(id.kind[2], Some(IdentifiedKind::Loss), "{id:?}");
    assert!((id.loss[2].unwrap() - 0.377).abs() < 0.01, "{id:?}");
}

/// A 0.634 loss on joint 2 under measurement noise (run 1569 of `paper-identification`):
/// the torque's chatter, which the loss scales and the observers smooth, counted against the
/// loss model, and every observer decided "additive" until y and z passed the same low-pass.
#[test]
fn a_loss_under_measurement_noise_is_not_read_as_additive() {
    let joints = [(0.9889341259100427, 3.8805426621007575), (0.7353981633974482, 4.866065487815362), (0.0, 3.3775816647857297)];
    let ids = identify_a_drawn_loss(joints, 2, 6.783998536118515, 0.63440988579947, Some(15735311974527693752));
    for obs in ["fxtsosmo", "fxtsmo", "momentum"] {
        let id = &ids[obs];
        assert_eq!(id.kind[1], Some(IdentifiedKind::Loss), "{obs}: {id:?}");
        assert!((id.loss[1].unwrap() - 0.634).abs() < 0.02, "{obs}: {id:?}");
    }
}

/// The loss statistic on `paper-fault` (the driving FxTSOSMO): from 2 s after the losses at
/// 20 s, joints 2 and 3 read a loss (positive beta) more than ten standard errors from none at
/// every sample. It is a score, not a calibrated test: on the healthy arm before 10 s it reaches
/// 43-155 on this run (the observer's ripple correlated with the torque, samples far from
/// independent), so its threshold comes from a campaign's healthy runs, as the residual's does.
#[test]
fn the_loss_statistic_reads_the_paper_losses_as_significant() {
    let s = Scenario::paper_fault();
    let mut p = BuiltRun::akb(&s, &spec("fault-gfxtsmc")).unwrap();
    let (h, sub) = (p.timing.sample_period, p.timing.plant_substeps);
    let mut x = p.x0;
    p.online.reset();
    for k in 0..=30_000 {
        let t = k as f64 * h;
        let tau = p.online.step(t, &x).expect("paper-fault runs without a stop");
        let stat = p.online.observers()[0].diagnosis().loss_statistic;
        if t >= 22.0 {
            for j in [1, 2] {
                assert!(stat[j] > 10.0, "joint {} at {t} s: {}", j + 1, stat[j]);
            }
        }
        x = p.plant.integrate_sample(t, &x, &tau, h / sub as f64, sub).0;
    }
}

fn block() -> ftc_core::online::FaultTolerantController<ftc_core::robot::Puma560Akb, 3> {
    BuiltRun::akb(&Scenario::paper_fault(), &spec("fault-gfxtsmc")).unwrap().online
}

#[test]
fn a_non_finite_measurement_gets_a_status_and_the_held_torque() {
    let mut c = block();
    let x = JointState { q: Vector3::new(-0.1, 1.0, 0.1), qd: Vector3::zeros() };
    let good = c.step(0.0, &x).unwrap();
    let bad = JointState { q: Vector3::new(f64::NAN, 1.0, 0.1), ..x };
    let e = c.step(0.001, &bad).unwrap_err();
    assert_eq!((e.status, e.index), (Status::NonFiniteMeasurement, 0));
    assert_eq!(e.tau, good, "hold: the last good torque");
    let far = JointState { qd: Vector3::new(0.0, 5e3, 0.0), ..x };
    let e = c.step(0.002, &far).unwrap_err();
    assert_eq!((e.status, e.index), (Status::MeasurementOutOfRange, 1));
    // The two refused steps left the observers at 0.001: the next good measurement is served
    // again, with the observers caught up over the two samples the block did not use.
    let e = c.step(0.003, &x).unwrap_err();
    assert_eq!(e.status, Status::SamplesMissed, "a good measurement after bad ones is served again");
    assert!(e.status.torque_is_valid() && e.tau == c.output().tau);
    assert!(c.step(0.004, &x).is_ok());
}

#[test]
fn the_safe_output_can_be_zero() {
    let mut s = Scenario::paper_fault();
    s.online.bad_measurement = ftc_core::online::SafeOutput::Zero;
    let mut c = BuiltRun::akb(&s, &spec("fault-gfxtsmc")).unwrap().online;
    let x = JointState { q: Vector3::new(-0.1, 1.0, 0.1), qd: Vector3::zeros() };
    assert!(c.step(0.0, &x).unwrap().norm() > 0.0);
    let e = c.step(0.001, &JointState { qd: Vector3::new(f64::INFINITY, 0.0, 0.0), ..x }).unwrap_err();
    assert_eq!(e.tau, Vector3::zeros());
}

fn value() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -3.0..3.0f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => -1e6..1e6f64,
        1 => Just(1e300),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// Whatever the measurements, the block never panics and never outputs a non-finite torque.
    #[test]
    fn random_measurements_never_give_a_non_finite_torque(seq in prop::collection::vec(prop::array::uniform6(value()), 1..60), ctl in 0usize..CONTROLLERS.len()) {
        let run = law_run(CONTROLLERS[ctl]);
        let mut c = BuiltRun::akb(&Scenario::paper_fault(), &run).unwrap().online;
        for (k, v) in seq.iter().enumerate() {
            let x = JointState { q: Vector3::new(v[0], v[1], v[2]), qd: Vector3::new(v[3], v[4], v[5]) };
            let tau = match c.step(k as f64 * 1e-3, &x) { Ok(t) => t, Err(e) => e.tau };
            prop_assert!(tau.iter().all(|t| t.is_finite()), "sample {k}: {tau:?} from {v:?}");
            for s in c.observers() {
                prop_assert!(s.diagnosis().identification.iter().all(|j| j.loss.is_finite() && j.loss_std.is_finite()));
            }
        }
    }
}
