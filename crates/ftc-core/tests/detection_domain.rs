//! The detector in torque: on the 7-joint Panda a torque step on joint 1 shows in Omega_hat as
//! M^-1 of it on every joint M couples (most on the light wrist), and the paper's threshold in
//! rad/s^2 raises alarms there; in N m (`detection.domain = "torque"`) only joint 1 alarms on the
//! momentum observer, whose r is the fault torque itself. The FxTSOSMO's M Omega_hat leaves the
//! wrist quiet too, but its estimate's error while it converges on the step is an acceleration
//! error on every joint, and M of it alarms joints 2-4 for about a second.

use ftc_core::fault::{Fault, FaultKind, TimeProfile, TrigSeries};
use ftc_core::run::{resolve_robot, AnyRun};
use ftc_core::scenario::{DetectionDomain, RunSpec, Scenario};

fn panda_step(domain: DetectionDomain, threshold: f64) -> ftc_core::metrics::RunMetrics {
    let mut s = Scenario::builtin("panda-fault").unwrap();
    s.timing.duration = 8.0;
    s.faults = vec![Fault { joint: 1, profile: TimeProfile { onset: 4.0, rate: 0.0, ramp: Some(0.0) }, kind: FaultKind::AdditiveTorque { signal: TrigSeries { offset: 3.0, terms: vec![] } } }];
    s.detection.domain = domain;
    s.detection.threshold = vec![threshold; 7];
    s.validate().unwrap();
    let spec = RunSpec { id: "d".into(), scenario: s.name.clone(), controller: "ctc".into(), observer: None, monitors: vec!["fxtsosmo".into(), "momentum".into()] };
    let robot = resolve_robot(&s, std::path::Path::new(".")).unwrap();
    AnyRun::build(&s, &spec, &robot).unwrap().simulate(&spec, &s).metrics
}

#[test]
fn a_torque_fault_stays_on_its_joint_in_torque_and_spreads_in_acceleration() {
    let acceleration = panda_step(DetectionDomain::Acceleration, 2.0);
    let torque = panda_step(DetectionDomain::Torque, 0.5);
    assert!(acceleration.completed && torque.completed);
    for observer in ["fxtsosmo", "momentum"] {
        let (a, t) = (&acceleration.detection[observer], &torque.detection[observer]);
        // In acceleration the fault alarms healthy wrist joints; in torque it does not.
        assert!(a.false_alarms[4..].iter().any(|&n| n > 0), "{observer} in acceleration: {:?}", a.false_alarms);
        assert!(t.false_alarms[4..].iter().all(|&n| n == 0), "{observer} in torque: {:?}", t.false_alarms);
    }
    // The momentum observer in torque: joint 1 within its 20 ms time constant and the dwell,
    // no other joint at all.
    let m = &torque.detection["momentum"];
    assert!(m.time[0].is_some_and(|x| (4.0..4.1).contains(&x)), "{:?}", m.time);
    assert!(m.false_alarms.iter().all(|&n| n == 0), "{:?}", m.false_alarms);
    // The FxTSOSMO's converging estimate: joint 1 later, and joints 2-4 alarm on the way.
    let f = &torque.detection["fxtsosmo"];
    assert!(f.time[0].is_some_and(|x| (4.0..6.0).contains(&x)) && f.false_alarms[1..4].iter().any(|&n| n > 0), "{:?} {:?}", f.time, f.false_alarms);
}

#[test]
fn the_acceleration_domain_is_the_default_and_stays_out_of_scenario_files() {
    let s = Scenario::paper_fault();
    assert_eq!(s.detection.domain, DetectionDomain::Acceleration);
    assert!(!s.to_toml().contains("domain"));
    let text = s.to_toml().replace("[detection]\n", "[detection]\ndomain = \"torque\"\n");
    assert_eq!(Scenario::from_toml(&text, "t.toml").unwrap().detection.domain, DetectionDomain::Torque);
    let bad = s.to_toml().replace("[detection]\n", "[detection]\ndomain = \"force\"\n");
    let e = Scenario::from_toml(&bad, "t.toml").unwrap_err().to_string();
    assert!(e.contains("domain") && e.contains("acceleration") && e.contains("torque"), "{e}");
}

/// With the friction declared, the adaptive threshold in torque adds the healthy bound in N m:
/// a healthy arm with that friction alarms at a fixed 2 N m and not with the bound added.
#[test]
fn in_torque_the_adaptive_threshold_adds_the_bound_in_newton_metres() {
    use ftc_core::run::BuiltRun;
    use ftc_core::scenario::{PlantMismatch, ThresholdMode, UncertaintySpec};
    let mut s = Scenario::paper_fault();
    s.faults.clear();
    s.timing.duration = 12.0;
    s.detection.domain = DetectionDomain::Torque;
    s.plant = Some(PlantMismatch { damping: vec![2.0; 3], frictionloss: vec![5.0; 3], ..Default::default() });
    let spec = RunSpec { id: "healthy".into(), scenario: s.name.clone(), controller: "gfxtsmc".into(), observer: Some("fxtsosmo".into()), monitors: vec!["momentum".into()] };
    let alarms = |s: &Scenario, observer: &str| {
        let out = BuiltRun::akb(s, &spec).unwrap().simulate();
        out.detection.iter().find(|(n, _)| *n == observer).unwrap().1.false_alarms.iter().sum::<u32>()
    };
    let mut adaptive = s.clone();
    adaptive.uncertainty = Some(UncertaintySpec { damping: vec![2.0; 3], frictionloss: vec![5.0; 3], ..Default::default() });
    adaptive.detection.threshold_mode = ThresholdMode::Adaptive;
    for observer in ["fxtsosmo", "momentum"] {
        let (fixed, bounded) = (alarms(&s, observer), alarms(&adaptive, observer));
        assert!(fixed > 0 && bounded == 0, "{observer}: fixed {fixed}, adaptive {bounded}");
    }
}
