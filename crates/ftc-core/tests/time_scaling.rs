//! Graceful degradation under torque limits: the time-scaled reference against the limits it
//! knows, the safe stop, and `paper-fault` at half the peak torque.

use ftc_core::metrics;
use ftc_core::online::{DynamicTimeScaling, TimeScalingMode, TimeScalingParams};
use ftc_core::robot::{Puma560Akb, RobotModel};
use ftc_core::run::BuiltRun;
use ftc_core::scenario::{RunSpec, Scenario};
use nalgebra::Vector3;

/// GFxTSMC's peak |tau| on unlimited paper-fault, N m (the robustness study's).
const PEAK: [f64; 3] = [136.5, 128.5, 42.0];
const H: f64 = 1e-3;

fn params() -> TimeScalingParams {
    let o = Scenario::paper_fault().online;
    TimeScalingParams { margin: o.time_scaling_margin, rate_down: o.time_scaling_rate, rate_up: 0.25 * o.time_scaling_rate, min_speed: o.time_scaling_min_speed, lookahead: o.time_scaling_lookahead, points: 5 }
}

/// The model torque of reference r with the compensation: `M q_d'' + C(q_d, q_d') q_d' + G - M omega`.
fn demand(model: &Puma560Akb, r: &ftc_core::control::Reference<3>, omega: &Vector3<f64>) -> Vector3<f64> {
    let d = model.dynamics(&r.q, &r.qd);
    d.m * (r.qdd - omega) + d.bias
}

/// Steps the scaling over `seconds` with `conditions(t)` = (effectiveness, compensation); checks
/// every sample's demand against the whole limit it was told; returns the states.
fn drive(seconds: f64, limit: Vector3<f64>, conditions: impl Fn(f64) -> (Vector3<f64>, Vector3<f64>)) -> Vec<(f64, ftc_core::online::ScalingState, ftc_core::control::Reference<3>)> {
    let model = Puma560Akb::default();
    let trajectory = Scenario::paper_fault().trajectory::<3>();
    let mut ts = DynamicTimeScaling::new(params());
    let mut out = Vec::new();
    for k in 0..=(seconds / H).round() as usize {
        let t = k as f64 * H;
        let (eff, omega) = conditions(t);
        let r = ts.reference(t, H, &model, &trajectory, &limit, &eff, &omega);
        let st = *ts.state();
        if st.hold_fits {
            let tau = demand(&model, &r, &omega);
            for i in 0..3 {
                assert!(tau[i].abs() <= limit[i] * eff[i] * (1.0 + 1e-12), "t {t}: joint {} asks {:.3} N m of {:.3} (path {:.4} s, speed {:.4})", i + 1, tau[i], limit[i] * eff[i], st.path_time, st.speed);
            }
        }
        out.push((t, st, r));
    }
    out
}

#[test]
fn the_scaled_reference_never_asks_more_than_the_limit_it_knows() {
    // Half the peak, joint 2 at 75 % effectiveness, a 12 rad/s^2 additive fault on joint 1.
    let limit = Vector3::from(PEAK) * 0.5;
    let run = drive(40.0, limit, |_| (Vector3::new(1.0, 0.75, 1.0), Vector3::new(12.0, 0.0, 0.0)));
    let (slowest, end) = (run.iter().map(|s| s.1.speed).fold(1.0, f64::min), run.last().unwrap().1);
    assert!(slowest < 0.9, "the limits slow the path: slowest speed {slowest}");
    assert!(!end.stopping && end.path_time > 20.0 && end.path_time < 40.0, "it keeps moving, behind the clock: {end:?}");
    // Unlimited in effect: the reference is the clock's, bit for bit.
    let free = drive(5.0, Vector3::repeat(1e6), |_| (Vector3::repeat(1.0), Vector3::zeros()));
    let trajectory = Scenario::paper_fault().trajectory::<3>();
    for (t, st, r) in free {
        assert_eq!((st.speed, r.q), (1.0, ftc_core::trajectory::Trajectory::at(&trajectory, t).q), "t {t}");
    }
}

#[test]
fn the_safe_stop_ends_at_rest_within_the_limits() {
    // From 5 s joint 2 keeps 62 % of its torque: gravity at the path's start (37 N m) then
    // needs more than the motion's share (0.8 x 39.8 N m), less than the whole; the hold fits.
    let limit = Vector3::from(PEAK) * 0.5;
    let eff = |t: f64| Vector3::new(1.0, if t < 5.0 { 1.0 } else { 0.62 }, 1.0);
    let run = drive(20.0, limit, |t| (eff(t), Vector3::zeros()));
    let start = run.iter().position(|s| s.1.stopping).expect("the stop begins");
    let stopped = start + run[start..].iter().position(|s| s.1.speed == 0.0).expect("it comes to rest");
    let p = params();
    assert!((stopped - start) as f64 * H <= 1.0 / p.rate_down + H, "at rest {} s after the stop began", (stopped - start) as f64 * H);
    let model = Puma560Akb::default();
    // The sample that reaches rest still carries the last of the deceleration (r' q_s).
    let rest = run[stopped + 1].2;
    for (t, st, r) in &run[stopped + 1..] {
        assert!(st.stopping && st.hold_fits && st.speed == 0.0, "t {t}: {st:?}");
        assert_eq!((r.q, r.qd, r.qdd), (rest.q, Vector3::zeros(), Vector3::zeros()), "t {t}: the reference holds");
    }
    let g = model.gravity(&rest.q);
    for i in 0..3 {
        assert!(g[i].abs() <= limit[i] * eff(20.0)[i], "joint {}: the hold needs {:.2} N m of {:.2}", i + 1, g[i], limit[i] * eff(20.0)[i]);
    }
}

fn limited(fraction: f64) -> (Scenario, RunSpec) {
    let mut s = Scenario::paper_fault();
    s.torque_limit = Some(PEAK.iter().map(|p| p * fraction).collect());
    s.online.time_scaling = TimeScalingMode::Dynamic;
    let spec = RunSpec::of(&s);
    (s, spec)
}

/// At half the peak joint 1's fault needs M11(q) x 22.4 rad/s^2 at its crest: 64 N m where
/// the path's M11 is smallest, up to 90 where it is largest, against 68.25. Without the scaling
/// GFxTSMC diverges (the robustness study); with it the block stops where the hold fits.
#[test]
fn gfxtsmc_at_half_the_peak_stops_and_holds() {
    let (s, spec) = limited(0.5);
    let m = BuiltRun::akb(&s, &spec).unwrap().simulate_metrics(&spec, &s);
    let ts = m.time_scaling.expect("scaled runs say how");
    assert!(m.completed, "{:?}", m.stop);
    assert!(ts.stopped_at.is_some() && ts.hold_fits && ts.slowest_speed == 0.0, "{ts:?}");
    let worst = m.tracking_max.iter().map(|j| j.last().copied().flatten().unwrap()).fold(0.0, f64::max);
    assert!(worst < 5e-3, "held within {worst} rad of the stopped reference over 20-40 s");
    // The same in the recording path, its columns included.
    let full = metrics::compute(&spec, &s, &BuiltRun::akb(&s, &spec).unwrap().simulate());
    assert_eq!(format!("{full:?}"), format!("{m:?}"));
}

/// At a quarter of the peak gravity on joint 2 at the path's start (37 N m) is above its 32.1 N m
/// limit: the block stops at once and says the hold does not fit.
#[test]
fn at_a_quarter_of_the_peak_no_hold_fits_where_the_path_starts() {
    let (s, spec) = limited(0.25);
    let m = BuiltRun::akb(&s, &spec).unwrap().simulate_metrics(&spec, &s);
    let ts = m.time_scaling.unwrap();
    assert!(ts.stopped_at.is_some_and(|t| t <= 2.0 * s.timing.sample_period), "{ts:?}");
    assert!(!ts.hold_fits && ts.path_time < 0.5, "{ts:?}");
}

#[test]
fn the_scaling_is_off_by_default_and_says_nothing() {
    let s = Scenario::paper_fault();
    assert_eq!(s.online.time_scaling, TimeScalingMode::Off);
    let spec = RunSpec::of(&s);
    assert!(BuiltRun::akb(&s, &spec).unwrap().simulate_metrics(&spec, &s).time_scaling.is_none());
}
