//! The nonlinear disturbance observer against answers known in advance: on an arm whose
//! nominal acceleration and lumped term stay constant over each sample, a constant Omega is
//! followed as Omega (1 - (1 - L h)^k) whatever the nominal acceleration does; and in the
//! paper's closed loop it detects joint 1's fault and can drive a law that subtracts it.

use ftc_core::metrics;
use ftc_core::observer::{NdoParams, NonlinearDisturbanceObserver, Observer, ObserverInput};
use ftc_core::robot::DynamicsTerms;
use ftc_core::run::BuiltRun;
use ftc_core::scenario::{RunSpec, Scenario};
use nalgebra::{Matrix2, Vector2};

#[test]
fn a_constant_lumped_term_is_followed_as_one_minus_the_sampled_exponential() {
    let (l, h) = (50.0, 1e-3);
    let omega = Vector2::new(3.0, -7.5);
    let mut obs = NonlinearDisturbanceObserver::<2>::new(NdoParams { gain: l });
    let (q, mut qd) = (Vector2::zeros(), Vector2::new(0.4, -1.0));
    obs.reset(&qd);
    let d = DynamicsTerms { m: Matrix2::identity(), bias: Vector2::zeros() };
    let mut worst: f64 = 0.0;
    for k in 0..400 {
        // Any nominal acceleration: the estimate's error does not see it.
        let a = Vector2::new((k as f64 * 0.05).sin() * 20.0, 5.0 - k as f64 * 0.02);
        let tau = a;
        obs.advance(h, &ObserverInput { q: &q, qd: &qd, tau: &tau, dynamics: &d, nominal_acceleration: &a, momentum_drift: None });
        let want = omega * (1.0 - (1.0 - l * h).powi(k));
        worst = worst.max((obs.estimate() - want).amax());
        qd += h * (a + omega);
    }
    assert!(worst < 1e-9, "estimate off its sampled law by {worst} rad/s^2");
    assert!((obs.estimate() - omega).amax() < 1e-6, "after 0.4 s (20 time constants): {}", obs.estimate());
}

/// As a monitor of the paper's GFxTSMC run: no alarm before joint 1's fault at 10 s, joint 1's
/// alarm within 0.5 s of it. Driving the boundary-layer SMC: paper-fault completes.
#[test]
fn in_the_paper_loop_it_detects_the_fault_and_can_drive_a_law() {
    let s = Scenario::paper_fault();
    let run = RunSpec { monitors: vec!["ndo".into()], ..RunSpec::paper_runs().into_iter().find(|r| r.id == "fault-gfxtsmc").unwrap() };
    let m = metrics::compute(&run, &s, &BuiltRun::akb(&s, &run).unwrap().simulate());
    let t1 = m.detection["ndo"].time[0].expect("joint 1's fault detected");
    assert!((10.0..10.5).contains(&t1) && m.detection["ndo"].false_alarms.iter().all(|&n| n == 0), "{:?}", m.detection["ndo"]);
    let run = RunSpec { id: "fault-smc-ndo".into(), controller: "smc".into(), observer: Some("ndo".into()), monitors: vec![], ..run };
    let m = metrics::compute(&run, &s, &BuiltRun::akb(&s, &run).unwrap().simulate());
    assert!(m.completed, "{:?}", m.stop);
    println!("smc driven by ndo: tracking RMS 20-40 s {:?}", m.tracking_rms.iter().map(|j| j[2]).collect::<Vec<_>>());
}
