//! The scenario's `[plant]`: a plant that differs from the controllers' model.

use ftc_core::run::BuiltRun;
use ftc_core::plant::Plant;
use ftc_core::state::JointState;
use ftc_core::robot::RobotModel;
use ftc_core::scenario::{PlantMismatch, RunSpec, Scenario};
use nalgebra::SVector;

fn ctc_run() -> RunSpec {
    RunSpec::paper_runs()
        .into_iter()
        .find(|r| r.id == "fault-ctc")
        .unwrap()
}

fn with_plant(p: PlantMismatch) -> Scenario {
    let mut s = Scenario::paper_fault();
    s.timing.duration = 2.0;
    s.plant = Some(p);
    s
}

fn column(s: &Scenario, name: &str) -> Vec<f64> {
    BuiltRun::akb(&s, &ctc_run())
        .unwrap()
        .simulate()
        .recording
        .column(name)
        .unwrap()
}

#[test]
fn a_matched_plant_section_changes_no_bit() {
    let mut plain = Scenario::paper_fault();
    plain.timing.duration = 2.0;
    let matched = with_plant(PlantMismatch {
        coulomb_velocity: 0.01,
        ..Default::default()
    });
    for c in ["e1", "e2", "e3", "tau2"] {
        let (a, b) = (column(&plain, c), column(&matched, c));
        assert!(
            a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()),
            "{c} differs"
        );
    }
}

/// Damping b and dry friction F enter the plant as `-M^-1 (b q' + F tanh(q'/v))`.
#[test]
fn joint_friction_enters_the_plant_acceleration() {
    let p = PlantMismatch {
        damping: vec![2.0, 2.0, 2.0],
        frictionloss: vec![5.0, 5.0, 5.0],
        coulomb_velocity: 0.01,
        ..Default::default()
    };
    let s = with_plant(p);
    let mut run = BuiltRun::akb(&s, &ctc_run()).unwrap();
    let x = JointState {
        q: SVector::<f64, 3>::new(0.2, -0.4, 0.7),
        qd: SVector::<f64, 3>::new(0.3, -0.02, 0.001),
    };
    let tau = SVector::<f64, 3>::new(1.0, 20.0, 3.0);
    let with = Plant::acceleration(&run.plant, 0.0, &x, &tau);
    let m = run.plant.robot.dynamics(&x.q, &x.qd).m;
    let f = SVector::<f64, 3>::from_fn(|i, _| 2.0 * x.qd[i] + 5.0 * (x.qd[i] / 0.01).tanh());
    let without = BuiltRun::akb(&Scenario::paper_fault(), &ctc_run())
        .unwrap()
        .plant
        .acceleration(0.0, &x, &tau);
    let expect = without - m.try_inverse().unwrap() * f;
    assert!((with - expect).amax() < 1e-12, "{with} vs {expect}");
    // And the run sees it: CTC's error grows with the unmodelled friction.
    // (after the initial offset has decayed)
    let e = |s: &Scenario| {
        column(s, "e2")[1000..]
            .iter()
            .map(|v| v.abs())
            .fold(0.0, f64::max)
    };
    let _ = run.simulate();
    assert!(
        e(&s)
            > 1.5
                * e(&with_plant(PlantMismatch {
                    coulomb_velocity: 0.01,
                    ..Default::default()
                }))
    );
}

#[test]
fn the_plant_gets_the_command_one_sample_late() {
    let delayed = with_plant(PlantMismatch {
        actuation_delay: 1,
        coulomb_velocity: 0.01,
        ..Default::default()
    });
    let plain = with_plant(PlantMismatch {
        coulomb_velocity: 0.01,
        ..Default::default()
    });
    let (a, b) = (column(&plain, "e1"), column(&delayed, "e1"));
    assert_eq!(
        a[0].to_bits(),
        b[0].to_bits(),
        "the first sample is before any torque acted"
    );
    assert!(
        a[1] != b[1],
        "with the delay the first interval runs on zero torque"
    );
}

#[test]
fn payload_needs_a_link_table_robot_and_bad_values_are_named() {
    let s = with_plant(PlantMismatch {
        payload: 2.0,
        coulomb_velocity: 0.01,
        ..Default::default()
    });
    let msg = BuiltRun::akb(&s, &ctc_run()).err().unwrap().to_string();
    assert!(
        msg.contains("plant.payload = 2") && msg.contains("puma560-akb-links"),
        "{msg}"
    );
    let bad = with_plant(PlantMismatch {
        damping: vec![1.0, -1.0, 0.0],
        frictionloss: vec![1.0],
        coulomb_velocity: 0.0,
        armature_error: -1.5,
        payload: f64::NAN,
        actuation_delay: 5000,
    });
    let msg = bad.validate().err().unwrap().to_string();
    for field in [
        "plant.damping[1] = -1",
        "plant.frictionloss = 1 entries",
        "plant.coulomb_velocity = 0",
        "plant.armature_error = -1.5",
        "plant.payload = NaN",
        "plant.actuation_delay = 5000",
    ] {
        assert!(msg.contains(field), "missing {field} in:\n{msg}");
    }
}

/// Armature error on the closed form: only M's diagonal grows, by e Im_i.
#[test]
fn armature_error_scales_the_closed_form_motor_inertia() {
    let s = with_plant(PlantMismatch {
        armature_error: 0.2,
        coulomb_velocity: 0.01,
        ..Default::default()
    });
    let run = BuiltRun::akb(&s, &ctc_run()).unwrap();
    let q = SVector::<f64, 3>::new(0.2, -0.4, 0.7);
    let dm = run.plant.robot.dynamics(&q, &SVector::zeros()).m
        - run.online.nominal().dynamics(&q, &SVector::zeros()).m;
    let k = ftc_core::robot::Puma560Akb::new();
    let im = [k.constants().Im1, k.constants().Im2, k.constants().Im3];
    for i in 0..3 {
        for j in 0..3 {
            let want = if i == j { 0.2 * im[i] } else { 0.0 };
            assert!(
                (dm[(i, j)] - want).abs() < 1e-12,
                "dM[{i}{j}] = {}",
                dm[(i, j)]
            );
        }
    }
}
