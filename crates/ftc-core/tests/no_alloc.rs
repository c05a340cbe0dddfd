//! The sample loop does not allocate: a counting global allocator sees the same number of
//! allocations for a 0.5 s run as for a 5 s run (10x the samples).

use ftc_core::online::Status;
use ftc_core::run::BuiltRun;
use ftc_core::scenario::{RunSpec, Scenario};
use ftc_test_support::alloc::{allocations as allocs, start_counting, CountingAllocator};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

/// The paper's run `id`, or `fault-LAW` for a law the paper does not run (no observer).
fn run_spec(id: &str) -> RunSpec {
    RunSpec::paper_runs().into_iter().find(|r| r.id == id).unwrap_or_else(|| {
        let law = id.strip_prefix("fault-").unwrap();
        RunSpec { id: id.into(), scenario: "paper-fault".into(), controller: law.into(), observer: None, monitors: vec!["fxtsmo".into()] }
    })
}

fn allocations_for(id: &str, duration: f64, limited: bool, sensor: bool) -> usize {
    let spec = run_spec(id);
    let mut s = Scenario::builtin(&spec.scenario).unwrap();
    s.timing.duration = duration;
    if limited {
        // Both limits bite from the first sample, so the saturated path runs throughout.
        s.torque_limit = Some(vec![30.0; 3]);
        s.torque_rate_limit = Some(vec![500.0; 3]);
    }
    if sensor {
        // Every kind active from 0.1 s; the dropout and the noise burst end inside the run.
        use ftc_core::fault::{SensorFault, SensorFaultKind as K};
        let kinds = [K::Bias { value: 1e-3 }, K::Stuck, K::Drift { rate: 1e-3 }, K::Scale { factor: 0.01 }, K::Dropout { duration: 0.2 }, K::VelocityNoise { std: 0.01, duration: 0.3, seed: 1 }];
        s.sensor_faults = kinds.iter().enumerate().map(|(i, &kind)| SensorFault { joint: 1 + i % 3, onset: 0.1, kind }).collect();
        // And each bad channel reconstructed.
        s.online.sensor_accommodation = ftc_core::online::SensorAccommodationMode::Reconstruct;
    }
    let mut p = BuiltRun::akb(&s, &spec).unwrap();
    let before = allocs();
    let r = p.simulate();
    let n = allocs() - before;
    assert!(r.stop.is_none());
    n
}

#[test]
fn the_sample_loop_does_not_allocate() {
    start_counting();
    let cases = [("fault-gfxtsmc", false, false), ("lumped-gfxtsmc", false, false), ("fault-nftsmc", false, false), ("fault-ctc", false, false), ("fault-gfxtsmc", true, false), ("fault-gfxtsmc", false, true)]
        .into_iter()
        .chain(["fault-smc", "fault-stsmc", "fault-asmc", "fault-tde", "fault-adrc"].map(|id| (id, false, false)));
    for (id, limited, sensor) in cases {
        let short = allocations_for(id, 0.5, limited, sensor);
        let long = allocations_for(id, 5.0, limited, sensor);
        assert_eq!(short, long, "{id}: {short} allocations for 500 samples, {long} for 5000");
        assert!(short > 0, "the counter must see the set-up allocations");
    }
}

/// The online block on its own, as a robot's control thread calls it: no allocation per step,
/// with alarms and identification active (t from 9 s to 14 s crosses joint 1's fault).
#[test]
fn an_online_step_does_not_allocate() {
    start_counting();
    let mut spec = RunSpec::paper_runs().into_iter().find(|r| r.id == "fault-gfxtsmc").unwrap();
    // The momentum observer too: its drift term is computed inside the step.
    spec.monitors.push("momentum".into());
    let mut s = Scenario::paper_fault();
    s.timing.duration = 14.0;
    let mut p = BuiltRun::akb(&s, &spec).unwrap();
    let rec = p.simulate().recording;
    let (q, qd): (Vec<Vec<f64>>, Vec<Vec<f64>>) = ((1..=3).map(|i| rec.column(&format!("q{i}")).unwrap()).collect(), (1..=3).map(|i| rec.column(&format!("qd{i}")).unwrap()).collect());
    p.online.reset();
    let before = allocs();
    for k in 9_000..14_000 {
        let x = ftc_core::state::JointState { q: nalgebra::Vector3::new(q[0][k], q[1][k], q[2][k]), qd: nalgebra::Vector3::new(qd[0][k], qd[1][k], qd[2][k]) };
        std::hint::black_box(p.online.step(k as f64 * 1e-3, &x).ok());
    }
    assert_eq!(allocs() - before, 0, "allocations in 5000 online steps");
    assert!(p.online.observers()[0].diagnosis().alarm[0], "joint 1's alarm is raised by 14 s");
    // The clock's cases neither: jitter, missed samples (the catch-up), repeated and backward
    // times, early samples, and a jump (the reset).
    let before = allocs();
    let mut statuses = [0usize; Status::ALL.len()];
    for k in 9_000..14_000 {
        let x = ftc_core::state::JointState { q: nalgebra::Vector3::new(q[0][k], q[1][k], q[2][k]), qd: nalgebra::Vector3::new(qd[0][k], qd[1][k], qd[2][k]) };
        let t = 14.0 + (k - 9_000) as f64 * 1e-3 + if k % 2 == 0 { 3e-5 } else { -4e-5 };
        let times = match k % 97 {
            0 => [f64::NAN; 3],
            1 => [t, t, t - 1e-3],
            2 => [t - 6e-4, t, f64::NAN],
            _ => [t, f64::NAN, f64::NAN],
        };
        for t in times.into_iter().filter(|t| !t.is_nan()) {
            let r = std::hint::black_box(p.online.step(t, &x));
            statuses[r.err().map_or(0, |e| e.status.code() as usize)] += 1;
        }
    }
    statuses[p.online.step(1e6, &ftc_core::state::JointState { q: nalgebra::Vector3::zeros(), qd: nalgebra::Vector3::zeros() }).unwrap_err().status.code() as usize] += 1;
    assert_eq!(allocs() - before, 0, "allocations in the clock's cases");
    for st in [Status::Ok, Status::SamplesMissed, Status::EarlySample, Status::RepeatedTimestamp, Status::BackwardTimestamp, Status::ClockJump] {
        assert!(statuses[st.code() as usize] > 0, "{st:?} never seen: {statuses:?}");
    }
}

/// A sweep's loops: metrics only, from t = 0 and continued from a shared start (the copy of
/// the start reserves the identification buffers for the whole run).
#[test]
fn the_metrics_only_loops_do_not_allocate() {
    start_counting();
    let spec = RunSpec::paper_runs().into_iter().find(|r| r.id == "fault-gfxtsmc").unwrap();
    let count = |duration: f64, shared: bool| {
        let mut s = Scenario::paper_fault();
        s.timing.duration = duration;
        let prefix = shared.then(|| BuiltRun::akb(&s, &spec).unwrap().into_prefix(&s, 200).unwrap());
        let mut p = BuiltRun::akb(&s, &spec).unwrap();
        let before = allocs();
        let m = match &prefix {
            Some(start) => p.metrics_from(start.fork().unwrap(), &spec, &s),
            None => p.simulate_metrics(&spec, &s),
        };
        assert!(m.completed);
        allocs() - before
    };
    for shared in [false, true] {
        let (short, long) = (count(0.5, shared), count(5.0, shared));
        assert_eq!(short, long, "shared start {shared}: {short} allocations for 500 samples, {long} for 5000");
    }
}

/// Four runs in lockstep (a sweep's group, plants in SIMD lanes): no allocation per sample.
#[test]
fn the_lockstep_loop_does_not_allocate() {
    start_counting();
    let lockstep = |duration: f64| {
        let spec = RunSpec::paper_runs().into_iter().find(|r| r.id == "fault-gfxtsmc").unwrap();
        let scenarios: Vec<Scenario> = (0..4)
            .map(|l| {
                let mut s = Scenario::paper_fault();
                s.timing.duration = duration;
                s.faults[0].profile.rate = 1.0 + l as f64;
                s
            })
            .collect();
        let jobs = scenarios.iter().map(|s| (BuiltRun::akb(&s, &spec).unwrap(), None, &spec, s)).collect();
        let before = allocs();
        let m = BuiltRun::metrics_lockstep(jobs);
        let n = allocs() - before;
        assert!(m.iter().all(|m| m.stop.is_none()));
        n
    };
    let (short, long) = (lockstep(0.5), lockstep(5.0));
    assert_eq!(short, long, "{short} allocations for 4 x 500 samples, {long} for 4 x 5000");
}
