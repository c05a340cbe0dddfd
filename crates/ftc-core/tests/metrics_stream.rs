//! The metrics a sweep folds sample by sample (`MetricsAccumulator`), also when its cases
//! continue from a shared start (`Prefix`), are exactly those of `metrics::compute` over the
//! full recording: compared through `{:?}`, which prints every f64 in its shortest round-trip
//! form, so one differing bit (or a None against a Some) fails.

use ftc_core::run::BuiltRun;
use ftc_core::metrics::{self, RunMetrics};
use ftc_core::scenario::{RunSpec, Scenario, SensorNoise};
use ftc_core::sweep::{apply, SweepSpec};

fn both(run: &RunSpec, s: &Scenario) -> (RunMetrics, RunMetrics) {
    let full = metrics::compute(run, s, &BuiltRun::akb(&s, run).unwrap().simulate());
    let streamed = BuiltRun::akb(&s, run).unwrap().simulate_metrics(run, s);
    (full, streamed)
}

fn assert_same(run: &RunSpec, s: &Scenario) -> RunMetrics {
    let (full, streamed) = both(run, s);
    assert_eq!(format!("{streamed:?}"), format!("{full:?}"), "{}: streamed metrics differ from the recording's", run.id);
    full
}

fn paper(id: &str) -> RunSpec {
    RunSpec::paper_runs().into_iter().find(|r| r.id == id).unwrap()
}

/// The first cases of the throughput sweep, as `ftc sweep` builds them: streamed from t = 0,
/// and continued from the start they share (its first 10 s, before joint 1's onset).
#[test]
fn sweep_cases_match_the_recording_path() {
    let spec: SweepSpec = toml::from_str(include_str!("../../../sweeps/fault-1000.toml")).unwrap();
    let base = Scenario::builtin(spec.base.as_deref().unwrap()).unwrap();
    let scenarios: Vec<Scenario> = spec.cases().unwrap()[..3].iter().map(|c| apply(&base, &spec.axes, c).unwrap()).collect();
    let until = scenarios.iter().map(|s| scenarios[0].shared_until(s).unwrap()).fold(f64::INFINITY, f64::min);
    assert_eq!(until, 10.0, "the cases differ from joint 1's onset on");
    let samples = scenarios[0].timing.samples_before(until);
    assert_eq!(samples, 9_999);
    let run0 = RunSpec { scenario: scenarios[0].name.clone(), ..RunSpec::of(&base) };
    let prefix = BuiltRun::akb(&scenarios[0], &run0).unwrap().into_prefix(&scenarios[0], samples).unwrap();
    for (k, s) in scenarios.iter().enumerate() {
        let run = RunSpec { scenario: s.name.clone(), ..RunSpec::of(&base) };
        let m = assert_same(&run, s);
        assert!(m.identification.values().any(|id| id.settled.iter().any(Option::is_some)), "case {k}: a loss is identified and settles");
        let continued = BuiltRun::akb(&s, &run).unwrap().metrics_from(prefix.fork().unwrap(), &run, s);
        assert_eq!(format!("{continued:?}"), format!("{m:?}"), "case {k}: continued from the shared start, metrics differ");
    }
}

/// Only faults may differ, and only from their onset on.
#[test]
fn runs_share_a_start_only_before_a_differing_fault() {
    let s = Scenario::paper_fault();
    assert_eq!(s.shared_until(&s), Some(f64::INFINITY));
    let mut later = s.clone();
    later.faults[2].profile.onset = 25.0;
    assert_eq!(s.shared_until(&later), Some(20.0));
    let mut gain = s.clone();
    gain.controllers.gfxtsmc.k1 += 1.0;
    assert_eq!(s.shared_until(&gain), None);
    let mut fewer = s.clone();
    fewer.faults.pop();
    assert_eq!(s.shared_until(&fewer), None);
    // Sample k's plant stages reach t_k + h: sharing stops one whole sample before 20 s.
    assert_eq!(s.timing.samples_before(20.0), 19_999);
    assert_eq!(s.timing.samples_before(f64::INFINITY), s.timing.intervals());
}

/// A continued run with measurement noise: the generator's position is part of the start.
#[test]
fn a_noisy_run_continues_exactly() {
    let run = paper("fault-gfxtsmc");
    let mut s = Scenario::paper_fault();
    s.noise = Some(SensorNoise { seed: 3, position_std: vec![1e-4; 3], velocity_std: vec![1e-3; 3] });
    let full = metrics::compute(&run, &s, &BuiltRun::akb(&s, &run).unwrap().simulate());
    let prefix = BuiltRun::akb(&s, &run).unwrap().into_prefix(&s, 5_000).unwrap();
    let continued = BuiltRun::akb(&s, &run).unwrap().metrics_from(prefix.fork().unwrap(), &run, &s);
    assert_eq!(format!("{continued:?}"), format!("{full:?}"));
}

/// Other controllers (no observer), the lumped scenario, measurement noise, and a run that
/// diverges (paper-fault-literal, about 20.5 s: its last window is cut short).
#[test]
fn other_runs_match_the_recording_path() {
    for id in ["fault-ctc", "lumped-gfxtsmc", "fault-literal-gfxtsmc"] {
        let run = paper(id);
        assert_same(&run, &Scenario::builtin(&run.scenario).unwrap());
    }
    let stopped = {
        let run = paper("fault-literal-gfxtsmc");
        both(&run, &Scenario::builtin(&run.scenario).unwrap()).0
    };
    assert!(!stopped.completed && stopped.t_end < 40.0, "the literal reading stops early");

    let run = paper("fault-gfxtsmc");
    let mut s = Scenario::paper_fault();
    s.noise = Some(SensorNoise { seed: 7, position_std: vec![1e-4; 3], velocity_std: vec![1e-3; 3] });
    assert_same(&run, &s);
}

/// A run shorter than its windows: the last window is never reached (None in both), the one
/// before it ends mid-window.
#[test]
fn unreached_windows_match_the_recording_path() {
    let run = paper("fault-gfxtsmc");
    let mut s = Scenario::paper_fault();
    s.timing.duration = 15.0;
    let m = assert_same(&run, &s);
    assert_eq!(m.cartesian_rms[2], None);
    assert!(m.cartesian_rms[1].is_some());
}

/// Torque and rate limits, an actuation delay and the joint-range count (the paper's
/// trajectory leaves the PUMA's qlim on joints 2 and 3): streamed as the recording gives them.
/// A delayed run continued from a shared start carries the commands still on their way.
#[test]
fn limited_delayed_runs_match_the_recording_path() {
    let run = paper("fault-gfxtsmc");
    let mut s = Scenario::paper_fault();
    s.torque_limit = Some(vec![60.0, 60.0, 20.0]);
    s.torque_rate_limit = Some(vec![5e3; 3]);
    let m = assert_same(&run, &s);
    assert!(m.limit_violations.iter().any(|v| v.samples > 0), "the reference leaves qlim: {:?}", m.limit_violations);
    assert!(BuiltRun::akb(&s, &run).unwrap().into_prefix(&s, 5_000).is_some());
    s.plant = Some(ftc_core::scenario::PlantMismatch { actuation_delay: 1, ..Default::default() });
    let m = assert_same(&run, &s);
    s.plant = Some(ftc_core::scenario::PlantMismatch { actuation_delay: 3, ..Default::default() });
    let m3 = assert_same(&run, &s);
    assert_ne!(format!("{m:?}"), format!("{m3:?}"), "the delay changes the run");
    let prefix = BuiltRun::akb(&s, &run).unwrap().into_prefix(&s, 5_000).unwrap();
    let continued = BuiltRun::akb(&s, &run).unwrap().metrics_from(prefix.fork().unwrap(), &run, &s);
    assert_eq!(format!("{continued:?}"), format!("{m3:?}"));
}

/// Sensor faults (a velocity-noise burst with its own generator, a dropout holding values)
/// with the paper's actuator faults: the streamed labels, sensor alarm times and residual
/// maxima equal the recording's, also when continued from a start copied inside the burst.
#[test]
fn sensor_faults_match_the_recording_path() {
    use ftc_core::fault::{SensorFault, SensorFaultKind};
    let run = paper("fault-gfxtsmc");
    let mut s = Scenario::paper_fault();
    s.sensor_faults = vec![
        SensorFault { joint: 2, onset: 4.0, kind: SensorFaultKind::VelocityNoise { std: 0.5, duration: 1.0, seed: 7 } },
        SensorFault { joint: 3, onset: 4.5, kind: SensorFaultKind::Dropout { duration: 0.2 } },
    ];
    let m = assert_same(&run, &s);
    assert!(m.sensor_detection.time[1].is_some() && m.sensor_detection.time[2].is_some(), "{:?}", m.sensor_detection);
    assert!(m.detection["fxtsosmo"].kind.iter().any(Option::is_some), "some alarm is labelled: {:?}", m.detection);
    let prefix = BuiltRun::akb(&s, &run).unwrap().into_prefix(&s, 4_600).unwrap();
    let continued = BuiltRun::akb(&s, &run).unwrap().metrics_from(prefix.fork().unwrap(), &run, &s);
    assert_eq!(format!("{continued:?}"), format!("{m:?}"));
    // The same with the accommodation on: the reconstructed channels and their times too,
    // and a copy taken while joint 3 is reconstructed from the model goes on alike.
    s.online.sensor_accommodation = ftc_core::online::SensorAccommodationMode::Reconstruct;
    let m = assert_same(&run, &s);
    assert_eq!(m.sensor_detection.reconstructed.iter().filter(|c| c.is_some()).count(), 2, "{:?}", m.sensor_detection);
    let prefix = BuiltRun::akb(&s, &run).unwrap().into_prefix(&s, 4_600).unwrap();
    let continued = BuiltRun::akb(&s, &run).unwrap().metrics_from(prefix.fork().unwrap(), &run, &s);
    assert_eq!(format!("{continued:?}"), format!("{m:?}"));
}

/// Cases in lockstep (`BuiltRun::metrics_lockstep`, plants in SIMD lanes) get, case by case,
/// the metrics each gets alone: six sweep cases continued from their shared start (a group
/// of four and one of two), and from t = 0 a group where two runs diverge mid-run (literal
/// faults, near 20 s) while the others go on, one with measurement noise, one with an
/// actuation delay.
#[test]
fn cases_in_lockstep_match_each_alone() {
    let spec: SweepSpec = toml::from_str(include_str!("../../../sweeps/fault-1000.toml")).unwrap();
    let base = Scenario::builtin(spec.base.as_deref().unwrap()).unwrap();
    let scenarios: Vec<Scenario> = spec.cases().unwrap()[..6].iter().map(|c| apply(&base, &spec.axes, c).unwrap()).collect();
    let runs: Vec<RunSpec> = scenarios.iter().map(|s| RunSpec { scenario: s.name.clone(), ..RunSpec::of(&base) }).collect();
    let prefix = BuiltRun::akb(&scenarios[0], &runs[0]).unwrap().into_prefix(&scenarios[0], scenarios[0].timing.samples_before(10.0)).unwrap();
    let jobs = scenarios.iter().zip(&runs).map(|(s, r)| (BuiltRun::akb(&s, r).unwrap(), Some(prefix.fork().unwrap()), r, s)).collect();
    let together = BuiltRun::metrics_lockstep(jobs);
    for (k, (s, r)) in scenarios.iter().zip(&runs).enumerate() {
        let alone = BuiltRun::akb(&s, r).unwrap().simulate_metrics(r, s);
        assert_eq!(format!("{:?}", together[k]), format!("{alone:?}"), "sweep case {k} in lockstep");
    }

    let literal = Scenario::paper_fault_literal();
    let mut late = literal.clone();
    late.faults[1].profile.onset = 25.0;
    let mut noisy = Scenario::paper_fault();
    noisy.noise = Some(SensorNoise { seed: 7, position_std: vec![1e-5; 3], velocity_std: vec![1e-4; 3] });
    let mut delayed = Scenario::paper_fault();
    delayed.plant = Some(ftc_core::scenario::PlantMismatch { actuation_delay: 2, ..Default::default() });
    let mixed = [literal, delayed, late, noisy];
    let runs: Vec<RunSpec> = mixed.iter().map(RunSpec::of).collect();
    let jobs = mixed.iter().zip(&runs).map(|(s, r)| (BuiltRun::akb(&s, r).unwrap(), None, r, s)).collect();
    let together = BuiltRun::metrics_lockstep(jobs);
    for (k, (s, r)) in mixed.iter().zip(&runs).enumerate() {
        let alone = BuiltRun::akb(&s, r).unwrap().simulate_metrics(r, s);
        assert_eq!(format!("{:?}", together[k]), format!("{alone:?}"), "mixed run {k} ({}) in lockstep", s.name);
    }
    assert!(together[0].stop.is_some() && together[2].stop.is_some() && together[1].stop.is_none(), "the literal runs stop, the others complete");
}
