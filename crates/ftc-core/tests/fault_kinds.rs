//! The fault kinds and profiles beyond the paper's: an additive fault in torque units enters
//! inside M^-1 exactly as an actuator's added torque, a ramp rises linearly, a step at once,
//! and a scenario file gets them right or says what is missing.

use ftc_core::fault::{Fault, FaultKind, TimeProfile, TrigSeries, Uncertainty};
use ftc_core::plant::FaultyPlant;
use ftc_core::robot::{Puma560Akb, RobotModel};
use ftc_core::scenario::Scenario;
use ftc_core::state::JointState;
use nalgebra::{SVector, Vector3};

fn plant(faults: Vec<Fault>) -> FaultyPlant<Puma560Akb, 3> {
    FaultyPlant::new(Puma560Akb::new(), Uncertainty { faults, ..Default::default() })
}

#[test]
fn an_additive_torque_fault_is_a_torque_added_at_the_joint() {
    let x = JointState { q: Vector3::new(0.3, -0.8, 1.1), qd: Vector3::new(0.4, -0.2, 0.7) };
    let tau = Vector3::new(5.0, 40.0, -3.0);
    let f = 7.5;
    let fault = Fault { joint: 1, profile: TimeProfile { onset: 1.0, rate: 0.0, ramp: Some(2.0) }, kind: FaultKind::AdditiveTorque { signal: TrigSeries { offset: f, terms: vec![] } } };
    let with = plant(vec![fault]);
    let without = plant(vec![]);
    // Half-way up the ramp (gamma = 0.5) the arm moves as under tau + 0.5 f on joint 2.
    let shifted = tau + Vector3::new(0.0, 0.5 * f, 0.0);
    let a = with.acceleration(2.0, &x, &tau);
    let b = without.acceleration(2.0, &x, &shifted);
    assert!((a - b).amax() < 1e-12, "{a} vs {b}");
    // And it is M^-1 of that torque, nothing else.
    let m = Puma560Akb::new().dynamics(&x.q, &x.qd).m;
    let delta = m.try_inverse().unwrap() * Vector3::new(0.0, 0.5 * f, 0.0);
    assert!((a - without.acceleration(2.0, &x, &tau) - delta).amax() < 1e-12);
    // Before the onset nothing; after the ramp the whole torque.
    assert_eq!(with.acceleration(0.5, &x, &tau), without.acceleration(0.5, &x, &tau));
    let full = without.acceleration(5.0, &x, &(tau + Vector3::new(0.0, f, 0.0)));
    assert!((with.acceleration(5.0, &x, &tau) - full).amax() < 1e-12);
}

#[test]
fn a_step_acts_from_its_onset_sample() {
    let step = TimeProfile { onset: 3.0, rate: 0.0, ramp: Some(0.0) };
    assert_eq!((step.gamma(2.999_999), step.gamma(3.0)), (0.0, 1.0));
    let fault = Fault { joint: 0, profile: step, kind: FaultKind::LossOfEffectiveness { c: 0.4 } };
    let x = JointState { q: SVector::zeros(), qd: SVector::zeros() };
    let tau = Vector3::new(10.0, 0.0, 0.0);
    let a = plant(vec![fault]).acceleration(3.0, &x, &tau);
    let b = plant(vec![]).acceleration(3.0, &x, &(tau * 0.6));
    assert!((a - b).amax() < 1e-12);
}

fn with_fault(table: &str) -> Result<Scenario, String> {
    let base = Scenario::paper_fault().to_toml();
    let start = base.find("[[faults]]").unwrap();
    let end = base[start..].find("\n[observers").map_or(base.len(), |e| start + e + 1);
    let text = format!("{}{table}\n{}", &base[..start], &base[end..]);
    Scenario::from_toml(&text, "s.toml").map_err(|e| e.to_string()).and_then(|s| s.validate().map(|_| s).map_err(|e| e.to_string()))
}

#[test]
fn scenario_files_take_a_ramp_or_a_rate_and_say_when_neither_or_both() {
    let s = with_fault("[[faults]]\nkind = \"additive_torque\"\njoint = 2\nonset = 5.0\nramp = 0.0\nsignal = { offset = 3.0 }\n").unwrap();
    assert_eq!(s.faults[0].profile.ramp, Some(0.0));
    assert!(matches!(s.faults[0].kind, FaultKind::AdditiveTorque { .. }));
    // Written back without a rate, read again the same.
    let again = Scenario::from_toml(&s.to_toml(), "again").unwrap();
    assert_eq!(again.faults, s.faults);
    assert!(!s.to_toml().lines().any(|l| l.starts_with("rate =")), "{}", s.to_toml());
    let neither = with_fault("[[faults]]\nkind = \"loss_of_effectiveness\"\njoint = 2\nonset = 5.0\nc = 0.5\n").unwrap_err();
    assert!(neither.contains("faults[0].rate = 0: must be a finite number > 0") && neither.contains("or give ramp"), "{neither}");
    let both = with_fault("[[faults]]\nkind = \"loss_of_effectiveness\"\njoint = 2\nonset = 5.0\nrate = 10.0\nramp = 1.0\nc = 0.5\n").unwrap_err();
    assert!(both.contains("give either rate"), "{both}");
    let negative = with_fault("[[faults]]\nkind = \"loss_of_effectiveness\"\njoint = 2\nonset = 5.0\nramp = -1.0\nc = 0.5\n").unwrap_err();
    assert!(negative.contains("faults[0].ramp = -1"), "{negative}");
}

#[test]
fn the_commanded_torque_is_the_plants_own_inverse() {
    let x = JointState { q: Vector3::new(0.3, -0.8, 1.1), qd: Vector3::new(0.4, -0.2, 0.7) };
    let qdd = Vector3::new(1.5, -2.0, 0.25);
    let profile = TimeProfile { onset: 1.0, rate: 3.0, ramp: None };
    let signal = TrigSeries { offset: 2.0, terms: vec![] };
    let kinds = [
        FaultKind::Additive { signal: signal.clone() },
        FaultKind::AdditiveTorque { signal: signal.clone() },
        FaultKind::LossOfEffectiveness { c: 0.6 },
        FaultKind::LiteralTorqueProportional { c: 0.01 },
    ];
    for (joint, kind) in kinds.into_iter().enumerate().map(|(i, k)| (i % 3, k)) {
        let p = plant(vec![Fault { joint, profile, kind: kind.clone() }, Fault { joint: (joint + 1) % 3, profile, kind: FaultKind::LossOfEffectiveness { c: 0.3 } }]);
        for t in [0.5, 1.2, 4.0] {
            let tau = p.commanded_torque(t, &x, &qdd).unwrap_or_else(|| panic!("{kind:?} at {t}: no torque"));
            let back = p.acceleration(t, &x, &tau);
            assert!((back - qdd).amax() < 1e-11, "{kind:?} at {t}: {back} for {qdd}");
        }
    }
    // Without faults it is the inverse dynamics, M q'' + C q' + G.
    let d = Puma560Akb::new().dynamics(&x.q, &x.qd);
    assert!((plant(vec![]).commanded_torque(0.0, &x, &qdd).unwrap() - (d.m * qdd + d.bias)).amax() < 1e-12);
    // A total loss has no torque that moves the joint.
    let total = Fault { joint: 1, profile: TimeProfile { onset: 0.0, rate: 0.0, ramp: Some(0.0) }, kind: FaultKind::LossOfEffectiveness { c: 1.0 } };
    assert_eq!(plant(vec![total]).commanded_torque(1.0, &x, &qdd), None);
}

#[test]
fn a_path_points_torque_is_affine_in_the_path_acceleration_and_squared_speed() {
    use ftc_core::control::Reference;
    let point = Reference { q: Vector3::new(0.3, -0.8, 1.1), qd: Vector3::new(0.4, -0.2, 0.7), qdd: Vector3::new(-1.0, 0.5, 2.0) };
    let profile = TimeProfile { onset: 1.0, rate: 3.0, ramp: None };
    let p = plant(vec![
        Fault { joint: 0, profile, kind: FaultKind::Additive { signal: TrigSeries { offset: 4.0, terms: vec![] } } },
        Fault { joint: 2, profile, kind: FaultKind::LossOfEffectiveness { c: 0.35 } },
    ]);
    let t = 2.0;
    let [a, b, c] = p.path_torque_terms(t, &point).unwrap();
    for (sdd, sd) in [(0.0, 0.0), (1.0, 1.0), (-0.7, 0.4), (2.5, 1.7)] {
        let x = JointState { q: point.q, qd: point.qd * sd };
        let direct = p.commanded_torque(t, &x, &(point.qd * sdd + point.qdd * (sd * sd))).unwrap();
        let canonical = a * sdd + b * (sd * sd) + c;
        assert!((direct - canonical).amax() < 1e-10, "s'' {sdd}, s' {sd}: {direct} vs {canonical}");
    }
}
