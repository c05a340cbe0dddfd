//! The generalized-momentum observer against answers known in advance: a constant external
//! torque on an arm whose momentum drift is zero gives r_k = tau_ext (1 - (1 - K_O h)^k), the
//! sampling of 1 - exp(-K_O t); the drift C^T q' - G is the time derivative of M q' along the
//! plant's own free motion; and in the paper's closed loop the residual follows M Omega.

use ftc_core::fault::{TrigSeries, Uncertainty};
use ftc_core::observer::{GeneralizedMomentumObserver, MomentumParams, Observer, ObserverInput};
use ftc_core::plant::{FaultyPlant, Plant};
use ftc_core::robot::{Puma560Akb, RigidBodyArm, RobotModel};
use ftc_core::run::BuiltRun;
use ftc_core::scenario::{RunSpec, Scenario};
use ftc_core::state::JointState;
use nalgebra::SVector;

/// The PUMA 560's first joint alone (the others locked): a vertical axis, so G = 0, and a
/// constant inertia, so C = 0 and the momentum drift C^T q' - G is zero.
fn one_joint() -> RigidBodyArm<1> {
    let puma = ftc_dynamics::builtin("puma560").unwrap();
    RigidBodyArm::<1>::new(&puma.lock(&[(1, 0.3), (2, -0.2), (3, 0.0), (4, 0.1), (5, 0.0)]).unwrap()).unwrap()
}

/// Steps the observer along the plant's motion under zero torque; the residual per sample.
fn residuals<R: RobotModel<N> + Clone, const N: usize>(arm: R, disturbance: [f64; N], x0: JointState<N>, gain: f64, samples: usize) -> Vec<SVector<f64, N>> {
    let u = Uncertainty { disturbance: Some(std::array::from_fn(|i| TrigSeries { offset: disturbance[i], terms: vec![] })), ..Default::default() };
    let mut plant = FaultyPlant::new(arm.clone(), u);
    let mut obs = GeneralizedMomentumObserver::<N>::new(MomentumParams { gain });
    obs.reset(&x0.qd);
    let (h, tau) = (1e-3, SVector::zeros());
    let mut x = x0;
    let mut out = Vec::with_capacity(samples);
    for k in 0..samples {
        let d = arm.dynamics(&x.q, &x.qd);
        let a = d.nominal_acceleration(&tau).unwrap();
        let drift = arm.momentum_drift(&x.q, &x.qd);
        obs.advance(h, &ObserverInput { q: &x.q, qd: &x.qd, tau: &tau, dynamics: &d, nominal_acceleration: &a, momentum_drift: Some(&drift) });
        out.push(obs.residual());
        x = plant.advance(k as f64 * h, &x, &tau, h, 10).0;
    }
    out
}

#[test]
fn a_constant_external_torque_is_followed_as_one_minus_exp() {
    let (k_o, h) = (50.0, 1e-3);
    // The plant's (1) subtracts tau_d: a disturbance of -2 N m is an external torque of +2.
    let r = residuals(one_joint(), [-2.0], JointState { q: SVector::zeros(), qd: SVector::zeros() }, k_o, 400);
    let mut worst_sampled: f64 = 0.0;
    let mut worst_continuous: f64 = 0.0;
    for (k, rk) in r.iter().enumerate() {
        let sampled = 2.0 * (1.0 - (1.0 - k_o * h).powi(k as i32));
        let continuous = 2.0 * (1.0 - (-k_o * k as f64 * h).exp());
        worst_sampled = worst_sampled.max((rk[0] - sampled).abs());
        worst_continuous = worst_continuous.max((rk[0] - continuous).abs());
    }
    // The sampled law is exact here (the drift is zero); 1 - exp(-K_O t) to first order in K_O h.
    assert!(worst_sampled < 1e-9, "residual off its sampled law by {worst_sampled} N m");
    assert!(worst_continuous < 2.0 * k_o * h, "residual off 1 - exp(-K_O t) by {worst_continuous} N m");
    assert!((r[399][0] - 2.0).abs() < 1e-6, "r after 0.4 s (20 time constants): {}", r[399][0]);
}

#[test]
fn no_external_torque_no_residual_on_a_moving_arm() {
    // The closed form, swinging from rest under gravity with zero torque: every term of the
    // drift is at work, and the plant has nothing the model lacks.
    let x0 = JointState { q: SVector::from([0.2, -0.7, 0.9]), qd: SVector::from([0.5, -0.3, 0.8]) };
    let r = residuals(Puma560Akb::new(), [0.0; 3], x0, 50.0, 300);
    let worst = r.iter().map(|v| v.amax()).fold(0.0, f64::max);
    // What is left is the zero-order hold of the drift over a sample, O(h) of its change.
    assert!(worst < 0.05, "residual of a healthy free motion: {worst} N m");
}

#[test]
fn the_momentum_drift_is_the_derivative_of_the_momentum_along_the_motion() {
    fn check<R: RobotModel<N> + Clone, const N: usize>(arm: R, x: JointState<N>) {
        // Free motion (tau = 0, no uncertainty): p' = C^T q' - G exactly.
        let mut plant = FaultyPlant::new(arm.clone(), Uncertainty::default());
        let dt = 1e-4;
        let p = |x: &JointState<N>| arm.dynamics(&x.q, &x.qd).m * x.qd;
        let x1 = plant.advance(0.0, &x, &SVector::zeros(), dt, 20).0;
        let x2 = plant.advance(dt, &x1, &SVector::zeros(), dt, 20).0;
        let derivative = (p(&x1) * 4.0 - p(&x) * 3.0 - p(&x2)) / (2.0 * dt);
        let drift = arm.momentum_drift(&x.q, &x.qd);
        let scale = drift.amax().max(1.0);
        assert!((derivative - drift).amax() < 1e-5 * scale, "drift {drift} vs d(M q')/dt {derivative}");
    }
    check(Puma560Akb::new(), JointState { q: SVector::from([0.2, -0.7, 0.9]), qd: SVector::from([1.5, -1.3, 2.0]) });
    let puma = ftc_dynamics::builtin("puma560").unwrap();
    let six = RigidBodyArm::<6>::new(&puma).unwrap();
    check(six, JointState { q: SVector::from([0.1, 0.5, -0.3, 0.4, 0.2, -0.6]), qd: SVector::from([0.9, -1.1, 1.4, 2.0, -1.7, 1.2]) });
}

#[test]
fn in_the_paper_loop_the_momentum_residual_follows_the_faults() {
    let s = Scenario::paper_fault();
    let spec = RunSpec { id: "m".into(), scenario: s.name.clone(), controller: "gfxtsmc".into(), observer: Some("fxtsosmo".into()), monitors: vec!["fxtsmo".into(), "momentum".into()] };
    let result = BuiltRun::akb(&s, &spec).unwrap().simulate();
    let m = ftc_core::metrics::compute(&spec, &s, &result);
    assert!(m.completed);
    // Estimation RMS of Omega = M^-1 r, rad/s^2, joint by window: small before the faults, and
    // the faults' onsets are detected, with no false alarm.
    let e = &m.estimation_rms["momentum"];
    for j in 0..3 {
        assert!(e[j][0].unwrap() < 0.05, "joint {} before the faults: {:?}", j + 1, e[j]);
    }
    let d = &m.detection["momentum"];
    assert_eq!(d.false_alarms, vec![0, 0, 0]);
    let t = |j: usize| d.time[j].unwrap_or(f64::NAN);
    assert!((10.0..10.5).contains(&t(0)) && (20.0..21.0).contains(&t(1)) && (20.0..21.0).contains(&t(2)), "detection {:?}", d.time);
}
