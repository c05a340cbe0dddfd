//! Each observer's estimate converges on a known disturbance (open loop, exact sampling).

use ftc_core::observer::{FixedTimeSlidingModeObserver, FixedTimeSuperTwistingObserver, FxtsmoParams, FxtsosmoParams, Observer, ObserverInput};
use ftc_core::robot::DynamicsTerms;
use nalgebra::{Matrix1, Vector1};

/// One sample of the sliding-mode observers, which read only q' and the nominal acceleration.
fn advance(obs: &mut dyn Observer<1>, h: f64, qd: f64, a_nom: f64) {
    let (q, qd, a, tau) = (Vector1::zeros(), Vector1::new(qd), Vector1::new(a_nom), Vector1::zeros());
    let dynamics = DynamicsTerms { m: Matrix1::identity(), bias: Vector1::zeros() };
    obs.advance(h, &ObserverInput { q: &q, qd: &qd, tau: &tau, dynamics: &dynamics, nominal_acceleration: &a, momentum_drift: None });
}

/// Known lumped term: smooth, |Omega'| <= 3.2.
fn omega(t: f64) -> f64 {
    4.0 * (0.8 * t).sin() + 2.0
}

/// Velocity of x' = a_nom + Omega(t), with a_nom held over each 1 ms sample as in the closed
/// loop, integrated finely; the observer sees samples of it. Returns (t, Omega, estimate).
fn track(obs: &mut dyn Observer<1>, duration: f64) -> Vec<(f64, f64, f64)> {
    let h = 1e-3;
    let fine = 100;
    let dt = h / fine as f64;
    let mut x = 0.5;
    obs.reset(&Vector1::new(x));
    let mut out = Vec::new();
    let n = (duration / h).round() as usize;
    for k in 0..n {
        let t = k as f64 * h;
        let a_nom = (3.0 * t).sin() - 2.0 * x;
        out.push((t, omega(t), obs.estimate()[0]));
        advance(obs, h, x, a_nom);
        for m in 0..fine {
            // midpoint rule on the continuous Omega(t), a_nom held
            let tm = t + (m as f64 + 0.5) * dt;
            x += dt * (a_nom + omega(tm));
        }
    }
    out
}

/// Converged: RMS error below 5 % of the disturbance's amplitude (4 rad/s^2). With the
/// spec's held-measurement sub-stepping the FxTSOSMO settles into a limit cycle of about
/// 0.2 rad/s^2 here (RMS 0.15), the FxTSMO + LPF to RMS 0.09.
const TOLERANCE: f64 = 0.2;

fn rms_error(v: &[(f64, f64, f64)], from: f64) -> f64 {
    let tail: Vec<f64> = v.iter().filter(|r| r.0 >= from).map(|r| r.2 - r.1).collect();
    (tail.iter().map(|e| e * e).sum::<f64>() / tail.len() as f64).sqrt()
}

#[test]
fn fxtsosmo_xi_converges_to_the_disturbance() {
    let mut o = FixedTimeSuperTwistingObserver::<1>::new(FxtsosmoParams::default());
    let v = track(&mut o, 12.0);
    let err = rms_error(&v, 4.0);
    eprintln!("FxTSOSMO RMS estimation error after 4 s: {err:.4} rad/s^2");
    assert!(err < TOLERANCE, "RMS error {err}");
    // It starts far off (xi(0) = 0, Omega(0) = 2).
    assert!((v[0].2 - v[0].1).abs() > 1.9);
}

#[test]
fn fxtsmo_filtered_injection_converges_to_the_disturbance() {
    let mut o = FixedTimeSlidingModeObserver::<1>::new(FxtsmoParams::default());
    let v = track(&mut o, 12.0);
    let err = rms_error(&v, 4.0);
    eprintln!("FxTSMO + LPF RMS estimation error after 4 s: {err:.4} rad/s^2");
    assert!(err < TOLERANCE, "RMS error {err}");
}

#[test]
fn an_observer_given_the_wrong_model_does_not_converge() {
    // The same check must fail when the observer is fed a wrong nominal acceleration.
    let mut o = FixedTimeSuperTwistingObserver::<1>::new(FxtsosmoParams::default());
    let h = 1e-3;
    let mut x = 0.0;
    o.reset(&Vector1::new(x));
    let mut worst: f64 = 0.0;
    for k in 0..8000 {
        let t = k as f64 * h;
        if t > 4.0 {
            worst = worst.max((o.estimate()[0] - omega(t)).abs());
        }
        advance(&mut o, h, x, 5.0); // the plant gets 0, not 5
        x += h * omega(t + 0.5 * h);
    }
    assert!(worst > 4.0, "estimate should be off by the model error 5, was within {worst}");
}

