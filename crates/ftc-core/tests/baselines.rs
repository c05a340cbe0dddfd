//! The five baseline laws (boundary-layer, super-twisting and adaptive SMC, TDC, ADRC) against
//! analytic special cases on a unit-mass double integrator `q'' = tau + d(t)` (N = 1, M = 1,
//! C q' + G = 0), sampled at h with tau held; then each on `paper-fault` on the PUMA 560.

use ftc_core::control::*;
use ftc_core::metrics;
use ftc_core::robot::{DynamicsTerms, Puma560Akb, RobotModel};
use ftc_core::run::BuiltRun;
use ftc_core::scenario::{RunSpec, Scenario};
use ftc_core::state::JointState;
use nalgebra::{Matrix1, Matrix3, Vector1, Vector3};

/// M = 1, C q' + G = 0.
fn unit() -> DynamicsTerms<1> {
    DynamicsTerms { m: Matrix1::identity(), bias: Vector1::zeros() }
}

/// One sample of the loop: time, q (= e, the reference being q_d = 0), q' and the held tau.
#[derive(Clone, Copy, Debug)]
struct Sample {
    t: f64,
    e: f64,
    ed: f64,
    tau: f64,
}

/// `q'' = tau + d(t)` from (e0, ed0) for `steps` samples of h with q_d = 0; `after` sees the
/// law after each sample. The plant is integrated by RK4 over 20 substeps per sample.
fn run<C: Controller<1>>(ctl: &mut C, h: f64, steps: usize, e0: f64, ed0: f64, d: &dyn Fn(f64) -> f64, after: &mut dyn FnMut(&Sample, &C)) -> Vec<Sample> {
    let r = Reference { q: Vector1::zeros(), qd: Vector1::zeros(), qdd: Vector1::zeros() };
    let (mut q, mut qd) = (e0, ed0);
    let mut out = Vec::with_capacity(steps);
    for k in 0..steps {
        let t = k as f64 * h;
        let x = JointState { q: Vector1::new(q), qd: Vector1::new(qd) };
        let tau = ctl.torque(&x, &r, &unit(), &Vector1::zeros())[0];
        let s = Sample { t, e: q, ed: qd, tau };
        after(&s, &*ctl);
        out.push(s);
        let dt = h / 20.0;
        for j in 0..20 {
            let t0 = t + j as f64 * dt;
            let f = |tt: f64, v: f64| (v, tau + d(tt));
            let (k1q, k1v) = f(t0, qd);
            let (k2q, k2v) = f(t0 + dt / 2.0, qd + dt / 2.0 * k1v);
            let (k3q, k3v) = f(t0 + dt / 2.0, qd + dt / 2.0 * k2v);
            let (k4q, k4v) = f(t0 + dt, qd + dt * k3v);
            q += dt / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
            qd += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        }
    }
    out
}

fn none<C>(_: &Sample, _: &C) {}

/// e(t) of `e'' + a1 e' + a0 e = 0` from e(0), e'(0), for real distinct, double or complex
/// roots of `s^2 + a1 s + a0`.
fn second_order(a1: f64, a0: f64, e0: f64, ed0: f64, t: f64) -> f64 {
    let disc = a1 * a1 / 4.0 - a0;
    let sig = a1 / 2.0;
    if disc > 1e-12 {
        let (p1, p2) = (-sig + disc.sqrt(), -sig - disc.sqrt());
        let b = (ed0 - p1 * e0) / (p2 - p1);
        (e0 - b) * (p1 * t).exp() + b * (p2 * t).exp()
    } else if disc < -1e-12 {
        let w = (-disc).sqrt();
        (-sig * t).exp() * (e0 * (w * t).cos() + (ed0 + sig * e0) / w * (w * t).sin())
    } else {
        (e0 + (sig * e0 + ed0) * t) * (-sig * t).exp()
    }
}

/// Largest |e_k - e(t_k)| over the samples against the analytic e(t) from sample `from`.
fn worst(samples: &[Sample], from: usize, a1: f64, a0: f64) -> f64 {
    let s0 = samples[from];
    samples[from..].iter().map(|s| (s.e - second_order(a1, a0, s0.e, s0.ed, s.t - s0.t)).abs()).fold(0.0, f64::max)
}

/// Inside the layer the law is linear: `e'' + (Lambda + K/phi) e' + (K Lambda / phi) e = 0`,
/// e = A exp(-Lambda t) + B exp(-(K/phi) t). Holding tau over h shifts a mode c exp(p t) by
/// about (|p| h / 2) |p| t exp(p t) c, at most |p| h |c| / (2 e): the tolerance is twice the
/// two modes' sum, h (Lambda |A| + (K/phi) |B|) / e, at h = 1 ms and 0.1 ms.
#[test]
fn smc_inside_the_layer_follows_the_linear_error_dynamics() {
    let p = SmcBoundaryLayerParams::default();
    let a = p.k / p.phi;
    let (e0, ed0) = (0.02, 0.1); // s0 = 0.3 < phi: inside, and s decays without leaving
    let b = -(ed0 + p.lam * e0) / (a - p.lam);
    for h in [1e-3, 1e-4] {
        let mut ctl = BoundaryLayerSmc { p };
        let samples = run(&mut ctl, h, (2.0 / h) as usize, e0, ed0, &|_| 0.0, &mut none);
        assert!(samples.iter().all(|s| (s.ed + p.lam * s.e).abs() <= p.phi), "left the layer");
        let err = worst(&samples, 0, p.lam + a, p.lam * a);
        let tol = h * (p.lam * (e0 - b).abs() + a * b.abs()) / std::f64::consts::E;
        assert!(err < tol, "h = {h}: worst |e - e_analytic| = {err:e}, tolerance {tol:e}");
    }
}

/// With `d = 20 + 10 sin(3 t)` (|d'| <= L = 30 rad/s^3, within Levant's condition for the
/// default gains) s reaches zero in finite time and stays within the sampled algorithm's
/// accuracy O(h^2) (Levant 1993): |s| <= 2 (k2 + L) h^2 from 1 s on; before, |s(0)| = 2.
/// On the surface e decays as e' = -Lambda e.
#[test]
fn super_twisting_reaches_s_zero_in_finite_time_against_a_bounded_disturbance() {
    let p = SuperTwistingParams::default();
    let l = 30.0;
    assert!(p.k2 > l && p.k1 * p.k1 >= 4.0 * l * (p.k2 + l) / (p.k2 - l));
    let h = 1e-3;
    let mut ctl = SuperTwistingSmc::<1>::new(p, h);
    let samples = run(&mut ctl, h, 5000, 0.1, 1.0, &|t| 20.0 + 10.0 * (3.0 * t).sin(), &mut none);
    let s = |x: &Sample| x.ed + p.lam * x.e;
    let tol = 2.0 * (p.k2 + l) * h * h;
    let reached = samples.iter().position(|x| s(x).abs() <= tol).expect("s never reached zero");
    assert!(samples[reached].t < 1.0, "reached at {} s", samples[reached].t);
    let worst_after = samples[1000..].iter().map(|x| s(x).abs()).fold(0.0, f64::max);
    assert!(worst_after <= tol, "|s| up to {worst_after:e} after 1 s (tolerance {tol:e})");
    // Sliding from `reached` on: e(t) = e_r exp(-Lambda (t - t_r)), within Lambda tol t.
    let r = samples[reached];
    for x in &samples[reached..] {
        let want = r.e * (-p.lam * (x.t - r.t)).exp();
        assert!((x.e - want).abs() <= tol * (x.t - r.t + h), "t = {}: e {} vs {want}", x.t, x.e);
    }
    // The integral term has taken up the disturbance: z = -d on the surface.
    // The integral term has taken up the disturbance: z = -d on the surface, but for the
    // sampled z's step k2 h and the k1 |s|^(1/2) left in v.
    let z = ctl.integral()[0];
    let d_end = 20.0 + 10.0 * (3.0 * samples[4999].t).sin();
    let z_tol = p.k2 * h + p.k1 * tol.sqrt();
    assert!((z + d_end).abs() < z_tol, "z = {z}, -d = {}, tolerance {z_tol}", -d_end);
}

/// Gain law: K rises only while |s| > eps, falls only while |s| < eps, and stays in
/// [mu, max_gain]. A constant d = 10 rad/s^2 brings |s| down to eps within 10 s with K at
/// phi |d| / eps = 100 rad/s^2 (inside the layer |s| = phi |d| / K) within 5 %; removing it
/// lets K fall only by what k_bar |s| integrates to as s decays (Plestan et al.'s law does
/// not return to mu by itself); d = 100 rad/s^2, which would need K = 1000, leaves K at
/// max_gain exactly with |s| = phi |d| / max_gain inside the layer.
#[test]
fn adaptive_gain_grows_only_above_eps_and_is_bounded() {
    let p = AdaptiveSmcParams::default();
    let h = 1e-3;
    let d = |t: f64| if t < 10.0 { 10.0 } else if t < 14.0 { 0.0 } else { 100.0 };
    let mut ctl = AdaptiveSmc::<1>::new(p, h);
    let (mut k_before, mut s_before) = (p.k0, 0.0);
    let (mut rose, mut fell) = (0, 0);
    let mut gains = Vec::new();
    // The gain a sample uses comes from the previous sample's |s|.
    let samples = run(&mut ctl, h, 20_000, 0.05, 0.0, &d, &mut |x, c| {
        let (s, k) = (std::mem::replace(&mut s_before, (x.ed + p.lam * x.e).abs()), c.gain()[0]);
        assert!((p.mu..=p.max_gain).contains(&k), "t = {}: K = {k}", x.t);
        if k > k_before && k_before > p.mu {
            assert!(s > p.eps, "t = {}: K rose with |s| = {s} <= eps", x.t);
            rose += 1;
        }
        if k < k_before {
            assert!(s < p.eps, "t = {}: K fell with |s| = {s} >= eps", x.t);
            fell += 1;
        }
        k_before = k;
        gains.push(k);
    });
    assert!(rose > 100 && fell > 100, "rose {rose}, fell {fell} samples");
    let steady = p.phi * 10.0 / p.eps;
    assert!((gains[9_999] - steady).abs() < 0.05 * steady, "K at 10 s = {}, phi |d| / eps = {steady}", gains[9_999]);
    // (From a few samples after the removal: until then |s| may still stand above eps.)
    assert!(gains[10_010..14_000].windows(2).all(|w| w[1] <= w[0]) && gains[13_999] > p.mu, "K rose or reached mu with d = 0");
    assert_eq!(gains[19_999], p.max_gain, "K at 20 s with d = 100");
    let s_end = (samples[19_999].ed + p.lam * samples[19_999].e).abs();
    assert!((s_end - p.phi * 100.0 / p.max_gain).abs() < 1e-3, "|s| = {s_end} at 20 s");
    ctl.reset();
    assert_eq!(ctl.gain()[0], p.k0, "reset restores k0");
}

/// `e'' + Kd e' + Kp e = 0` from the second sample on, whatever the constant disturbance
/// (d = 7 rad/s^2 here, 35 mrad of steady error for a law without the estimate): H_hat is
/// then exact, so the only error is that of holding tau over h, below omega_n h max|e| with
/// omega_n = Kp^(1/2) the error's natural frequency. M_bar given or taken from M (= 1) alike.
#[test]
fn tde_gives_the_linear_error_dynamics_after_one_sample() {
    for m_bar in [vec![1.0], vec![]] {
        let p = TdeParams { m_bar, ..TdeParams::default() };
        let tol = |h: f64, e: f64| p.kp.sqrt() * h * e;
        for h in [1e-3, 1e-4] {
            let mut ctl = TimeDelayControl::<1>::new(&p, h);
            let samples = run(&mut ctl, h, (3.0 / h) as usize, 0.05, -0.2, &|_| 7.0, &mut none);
            // The first sample has no delayed one: it is the CTC's torque on the model, and
            // the disturbance acts unopposed for one period.
            assert_eq!(samples[0].tau, -p.kd * -0.2 - p.kp * 0.05);
            let err = worst(&samples, 1, p.kd, p.kp);
            assert!(err < tol(h, 0.05), "h = {h}: worst {err:e}, tolerance {:e}", tol(h, 0.05));
        }
    }
}

/// `m_bar_scale` s on the unit mass: the acceleration the law obtains, u = tau + d, obeys
/// `u_k = s v_k + (1 - s) u_(k-1)` (H_hat is `(1 - s) tau_(k-1) - s d`), a pole at 1 - s, so
/// the TDC condition `|1 - s| < 1` is the whole story: s in (0, 2) tracks, s > 2 diverges at
/// the Nyquist frequency. M_bar is s times M's diagonal.
#[test]
fn tde_m_bar_scale_is_the_stability_condition_on_the_unit_mass() {
    let h = 1e-3;
    for (scale, stable) in [(0.5, true), (1.5, true), (2.2, false)] {
        let p = TdeParams { m_bar_scale: scale, ..TdeParams::default() };
        let mut ctl = TimeDelayControl::<1>::new(&p, h);
        let samples = run(&mut ctl, h, 3_000, 0.05, 0.0, &|_| 7.0, &mut none);
        assert_eq!(ctl.m_bar().map(|m| m[0]), Some(scale), "M_bar = s diag(M) = s");
        let last = samples.last().map_or(f64::NAN, |x| x.e.abs());
        if stable {
            assert!(last < 1e-4, "s = {scale}: |e(3 s)| = {last:e}");
        } else {
            assert!(!(last < 1.0), "s = {scale}: |e(3 s)| = {last:e}, expected to diverge");
        }
    }
}

/// With samples missed (the torque held two or five periods) and the interval told, H_hat
/// stays exact on the double integrator: tau = v - d at every sample after the first.
#[test]
fn tde_stays_exact_over_missed_samples_when_told_the_interval() {
    let (h, d) = (1e-3, 7.0);
    let p = TdeParams::default();
    let mut ctl = TimeDelayControl::<1>::new(&p, h);
    let r = Reference { q: Vector1::zeros(), qd: Vector1::zeros(), qdd: Vector1::zeros() };
    let (mut q, mut qd, mut t) = (0.05, -0.2, 0.0);
    for k in 0..600 {
        let dt = match k % 100 {
            37 => 2.0 * h,
            71 => 5.0 * h,
            _ => h,
        };
        if k > 0 {
            ctl.set_interval(dt);
        }
        let tau = ctl.torque(&JointState { q: Vector1::new(q), qd: Vector1::new(qd) }, &r, &unit(), &Vector1::zeros())[0];
        if k > 0 {
            let v = -p.kd * qd - p.kp * q;
            assert!((tau + d - v).abs() < 1e-9, "sample {k} (after {dt} s): tau {tau}, v - d {}", v - d);
        }
        // The next sample comes after the interval the match above gives it.
        let next = match (k + 1) % 100 {
            37 => 2.0 * h,
            71 => 5.0 * h,
            _ => h,
        };
        q += qd * next + 0.5 * (tau + d) * next * next;
        qd += (tau + d) * next;
        t += next;
    }
    assert!(t > 0.6);
}

/// The ESO's error from (q, q', 0) against a constant d obeys `(s + w_o)^3`:
/// `x3_hat - d = -d exp(-w_o t) (1 + w_o t + (w_o t)^2 / 2)`; forward Euler over h errs by
/// O(w_o h) relative (on one pole at -w_o at most w_o h / (2 e) of the mode), the tolerance
/// w_o h |d| / 4. With d = 0 the estimate stays exact but for O(h^2) a step and the error
/// obeys `(s + w_c)^2`: `e = (e0 + (w_c e0 + e0') t) exp(-w_c t)`, within w_c h |e0| / 2.
#[test]
fn adrc_eso_and_loop_follow_their_characteristic_polynomials() {
    let p = AdrcParams::default();
    let (wo, d) = (p.omega_o, 12.0);
    for h in [1e-3, 1e-4] {
        let mut ctl = Adrc::<1>::new(p, h);
        let mut worst_eso: f64 = 0.0;
        run(&mut ctl, h, (0.3 / h) as usize, 0.05, 0.1, &|_| d, &mut |x, c| {
            let t = x.t;
            let want = -d * (-wo * t).exp() * (1.0 + wo * t + 0.5 * (wo * t).powi(2));
            worst_eso = worst_eso.max((c.estimate().unwrap()[2][0] - d - want).abs());
        });
        assert!(worst_eso < wo * h * d / 4.0, "h = {h}: ESO off by {worst_eso:e}, tolerance {:e}", wo * h * d / 4.0);
        let mut ctl = Adrc::<1>::new(p, h);
        let samples = run(&mut ctl, h, (1.0 / h) as usize, 0.05, 0.1, &|_| 0.0, &mut none);
        let wc = p.omega_c;
        let err = worst(&samples, 0, 2.0 * wc, wc * wc);
        assert!(err < wc * h * 0.05 / 2.0, "h = {h}: loop off by {err:e}, tolerance {:e}", wc * h * 0.05 / 2.0);
    }
}

/// Each stateful law: a fork continues exactly as the original, and a reset gives the
/// torques of a fresh law.
#[test]
fn forks_continue_and_resets_restart_the_stateful_laws() {
    let h = 1e-3;
    let laws: [Box<dyn Controller<1>>; 4] = [
        Box::new(SuperTwistingSmc::<1>::new(SuperTwistingParams::default(), h)),
        Box::new(AdaptiveSmc::<1>::new(AdaptiveSmcParams::default(), h)),
        Box::new(TimeDelayControl::<1>::new(&TdeParams::default(), h)),
        Box::new(Adrc::<1>::new(AdrcParams::default(), h)),
    ];
    let r = Reference { q: Vector1::new(0.1), qd: Vector1::zeros(), qdd: Vector1::zeros() };
    let x = |k: usize| JointState { q: Vector1::new(0.01 * (k as f64).sin()), qd: Vector1::new(0.3 * (k as f64 * 0.7).cos()) };
    let step = |l: &mut dyn Controller<1>, k: usize| l.torque(&x(k), &r, &unit(), &Vector1::zeros())[0];
    for mut law in laws {
        let fresh: Vec<f64> = (0..50).map(|k| step(law.as_mut(), k)).collect();
        let mut fork = law.fork().unwrap();
        for k in 50..80 {
            assert_eq!(step(law.as_mut(), k).to_bits(), step(fork.as_mut(), k).to_bits(), "{}: fork differs at {k}", law.name());
        }
        law.reset();
        let again: Vec<f64> = (0..50).map(|k| step(law.as_mut(), k)).collect();
        assert_eq!(fresh, again, "{}: reset", law.name());
        assert!(fresh[49] != step(law.as_mut(), 49), "{}: the law has no state to test", law.name());
    }
}

/// Each baseline completes `paper-fault` on the PUMA 560 without a stop and with finite
/// tracking errors; the RMS over 20-40 s per joint is printed (run with --nocapture). Along
/// the TDC's run its stability condition `|| I - M^-1 M_bar || < 1` holds with M_bar the
/// diagonal of M at the first sample.
#[test]
fn every_baseline_completes_paper_fault() {
    let s = Scenario::paper_fault();
    let robot = Puma560Akb::new();
    for name in ["smc", "stsmc", "asmc", "tde", "adrc"] {
        let run = RunSpec { id: format!("fault-{name}"), scenario: s.name.clone(), controller: name.into(), observer: None, monitors: vec![] };
        let result = BuiltRun::akb(&s, &run).unwrap().simulate();
        assert!(result.stop.is_none(), "{name}: {:?}", result.stop);
        let m = metrics::compute(&run, &s, &result);
        assert!(m.completed && m.windows[2] == [20.0, 40.0]);
        let rms: Vec<f64> = m.tracking_rms.iter().map(|j| j[2].unwrap()).collect();
        assert!(rms.iter().all(|v| v.is_finite()), "{name}: {rms:?}");
        if name == "tde" {
            let rec = &result.recording;
            let q: Vec<Vec<f64>> = (1..=3).map(|i| rec.column(&format!("q{i}")).unwrap()).collect();
            let at = |k: usize| Vector3::new(q[0][k], q[1][k], q[2][k]);
            let m_bar = Matrix3::from_diagonal(&robot.dynamics(&at(0), &Vector3::zeros()).m.diagonal());
            let worst = (0..rec.rows()).step_by(10).map(|k| (Matrix3::identity() - robot.dynamics(&at(k), &Vector3::zeros()).m.try_inverse().unwrap() * m_bar).norm()).fold(0.0, f64::max);
            println!("tde: largest || I - M^-1 M_bar || (Frobenius) along the run: {worst:.3}");
            assert!(worst < 1.0, "{worst}");
        }
        println!("paper-fault {name}: tracking RMS 20-40 s, rad: {:?}", rms.iter().map(|v| format!("{v:.3e}")).collect::<Vec<_>>());
    }
}
