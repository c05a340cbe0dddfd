//! Each control law against finite differences of its sliding variable, at states taken from
//! simulated closed-loop trajectories; torque finiteness for random states (property test).

use ftc_core::run::BuiltRun;
use ftc_core::control::*;
use ftc_core::math::{sat, Power};
use ftc_core::state::JointState;
use ftc_core::robot::{Puma560Akb, RobotModel};
use ftc_core::scenario::{RunSpec, Scenario};
use ftc_core::trajectory::Trajectory;
use nalgebra::Vector3;
use proptest::prelude::*;

/// States (t, x) every 50 ms along a simulated run of `paper-fault`.
fn states(controller: &str, observer: Option<&str>) -> Vec<(f64, JointState<3>)> {
    let s = Scenario::paper_fault();
    let spec = RunSpec { id: "t".into(), scenario: s.name.clone(), controller: controller.into(), observer: observer.map(Into::into), monitors: vec![] };
    let mut p = BuiltRun::akb(&s, &spec).unwrap();
    let res = p.simulate();
    assert!(res.stop.is_none());
    let rec = &res.recording;
    let idx = |n: &str| rec.column_index(n).unwrap();
    let (t, q, qd) = (idx("t"), [idx("q1"), idx("q2"), idx("q3")], [idx("qd1"), idx("qd2"), idx("qd3")]);
    (0..rec.rows())
        .step_by(50)
        .map(|k| {
            let r = rec.row(k);
            (r[t], JointState { q: Vector3::new(r[q[0]], r[q[1]], r[q[2]]), qd: Vector3::new(r[qd[0]], r[qd[1]], r[qd[2]]) })
        })
        .collect()
}

/// q_d(t) of the scenario, as the closed loop builds it.
fn paper_trajectory(s: &Scenario) -> ftc_core::trajectory::AnyTrajectory<3> {
    BuiltRun::akb(&s, &RunSpec::paper_runs()[0]).unwrap().online.trajectory().clone()
}

/// Error acceleration the torque actually produces on the exact, fault-free model.
fn closed_loop_edd(ctl: &mut dyn Controller<3>, x: &JointState<3>, r: &Reference<3>) -> Vector3<f64> {
    let robot = Puma560Akb::new();
    let d = robot.dynamics(&x.q, &x.qd);
    let tau = ctl.torque(x, r, &d, &Vector3::zeros());
    d.nominal_acceleration(&tau).unwrap() - r.qdd
}

/// d/dδ of f along the local path e + e' δ + e'' δ²/2, by central difference. The surfaces
/// are only C1 where their inner variable z (T, or e') crosses zero, so the stencil is kept
/// a thousand times narrower than the distance to that crossing (z' is z's rate); None if
/// that would make it narrower than 1e-10.
fn path_derivative(f: &dyn Fn(f64, f64) -> f64, e: f64, ed: f64, edd: f64, z: f64, z_rate: f64) -> Option<f64> {
    let d = if z_rate == 0.0 { 1e-6 } else { (1e-3 * z.abs() / z_rate.abs()).min(1e-6) };
    if d < 1e-10 {
        return None;
    }
    let at = |dl: f64| f(e + ed * dl + 0.5 * edd * dl * dl, ed + edd * dl);
    Some((at(d) - at(-d)) / (2.0 * d))
}

/// T and its rate along the path, for the GFxTSMC surface.
fn t_and_rate(p: &GfxtsmcParams, e: f64, ed: f64, edd: f64) -> (f64, f64) {
    let t = ed + p.k1 * Power::new(p.alpha).signed(e);
    (t, edd + p.k1 * p.alpha * e.abs().powf(p.alpha - 1.0) * ed)
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

#[test]
fn gfxtsmc_surface_rate_matches_finite_differences() {
    let ctl = NonsingularFixedTimeSmc::new(GfxtsmcParams::default());
    let tr = Scenario::paper_fault();
    let traj = paper_trajectory(&tr);
    let mut checked = 0;
    for (t, x) in states("gfxtsmc", Some("fxtsosmo")) {
        let r = traj.at(t);
        for i in 0..3 {
            let (e, ed) = (x.q[i] - r.q[i], x.qd[i] - r.qd[i]);
            let edd = 0.37 * (i as f64 + 1.0) - ed; // any e'' will do for the identity
            let (tv, tr) = t_and_rate(ctl.params(), e, ed, edd);
            let Some(fd) = path_derivative(&|a, b| ctl.surface(a, b).s, e, ed, edd, tv, tr) else { continue };
            let exact = ctl.surface_rate(e, ed, edd);
            assert!(close(fd, exact, 1e-5), "t={t} joint {i}: fd {fd} vs exact {exact}");
            checked += 1;
        }
    }
    assert!(checked > 2000, "{checked}");
}

/// With the exact model and exact compensation the corrected law gives
/// s' = e' (1 - (|T| / max(|T|, T_min))^(1/gam - 1)) - g R(s) (SPEC section 5).
#[test]
fn gfxtsmc_law_gives_the_designed_surface_dynamics() {
    let p = GfxtsmcParams::default();
    let mut ctl = NonsingularFixedTimeSmc::new(p);
    let s = Scenario::paper_fault();
    let traj = paper_trajectory(&s);
    let band = Power::new(1.0 / p.gam - 1.0);
    let (mut inside, mut outside) = (0, 0);
    let mut all = states("gfxtsmc", Some("fxtsosmo"));
    // Far-from-sliding states too, where |T| > T_min.
    all.extend((0..200).map(|k| {
        let a = k as f64 * 0.173;
        (a, JointState { q: Vector3::new(a.sin(), 0.5 * a.cos(), -0.3 * a.sin()), qd: Vector3::new(2.0 * a.cos(), -1.5 * a.sin(), 0.7) })
    }));
    for (t, x) in all {
        let r = traj.at(t);
        let edd = closed_loop_edd(&mut ctl, &x, &r);
        for i in 0..3 {
            let (e, ed) = (x.q[i] - r.q[i], x.qd[i] - r.qd[i]);
            let sv = ctl.surface(e, ed);
            let (tv, tr) = t_and_rate(&p, e, ed, edd[i]);
            let Some(fd) = path_derivative(&|a, b| ctl.surface(a, b).s, e, ed, edd[i], tv, tr) else { continue };
            let ratio = sv.t.abs() / sv.t.abs().max(p.t_min);
            let want = ed * (1.0 - band.abs_pow(ratio)) - sv.g * ctl.reaching(sv.s);
            assert!(close(fd, want, 2e-5), "t={t} joint {i}: s' fd {fd} vs designed {want} (T = {})", sv.t);
            if sv.t.abs() < p.t_min { inside += 1 } else { outside += 1 }
        }
    }
    assert!(inside > 100 && outside > 100, "inside {inside}, outside {outside}");
}

#[test]
fn nftsmc_law_gives_its_reaching_dynamics() {
    let p = NftsmcParams::default();
    let mut ctl = NonsingularFastTerminalSmc::new(p);
    let s = Scenario::paper_fault();
    let traj = paper_trajectory(&s);
    let pq = p.p as f64 / p.q as f64;
    let mut n = 0;
    for (t, x) in states("nftsmc", None) {
        let r = traj.at(t);
        let edd = closed_loop_edd(&mut ctl, &x, &r);
        for i in 0..3 {
            let (e, ed) = (x.q[i] - r.q[i], x.qd[i] - r.qd[i]);
            let Some(fd) = path_derivative(&|a, b| ctl.surface(a, b), e, ed, edd[i], ed, edd[i]) else { continue };
            let want = -p.k2 * pq * ed.abs().powf(pq - 1.0) * p.k * sat(ctl.surface(e, ed), p.c_s);
            assert!(close(fd, want, 1e-4), "t={t} joint {i}: {fd} vs {want}");
            n += 1;
        }
    }
    assert!(n > 2000, "{n}");
}

#[test]
fn ctc_gives_the_linear_error_dynamics() {
    let p = CtcParams::default();
    let mut ctl = ComputedTorque { p };
    let s = Scenario::paper_fault();
    let traj = paper_trajectory(&s);
    for (t, x) in states("ctc", None) {
        let r = traj.at(t);
        let edd = closed_loop_edd(&mut ctl, &x, &r);
        let want = -(x.qd - r.qd) * p.kd - (x.q - r.q) * p.kp;
        assert!((edd - want).amax() < 1e-9 * (1.0 + want.amax()), "t={t}: {edd} vs {want}");
    }
}

fn any_torque_finite(q: [f64; 3], qd: [f64; 3], e: [f64; 3], ed: [f64; 3], comp: [f64; 3]) {
    let robot = Puma560Akb::new();
    let x = JointState { q: Vector3::from(q), qd: Vector3::from(qd) };
    let r = Reference { q: x.q - Vector3::from(e), qd: x.qd - Vector3::from(ed), qdd: Vector3::new(0.3, -0.2, 0.1) };
    let d = robot.dynamics(&x.q, &x.qd);
    let c = Vector3::from(comp);
    let h = 1e-3;
    let mut laws: [Box<dyn Controller<3>>; 8] = [
        Box::new(NonsingularFixedTimeSmc::new(GfxtsmcParams::default())),
        Box::new(NonsingularFastTerminalSmc::new(NftsmcParams::default())),
        Box::new(ComputedTorque { p: CtcParams::default() }),
        Box::new(BoundaryLayerSmc { p: SmcBoundaryLayerParams::default() }),
        Box::new(SuperTwistingSmc::<3>::new(SuperTwistingParams::default(), h)),
        Box::new(AdaptiveSmc::<3>::new(AdaptiveSmcParams::default(), h)),
        Box::new(TimeDelayControl::<3>::new(&TdeParams::default(), h)),
        Box::new(Adrc::<3>::new(AdrcParams::default(), h)),
    ];
    // Twice: the stateful laws' second sample uses the state the first left.
    for l in laws.iter_mut() {
        for _ in 0..2 {
            let tau = l.torque(&x, &r, &d, &c);
            assert!(tau.iter().all(|v| v.is_finite()), "{}: tau {tau} at e {e:?} ed {ed:?}", l.name());
        }
    }
}

proptest! {
    #[test]
    fn torque_is_finite_for_random_states(
        q in prop::array::uniform3(-6.3f64..6.3), qd in prop::array::uniform3(-20.0f64..20.0),
        e in prop::array::uniform3(-3.0f64..3.0), ed in prop::array::uniform3(-50.0f64..50.0),
        comp in prop::array::uniform3(-100.0f64..100.0),
    ) {
        any_torque_finite(q, qd, e, ed, comp);
    }

    /// T = e' + k1 [e]^alpha -> 0 with e' != 0: the negative power |T|^(1-1/gam) is regularised.
    #[test]
    fn torque_is_finite_where_t_vanishes(
        q in prop::array::uniform3(-6.3f64..6.3), e in prop::array::uniform3(-2.0f64..2.0),
        tiny in prop::array::uniform3(prop::num::f64::ANY.prop_filter("finite", |v| v.is_finite() && v.abs() < 1e-300)),
    ) {
        let p = GfxtsmcParams::default();
        let pa = Power::new(p.alpha);
        // e' = -k1 [e]^alpha (+ a subnormal nudge) makes T zero or nearly so while e' != 0.
        let ed: [f64; 3] = std::array::from_fn(|i| -p.k1 * pa.signed(e[i]) + tiny[i]);
        let ctl = NonsingularFixedTimeSmc::new(p);
        for i in 0..3 {
            prop_assert!(ctl.surface(e[i], ed[i]).t.abs() < 1e-12);
        }
        any_torque_finite(q, [0.1, -0.2, 0.3], e, ed, [0.0; 3]);
    }
}

#[test]
fn torque_is_finite_at_exact_zero_t_and_zero_error() {
    any_torque_finite([0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]);
    let p = GfxtsmcParams::default();
    let e = 0.4;
    let ed = -p.k1 * Power::new(p.alpha).signed(e);
    any_torque_finite([0.1, 0.2, 0.3], [0.0; 3], [e, -e, 0.0], [ed, -ed, 0.0], [0.0; 3]);
}
