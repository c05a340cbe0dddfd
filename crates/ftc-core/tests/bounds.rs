//! Fixed-time bounds (SPEC section 6): hand-computed defaults, exact worst cases against
//! quadrature, comparison systems simulated against their bounds, error messages.

use ftc_core::bounds::comparison::{log_space, paper_systems, Law};
use ftc_core::bounds::*;
use ftc_core::control::GfxtsmcParams;
use ftc_core::observer::{FxtsmoParams, FxtsosmoParams};
use ftc_core::scenario::Scenario;

fn close(got: f64, want: f64, tol: f64) {
    assert!((got - want).abs() <= tol, "got {got}, want {want} +- {tol}");
}

#[test]
fn sliding_phase_defaults() {
    // 1/(3 * 0.75) + 1/(3 * 0.25) = 0.444 + 1.333; exact pi 3^-0.75 3^-0.25 / sin(pi/4) = 1.481.
    let b = sliding_phase(&GfxtsmcParams::default()).unwrap();
    assert!(b.applicable);
    close(b.value.unwrap(), 16.0 / 9.0, 1e-12);
    close(b.exact_worst_case.unwrap(), std::f64::consts::PI / 3.0 * 2f64.sqrt(), 1e-12);
    close(b.value.unwrap(), 1.778, 5e-4);
    close(b.exact_worst_case.unwrap(), 1.481, 5e-4);
}

#[test]
fn fxtsmo_observer_defaults() {
    // 1/(20 * 0.25) + 1/(20 * 0.5) = 0.3; exact pi/20 / (0.75 sin(pi/3)) = 0.2418.
    let b = fxtsmo_observer(&FxtsmoParams::default()).unwrap();
    close(b.value.unwrap(), 0.3, 1e-12);
    close(b.exact_worst_case.unwrap(), std::f64::consts::PI / 20.0 / (0.75 * (std::f64::consts::PI / 3.0).sin()), 1e-12);
    close(b.exact_worst_case.unwrap(), 0.242, 5e-4);
}

#[test]
fn reaching_phase_defaults() {
    // A = 5 2^0.75, B = 5 3^-0.25 2^1.25: 2/(0.5 A) + 2/(0.5 B) = 0.4757 + 0.4427.
    let b = reaching_phase(&GfxtsmcParams::default(), 3).unwrap();
    let (a, bb) = (5.0 * 2f64.powf(0.75), 5.0 * 3f64.powf(-0.25) * 2f64.powf(1.25));
    close(b.value.unwrap(), 4.0 / a + 4.0 / bb, 1e-12);
    close(b.value.unwrap(), 0.918, 5e-4);
    // V' = -A V^0.75 - B V^1.25: exact 2 pi / sqrt(A B).
    close(b.exact_worst_case.unwrap(), 2.0 * std::f64::consts::PI / (a * bb).sqrt(), 1e-12);
    close(reaching_g_threshold(&GfxtsmcParams::default()), 34.2, 0.05);
}

#[test]
fn fxtsosmo_observer_with_the_specs_example() {
    let o = FxtsosmoParams::default();
    close(fxtsosmo_rate_limit(&o), 17.5, 0.01);
    let k = fxtsosmo_best_k(&o, 11.2).unwrap();
    close(k, 16.8, 0.01);
    let b = fxtsosmo_observer(&o, 16.8, 11.2).unwrap();
    assert!(b.applicable, "{b:?}");
    close(b.value.unwrap(), 3.46, 0.01);
    assert_eq!(b.exact_worst_case, None);
    // Hand computation: c = 1, first factor 1/30 + 2/20, second 1 + 1/(5.6 (1/28 - h/20)).
    let h = 1.0 / 20.0 + (2.0 * std::f64::consts::E / 20.0).sqrt();
    close(b.value.unwrap(), (1.0 / 30.0 + 0.1) * (1.0 + 1.0 / (5.6 * (1.0 / 28.0 - h / 20.0))), 1e-12);
}

#[test]
fn fxtsosmo_conditions_fail_with_the_onset_rate() {
    let o = FxtsosmoParams::default();
    assert_eq!(fxtsosmo_best_k(&o, 28.2), None);
    let b = fxtsosmo_observer(&o, 30.0, 28.2).unwrap();
    assert!(!b.applicable);
    assert_eq!(b.value, None);
    let failed: Vec<_> = b.conditions.iter().filter(|c| !c.holds).map(|c| c.name.as_str()).collect();
    assert_eq!(failed, ["lam1/h(lam1) > M = k + L"]);
    let b = fxtsosmo_observer(&o, 20.0, 28.2).unwrap();
    assert!(b.conditions.iter().any(|c| c.name == "k > L" && !c.holds));
}

#[test]
fn paper_fault_rates_and_bounds() {
    let s = Scenario::builtin("paper-fault").unwrap();
    let sb = ScenarioBounds::of(&s).unwrap();
    let j1 = &sb.rates[0];
    // 9 sin + 20.5 cos at 0.5 rad/s: rate 0.5 hypot(9, 20.5) = 11.19; onset r |phi(10)| = 28.15.
    close(j1.additive_smooth, 0.5 * 9f64.hypot(20.5), 1e-4);
    let phi10 = 9.0 * 5f64.sin() + 20.5 * 5f64.cos();
    close(j1.additive, 10.0 * phi10.abs(), 1e-9);
    close(j1.additive, 28.2, 0.05);
    close(j1.lower_bound, j1.additive, 1e-12);
    // Losses of effectiveness from 20 s reach every joint through M^-1: no L for any joint.
    assert!(sb.rates.iter().all(|r| r.l.is_none()));

    let t = &sb.t_o_fxtsosmo;
    assert!(!t.applicable && t.value.is_none());
    let c = t.conditions.iter().find(|c| c.name.starts_with("joint 1")).unwrap();
    assert!(!c.holds && c.detail.contains("17.5") && c.detail.contains("28.2") && c.detail.contains("11.2"), "{c:?}");

    assert!(!sb.t_r.applicable && sb.t_r.value.is_none());
    let g = sb.t_r.conditions.iter().find(|c| c.name.starts_with("g_i >= 1")).unwrap();
    assert!(!g.holds && g.detail.contains("34.2") && g.detail.contains("0.918"), "{g:?}");
    assert!(!sb.t_max.applicable && sb.t_max.value.is_none());

    close(sb.t_s.value.unwrap(), 1.778, 5e-4);
    // Omega = 0 until the first fault: the FxTSMO's start-up premise holds.
    close(sb.t_o_fxtsmo.value.unwrap(), 0.3, 1e-12);
    assert_eq!(sb.omega0, vec![0.0; 3]);
}

#[test]
fn paper_lumped_premises_are_not_checkable() {
    let sb = ScenarioBounds::of(&Scenario::builtin("paper-lumped").unwrap()).unwrap();
    assert!(sb.omega0.iter().any(|v| v.abs() > 1e-3), "{:?}", sb.omega0);
    assert!(!sb.t_o_fxtsmo.applicable);
    assert!(sb.t_o_fxtsmo.conditions.iter().any(|c| !c.holds && c.detail.starts_with("not checkable")));
    assert!(sb.t_o_fxtsosmo.conditions.iter().any(|c| c.name == "joint 1: L known in advance" && c.detail.contains("friction")));
}

#[test]
fn no_fault_scenario_gives_a_fxtsosmo_number() {
    let mut s = Scenario::builtin("paper-fault").unwrap();
    s.faults.clear();
    let sb = ScenarioBounds::of(&s).unwrap();
    assert!(sb.t_o_fxtsosmo.applicable, "{:?}", sb.t_o_fxtsosmo);
    // L = 0: k = k_min = 0.1, T -> 2 (1/30 + 0.1) (1 + tiny).
    let v = sb.t_o_fxtsosmo.value.unwrap();
    assert!(v > 0.2666 && v < 0.268, "{v}");
    // T_r still rests on g >= 1: T_max stays without a number.
    assert!(!sb.t_max.applicable);
}

#[test]
fn exact_worst_case_matches_quadrature_to_infinity() {
    let cases = [(3.0, 0.75, 3.0, 1.75), (20.0, 0.75, 20.0, 1.5), (8.41, 0.75, 9.04, 1.25), (0.7, 0.2, 40.0, 3.0), (5.0, 0.5, 5.0, 1.5)];
    for (a, p, b, r) in cases {
        let quad = lemma1_time(a, p, b, r, 0.0, f64::INFINITY);
        let exact = lemma1_exact(a, p, b, r);
        assert!((quad / exact - 1.0).abs() < 1e-10, "({a}, {p}, {b}, {r}): quadrature {quad} vs closed form {exact}");
        assert!(exact < lemma1_value(a, p, b, r));
        // T(z0) rises to the worst case as z0 grows, never above it.
        let t = |z0: f64| lemma1_time(a, p, b, r, 0.0, z0);
        assert!(t(1.0) < t(1e4) && t(1e4) < t(1e8) && t(1e8) < exact);
        assert!(exact - t(1e12) < 1e-2 * exact, "({a}, {p}, {b}, {r}): {} vs {exact}", t(1e12));
    }
    // Each bound's own exact worst case against the integral of its comparison system.
    let (g, o) = (GfxtsmcParams::default(), FxtsmoParams::default());
    let quad = |a, p, b, r| lemma1_time(a, p, b, r, 0.0, f64::INFINITY);
    let pairs = [
        (sliding_phase(&g).unwrap(), quad(g.k2, g.gam, g.k1, g.alpha)),
        (fxtsmo_observer(&o).unwrap(), quad(o.kappa1, o.g1, o.kappa2, o.g2)),
        (reaching_phase(&g, 3).unwrap(), quad(5.0 * 2f64.powf(0.75), 0.75, 5.0 * 3f64.powf(-0.25) * 2f64.powf(1.25), 1.25)),
    ];
    for (bound, q) in pairs {
        let x = bound.exact_worst_case.unwrap();
        assert!((x / q - 1.0).abs() < 1e-10, "{x} vs quadrature {q}");
    }
}

#[test]
fn simulated_settling_matches_quadrature() {
    let g = GfxtsmcParams::default();
    let (a, p, b, r) = (g.k2, g.gam, g.k1, g.alpha);
    let tol = 1e-9;
    for z0 in [1e-3, 0.5, 7.0, 1e5, 1e8] {
        let s = Law::sliding(&g).settle(z0, tol, 100.0);
        let want = lemma1_time(a, p, b, r, tol, z0);
        let got = s.time.unwrap();
        assert!((got - want).abs() < 1e-8 * want.max(1.0), "z0 = {z0}: simulated {got} vs quadrature {want}");
    }
    let asym = Law::Asymptotic { k: 3.0 }.settle(1e8, tol, 100.0).time.unwrap();
    close(asym, (1e8f64 / tol).ln() / 3.0, 1e-8);
    // (z0^(1-gam) - tol^(1-gam)) / (k (1-gam)): 133 s from 1e8, growing without bound.
    let fin = Law::FiniteTime { k: 3.0, gam: 0.75 }.settle(1e8, tol, 200.0).time.unwrap();
    close(fin, (100.0 - tol.powf(0.25)) / (3.0 * 0.25), 1e-7);
}

#[test]
fn comparison_systems_never_exceed_their_bounds() {
    let (g, o1, o2) = (GfxtsmcParams::default(), FxtsmoParams::default(), FxtsosmoParams::default());
    let systems = paper_systems(&g, &o1, &o2, 11.2, 16.8).unwrap();
    let tol = 1e-9;
    for sys in &systems {
        let times: Vec<f64> = log_space(1e-3, 1e8, 1)
            .into_iter()
            .map(|z0| {
                let s = sys.law.settle(z0, tol, sys.t_end);
                let t = s.time.unwrap_or_else(|| panic!("{} from {z0} did not settle", sys.name));
                if let Some(want) = sys.law.reference_time(z0, tol) {
                    assert!((t - want).abs() < 1e-7 * want.max(1.0), "{} from {z0}: {t} vs {want}", sys.name);
                }
                if let Some(bound) = sys.bound {
                    // The time to exactly 0 is at most the time to the tolerance plus the tail.
                    let to_zero = t + s.tail.unwrap_or(0.0);
                    assert!(to_zero <= bound, "{} from {z0}: {to_zero} > bound {bound}", sys.name);
                    if let Some(x) = sys.exact_worst_case {
                        assert!(t <= x, "{} from {z0}: {t} > exact worst case {x}", sys.name);
                    }
                }
                t
            })
            .collect();
        let rising = times.windows(2).all(|w| w[1] >= w[0] - 1e-12);
        assert!(rising, "{}: {times:?}", sys.name);
        match sys.bound {
            // Fixed time: from 1e4 to 1e8 the settling time moves by under 1 %.
            Some(_) => assert!(times[11] - times[7] < 0.01 * times[11], "{}: {times:?}", sys.name),
            // The others keep growing.
            None => assert!(times[11] - times[7] > 1.0, "{}: {times:?}", sys.name),
        }
    }
    // The SPEC's simulated worst case of the FxTSOSMO error with L = 11.2, k = 16.8: 0.54 s.
    let st = systems.iter().find(|s| s.name == "fxtsosmo").unwrap();
    let worst = st.law.settle(1e8, tol, 50.0).time.unwrap();
    close(worst, 0.54, 0.005);
}

#[test]
fn invalid_gains_name_parameter_value_and_range() {
    let mut g = GfxtsmcParams { gam: 1.2, ..Default::default() };
    let e = sliding_phase(&g).unwrap_err().to_string();
    assert_eq!(e, "controllers.gfxtsmc.gam = 1.2: must be in (0, 1)");
    g.gam = 0.75;
    g.k1 = -3.0;
    assert_eq!(sliding_phase(&g).unwrap_err().to_string(), "controllers.gfxtsmc.k1 = -3: must be a finite number > 0");
    let g = GfxtsmcParams { m2: 0.9, ..Default::default() };
    assert_eq!(reaching_phase(&g, 3).unwrap_err().to_string(), "controllers.gfxtsmc.m2 = 0.9: must be in (1, inf)");
    assert!(reaching_phase(&GfxtsmcParams::default(), 0).unwrap_err().to_string().contains("n (joints) = 0"));
    let o = FxtsmoParams { g2: 0.5, ..Default::default() };
    assert_eq!(fxtsmo_observer(&o).unwrap_err().to_string(), "observers.fxtsmo.g2 = 0.5: must be in (1, inf)");
    let o = FxtsosmoParams::default();
    assert_eq!(fxtsosmo_observer(&o, 16.8, -1.0).unwrap_err().to_string(), "L (bound on |dOmega/dt|) = -1: must be a finite number >= 0");
    assert_eq!(lemma1(1.0, 1.5, 1.0, 2.0).unwrap_err().to_string(), "p = 1.5: must be in (0, 1)");
}

#[test]
fn bound_json_shape() {
    let b = fxtsosmo_observer(&FxtsosmoParams::default(), 30.0, 28.2).unwrap();
    let v = serde_json::to_value(&b).unwrap();
    assert_eq!(v["value"], serde_json::Value::Null);
    assert_eq!(v["applicable"], false);
    let c = &v["conditions"][1];
    assert!(c["name"].is_string() && c["holds"] == false && c["detail"].is_string());
}

/// The FxTSOSMO's xi and gain state per sample of a closed-loop run, joint by joint.
struct GainTrace {
    xi: Vec<[f64; 3]>,
    start: Vec<[GainStart; 3]>,
}

impl ftc_core::sim::Recorder<3> for GainTrace {
    fn record(&mut self, s: &ftc_core::sim::Sample<'_, 3>) {
        let o = &s.observers.iter().find(|o| o.name() == "fxtsosmo").unwrap().observer;
        let g = o.adaptive_gain().unwrap();
        let e = o.estimate();
        self.xi.push([e[0], e[1], e[2]]);
        self.start.push(std::array::from_fn(|i| GainStart::of(g, i)));
    }
}

/// In the paper's closed loop, with its additive fault and both losses, no stretch of the
/// FxTSOSMO's estimate moves farther than the travel floor allows from the state it starts in.
#[test]
fn fxtsosmo_travel_floor_holds_in_the_paper_closed_loop() {
    let s = Scenario::builtin("paper-fault").unwrap();
    let spec = ftc_core::scenario::RunSpec::of(&s);
    let mut trace = GainTrace { xi: vec![], start: vec![] };
    ftc_core::run::BuiltRun::akb(&s, &spec).unwrap().simulate_into(&mut trace);
    let o = &s.observers.fxtsosmo;
    let h = s.timing.sample_period;
    let mut tightest: f64 = 0.0;
    for k in (0..trace.xi.len() - 1000).step_by(250) {
        for i in 0..3 {
            for n in [10, 50, 100, 300, 1000] {
                let moved = (trace.xi[k + n][i] - trace.xi[k][i]).abs();
                let most = fxtsosmo_max_travel(o, trace.start[k][i], h, n);
                assert!(moved <= most * (1.0 + 1e-12), "joint {} from t = {} s over {n} samples: xi moved {moved}, floor allows {most}", i + 1, k as f64 * h);
                tightest = tightest.max(moved / most);
            }
        }
    }
    // After the additive fault on joint 1 (10 s) and the losses (20 s) xi keeps the floor's pace
    // to 99 % over 100 ms (0.9999 over 10 ms when written).
    assert!(tightest > 0.9, "xi never came within 90 % of the floor: {tightest}");
    // Just before that fault the gain is within `TravelTable`'s start and its rho(t0) = 5
    // column (k 3.09-3.34, rho 1.25-1.77, |w_eq| 0.05-0.08 when written).
    let a = &o.adaptive;
    for g in trace.start[(10.0 / h) as usize - 1] {
        assert!(g.w_eq.abs() <= travel::TravelTable::W_EQ && g.k <= a.nu0 + a.delta0 + a.nu1 * travel::TravelTable::W_EQ && g.rho <= 5.0, "{g:?}");
    }
}
