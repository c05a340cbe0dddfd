//! The plant's RK4 stages take sin/cos by angle addition from the sample's start (joints and
//! time signals). Checked here against the direct evaluation, written out independently: the
//! time inputs at every stage time, and a whole sample of classical RK4.

use ftc_core::fault::{Fault, FaultKind, TimeProfile, TrigSeries, TrigTerm, Uncertainty};
use ftc_core::plant::JointState;
use ftc_core::scenario::{RunSpec, Scenario};
use nalgebra::{SVector, Vector3};

fn series(offset: f64, terms: &[(f64, f64, f64)]) -> TrigSeries {
    TrigSeries { offset, terms: terms.iter().map(|&(sin, cos, omega)| TrigTerm { sin, cos, omega }).collect() }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-13 * a.abs().max(b.abs()).max(1.0)
}

/// Two additive faults (one starting after the window, so never anchored), a loss of
/// effectiveness and a three-joint disturbance with several frequencies: every slot of
/// `Uncertainty::anchor` is exercised, across the first fault's onset.
#[test]
fn time_inputs_near_the_sample_start_equal_the_direct_ones() {
    let additive = |joint, onset, signal| Fault { joint, profile: TimeProfile { onset, rate: 7.0 }, kind: FaultKind::Additive { signal } };
    let u = Uncertainty::<3> {
        faults: vec![
            additive(0, 1.0, series(0.5, &[(9.0, 0.0, 0.5), (0.0, 8.5, 3.0), (1.0, -2.0, 40.0)])),
            Fault { joint: 1, profile: TimeProfile { onset: 0.5, rate: 10.0 }, kind: FaultKind::LossOfEffectiveness { c: 0.4 } },
            additive(2, 100.0, series(0.0, &[(1.0, 1.0, 2.0)])),
        ],
        friction: None,
        disturbance: Some([series(0.2, &[(0.5, 0.1, 1.0), (0.0, 0.3, 7.0)]), series(0.0, &[]), series(-0.1, &[(2.0, 0.0, 0.25)])]),
        joint_friction: None,
    };
    assert_eq!(u.trig_terms(), 3 + 1 + 2 + 1);
    let mut anchors = vec![(f64::NAN, f64::NAN); u.trig_terms()];
    let (half, stages) = (5e-5, 20);
    for k in 0..3000 {
        let t0 = 0.999 + k as f64 * 1e-6 + (k / 100) as f64 * 0.37;
        let until = t0 + stages as f64 * half;
        u.anchor(t0, until, &mut anchors);
        for j in 0..=stages {
            let t = t0 + j as f64 * half;
            let (near, direct) = (u.time_inputs_near(t, t0, &anchors), u.time_inputs(t));
            for i in 0..3 {
                for (a, b) in [(near.acceleration[i], direct.acceleration[i]), (near.disturbance[i], direct.disturbance[i]), (near.torque_scale[i], direct.torque_scale[i])] {
                    assert!(close(a, b), "t0 {t0}, stage {j}, joint {i}: {a} vs {b}");
                }
            }
        }
    }
}

/// One sample of classical RK4 with every right-hand side evaluated directly (`sin_cos` of
/// each stage's angles and time): the plant's sample must agree to rounding, from states and
/// times across the paper's runs (faults active; friction and disturbance in paper-lumped).
#[test]
fn a_plant_sample_equals_direct_rk4() {
    for (scenario, id) in [("paper-fault", "fault-gfxtsmc"), ("paper-lumped", "lumped-gfxtsmc")] {
        let s = Scenario::builtin(scenario).unwrap();
        let spec = RunSpec::paper_runs().into_iter().find(|r| r.id == id).unwrap();
        let mut plant = s.build(&spec).unwrap().plant;
        let (h, sub) = (1e-3, 10);
        let dt = h / sub as f64;
        for k in 0..200 {
            let a = k as f64;
            let t = 0.2 * a;
            let x0 = JointState {
                q: Vector3::new((0.3 * a).sin() * 2.0, (0.7 * a).cos() - 1.0, 1.5 * (0.11 * a).sin()),
                qd: Vector3::new((0.5 * a).cos() * 3.0, 0.2 * (1.3 * a).sin(), -(0.9 * a).cos()),
            };
            let tau = Vector3::new(40.0 * (0.2 * a).sin(), -30.0 + a * 0.1, 5.0 * (0.4 * a).cos());
            let f = |t: f64, x: &JointState<3>| (x.qd, plant.acceleration(t, x, &tau));
            let mut x = x0;
            for m in 0..sub {
                let tm = t + m as f64 * dt;
                let shift = |k: &(SVector<f64, 3>, SVector<f64, 3>), c: f64| JointState { q: x.q + k.0 * c, qd: x.qd + k.1 * c };
                let k1 = f(tm, &x);
                let k2 = f(tm + 0.5 * dt, &shift(&k1, 0.5 * dt));
                let k3 = f(tm + 0.5 * dt, &shift(&k2, 0.5 * dt));
                let k4 = f(tm + dt, &shift(&k3, dt));
                x = JointState { q: x.q + (k1.0 + (k2.0 + k3.0) * 2.0 + k4.0) * (dt / 6.0), qd: x.qd + (k1.1 + (k2.1 + k3.1) * 2.0 + k4.1) * (dt / 6.0) };
            }
            let (got, qdd0) = plant.integrate_sample(t, &x0, &tau, dt, sub);
            assert_eq!(qdd0, plant.acceleration(t, &x0, &tau), "{scenario}: the first stage is the direct q''");
            for i in 0..3 {
                assert!(close(got.q[i], x.q[i]) && close(got.qd[i], x.qd[i]), "{scenario}, t {t}, joint {i}: {got:?} vs {x:?}");
            }
        }
    }
}
