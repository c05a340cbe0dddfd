//! The sampled closed loop: determinism, the recorded Omega, clean stops with partial output.

use ftc_core::run::BuiltRun;
use ftc_core::metrics;
use ftc_core::robot::RobotModel;
use ftc_core::scenario::{RunSpec, Scenario};
use ftc_core::sim::SimResult;
use nalgebra::Vector3;

fn paper_run(id: &str) -> (RunSpec, Scenario) {
    let spec = RunSpec::paper_runs().into_iter().find(|r| r.id == id).unwrap();
    let s = Scenario::builtin(&spec.scenario).unwrap();
    (spec, s)
}

fn run(spec: &RunSpec, s: &Scenario) -> SimResult<3> {
    let mut p = BuiltRun::akb(&s, spec).unwrap();
    p.simulate()
}

#[test]
fn two_runs_give_identical_bytes() {
    let (spec, s) = paper_run("lumped-gfxtsmc");
    let (a, b) = (run(&spec, &s), run(&spec, &s));
    let bits = |r: &SimResult<3>| (0..r.recording.rows()).flat_map(|k| r.recording.row(k).iter().map(|v| v.to_bits()).collect::<Vec<_>>()).collect::<Vec<u64>>();
    assert_eq!(bits(&a), bits(&b));
    let ja = serde_json::to_string(&metrics::compute(&spec, &s, &a)).unwrap();
    let jb = serde_json::to_string(&metrics::compute(&spec, &s, &b)).unwrap();
    assert_eq!(ja, jb);
}

/// The recorded Omega against an independent evaluation of the faults of (59):
/// M^-1 (-c gamma tau) for the losses of effectiveness plus the additive joint-1 fault.
#[test]
fn recorded_omega_is_the_true_lumped_term() {
    let (spec, s) = paper_run("fault-gfxtsmc");
    let r = run(&spec, &s);
    let rec = &r.recording;
    let c = |n: &str| rec.column_index(n).unwrap();
    let robot = ftc_core::robot::Puma560Akb::new();
    let gamma = |t: f64, tf: f64| if t < tf { 0.0 } else { 1.0 - (-10.0 * (t - tf)).exp() };
    for k in (0..rec.rows()).step_by(997) {
        let row = rec.row(k);
        let t = row[c("t")];
        let q = Vector3::new(row[c("q1")], row[c("q2")], row[c("q3")]);
        let tau = Vector3::new(row[c("tau1")], row[c("tau2")], row[c("tau3")]);
        let m = robot.dynamics(&q, &Vector3::zeros()).m;
        let loss = Vector3::new(0.0, -0.5 * gamma(t, 20.0) * tau[1], -0.35 * gamma(t, 20.0) * tau[2]);
        let mut want = m.try_inverse().unwrap() * loss;
        want[0] += gamma(t, 10.0) * (9.0 * (0.5 * t).sin() + 8.5 * (0.5 * t).cos() + 12.0 * (0.5 * t).cos());
        for i in 0..3 {
            let got = row[c(&format!("omega{}", i + 1))];
            assert!((got - want[i]).abs() < 1e-9 * (1.0 + want[i].abs()), "t={t} joint {}: {got} vs {want}", i + 1);
        }
    }
}

#[test]
fn literal_fault_reading_stops_cleanly_and_keeps_what_it_computed() {
    let (spec, s) = paper_run("fault-literal-gfxtsmc");
    let r = run(&spec, &s);
    let stop = r.stop.as_ref().expect("the literal reading must diverge");
    assert!(stop.time > 20.0 && stop.time < 21.0, "stopped at {}", stop.time);
    assert!(!stop.message.is_empty() && stop.message.contains(&stop.signal));
    let rows = r.recording.rows();
    let t_last = r.recording.row(rows - 1)[0];
    assert!(rows > 20_000 && t_last <= stop.time, "{rows} rows, last at {t_last}");
    for k in 0..rows {
        assert!(r.recording.row(k).iter().all(|v| v.is_finite()), "row {k} holds a non-finite value");
    }
    let m = metrics::compute(&spec, &s, &r);
    assert!(!m.completed);
    assert!(m.tracking_rms[0][0].is_some() && m.tracking_rms[0][2].is_some());
    let json = serde_json::to_string(&m).unwrap();
    assert!(!json.contains("NaN"));
}

#[test]
fn a_state_bound_stops_a_run_with_the_signal_named() {
    let (spec, mut s) = paper_run("fault-ctc");
    s.guard.max_abs_velocity = 0.05; // the initial transient exceeds this at once
    let r = run(&spec, &s);
    let stop = r.stop.expect("bound must stop the run");
    assert!(stop.signal.starts_with("qd"), "{stop:?}");
    assert!(stop.message.contains("left the bound"), "{}", stop.message);
    assert!(r.recording.rows() >= 1);
}

#[test]
fn the_sample_count_follows_the_timing_fields() {
    let (spec, mut s) = paper_run("fault-ctc");
    s.timing.duration = 0.5;
    s.timing.sample_period = 2e-3;
    let r = run(&spec, &s);
    assert_eq!(r.recording.rows(), 251);
    assert!((r.recording.row(250)[0] - 0.5).abs() < 1e-12);
}
