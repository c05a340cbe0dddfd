//! Input constraints (torque and rate limits, the torque the observers see, anti-windup of (26))
//! and output constraints (qlim against the reference, violations in the metrics).

use std::sync::OnceLock;

use ftc_core::run::BuiltRun;
use ftc_core::metrics::{self, RunMetrics};
use ftc_core::online::{AntiWindup, ObserverTorque};
use ftc_core::robot::PUMA560_QLIM_AKB;
use ftc_core::scenario::{ReferenceCheck, RunSpec, Scenario, TrajectorySpec};
use ftc_core::sim::SimResult;

fn gfxtsmc() -> RunSpec {
    RunSpec::paper_runs().into_iter().find(|r| r.id == "fault-gfxtsmc").unwrap()
}

fn run(s: &Scenario) -> (RunMetrics, SimResult<3>) {
    let spec = gfxtsmc();
    let r = BuiltRun::akb(&s, &spec).unwrap().simulate();
    (metrics::compute(&spec, s, &r), r)
}

/// Peak |tau| per joint that GFxTSMC demands on `paper-fault` without limits.
fn peak_torque() -> &'static Vec<f64> {
    static PEAK: OnceLock<Vec<f64>> = OnceLock::new();
    PEAK.get_or_init(|| run(&Scenario::paper_fault()).0.torque_max)
}

/// `paper-fault` (or its fault-free twin) with torque limits at `fraction` of that peak.
fn limited(fraction: f64, faults: bool, torque: ObserverTorque, anti_windup: AntiWindup) -> Scenario {
    let mut s = Scenario::paper_fault();
    if !faults {
        s.faults.clear();
    }
    s.torque_limit = Some(peak_torque().iter().map(|p| fraction * p).collect());
    s.online.observer_torque = torque;
    s.online.anti_windup = anti_windup;
    s
}

fn column_max(r: &SimResult<3>, name: &str) -> f64 {
    r.recording.column(name).unwrap().iter().fold(0.0, |m, v| m.max(v.abs()))
}

fn alarms(r: &SimResult<3>, observer: &str) -> usize {
    (1..=3).map(|i| r.recording.column(&format!("{observer}.alarm{i}")).unwrap().iter().filter(|&&a| a != 0.0).count()).sum()
}

/// Samples in which any joint's applied torque sits on its limit.
fn saturated_samples(r: &SimResult<3>, limit: &[f64]) -> usize {
    let tau: Vec<Vec<f64>> = (1..=3).map(|i| r.recording.column(&format!("tau{i}")).unwrap()).collect();
    (0..tau[0].len()).filter(|&k| (0..3).any(|i| tau[i][k].abs() >= limit[i])).count()
}

/// Saturation alone never makes the detector raise an alarm on a fault-free run, with
/// torque limits at 25 % of the peak GFxTSMC torque on `paper-fault`. The applied-torque
/// observers see no mismatch to estimate, so this holds without any rule in the detector; the
/// naive variant shows what it guards against.
#[test]
fn saturation_alone_raises_no_alarm_on_a_fault_free_run() {
    let s = limited(0.25, false, ObserverTorque::Applied, AntiWindup::Conditional);
    let (m, r) = run(&s);
    assert!(m.completed, "{:?}", m.stop);
    let sat = saturated_samples(&r, s.torque_limit.as_ref().unwrap());
    assert!(sat > 5_000, "the limits must bite: {sat} saturated samples of {}", r.recording.rows());
    for obs in ["fxtsosmo", "fxtsmo"] {
        assert_eq!(alarms(&r, obs), 0, "{obs}: alarm samples");
        assert_eq!(m.detection[obs].false_alarms, vec![0; 3], "{obs}");
    }
    let naive = run(&limited(0.25, false, ObserverTorque::Commanded, AntiWindup::Conditional));
    assert!(alarms(&naive.1, "fxtsosmo") > 1_000, "fed the commanded torque, the observer reads the cut as a fault");
}

/// The torque the observers see changes the estimate under saturation: RMS of Omega_hat - Omega
/// per joint and window, fault-free, limits at 25 % of the peak.
#[test]
fn applied_vs_commanded_torque_changes_the_estimate_under_saturation() {
    let (applied, _) = run(&limited(0.25, false, ObserverTorque::Applied, AntiWindup::Conditional));
    let (commanded, _) = run(&limited(0.25, false, ObserverTorque::Commanded, AntiWindup::Conditional));
    let worst = |m: &RunMetrics| m.estimation_rms["fxtsosmo"].iter().flatten().map(|v| v.unwrap()).fold(0.0, f64::max);
    let (a, c) = (worst(&applied), worst(&commanded));
    assert!(a < 0.1, "applied torque: worst estimation RMS {a} rad/s^2");
    assert!(c > 1.0, "commanded torque: worst estimation RMS {c} rad/s^2");
}

/// Anti-windup of (26): fed the commanded torque (where the cut looks like a growing Omega), the
/// unchanged gain winds up until the loop is lost; conditional integration keeps it bounded.
#[test]
fn anti_windup_keeps_the_adaptive_gain_bounded_under_saturation() {
    let gain = |r: &SimResult<3>| (1..=3).map(|i| column_max(r, &format!("fxtsosmo.k{i}"))).fold(0.0, f64::max);
    let (m, held) = run(&limited(0.25, false, ObserverTorque::Commanded, AntiWindup::Conditional));
    let (m_naive, naive) = run(&limited(0.25, false, ObserverTorque::Commanded, AntiWindup::None));
    assert!(m.completed, "{:?}", m.stop);
    assert!(gain(&held) < 200.0, "conditional: k up to {}", gain(&held));
    assert!(gain(&naive) > 1e4, "none: k up to {}", gain(&naive));
    assert!(!m_naive.completed, "the wound-up gain loses the loop");
}

/// |tau_k - tau_(k-1)| <= rate h at every sample, from zero torque at t = 0.
#[test]
fn the_rate_limit_bounds_every_torque_step() {
    let mut s = Scenario::paper_fault();
    s.timing.duration = 2.0;
    s.torque_rate_limit = Some(vec![500.0, 2000.0, 500.0]);
    let (m, r) = run(&s);
    assert!(m.completed, "{:?}", m.stop);
    for (i, rate) in [500.0, 2000.0, 500.0].iter().enumerate() {
        let step = rate * s.timing.sample_period;
        let tau = r.recording.column(&format!("tau{}", i + 1)).unwrap();
        let worst = std::iter::once(tau[0]).chain(tau.windows(2).map(|w| w[1] - w[0])).fold(0.0, |a: f64, d| a.max(d.abs()));
        assert!(worst <= step * (1.0 + 1e-12), "joint {}: step {worst} > {step}", i + 1);
        assert!(worst >= step * (1.0 - 1e-12), "joint {}: the limit never bit", i + 1);
    }
}

/// The paper's reference (60) leaves the PUMA 560's qlim on joints 2 and 3; with the check on,
/// the run is refused before its first sample, each joint named with its worst value and range.
#[test]
fn a_reference_outside_qlim_is_refused_before_the_run() {
    let mut s = Scenario::paper_fault();
    s.joint_limits.reference = ReferenceCheck::Error;
    let msg = BuiltRun::akb(&s, &gfxtsmc()).err().expect("refused").to_string();
    assert!(msg.contains("trajectory (joint 2) = 1.0000 rad (q_d2 at t = 7.500 s): must stay in the robot model's qlim [-3.9270, 0.7854] rad (worst excess 0.2146 rad)"), "{msg}");
    assert!(msg.contains("trajectory (joint 3) = -2.0000 rad (q_d3 at t = 5.000 s): must stay in the robot model's qlim [-0.7854, 3.9270] rad (worst excess 1.2146 rad)"), "{msg}");
    assert!(msg.contains("joint_limits.reference = \"allow\""), "{msg}");
    assert!(!msg.contains("joint 1"), "{msg}");
    // The same motion at half amplitude about 0 stays inside and runs.
    if let TrajectorySpec::Harmonic { joints, .. } = &mut s.trajectory {
        for j in joints.iter_mut() {
            (j.cos_amp, j.sin_amp, j.offset) = (0.5 * j.cos_amp, 0.5 * j.sin_amp, 0.0);
        }
    }
    assert!(BuiltRun::akb(&s, &gfxtsmc()).is_ok());
}

/// `limit_violations` on the true state against the reference's own count: over one period of
/// (60), q_d2 = -sin(w t) exceeds 45 deg for (pi - 2 asin(pi/4)) / w = 2.12 s.
#[test]
fn limit_violations_count_the_samples_outside_qlim() {
    let mut s = Scenario::paper_fault();
    s.timing.duration = 10.0;
    let (m, _) = run(&s);
    let v = &m.limit_violations;
    assert_eq!(v.iter().map(|j| j.qlim.unwrap()).collect::<Vec<_>>(), PUMA560_QLIM_AKB.to_vec());
    assert_eq!((v[0].samples, v[0].worst_excess), (0, 0.0));
    let w = std::f64::consts::PI / 5.0;
    let expect = (std::f64::consts::PI - 2.0 * (std::f64::consts::FRAC_PI_4).asin()) / w / s.timing.sample_period;
    assert!((v[1].samples as f64 - expect).abs() < 0.01 * expect, "joint 2: {} samples, reference {expect}", v[1].samples);
    assert!((v[1].worst_excess - (1.0 - std::f64::consts::FRAC_PI_4)).abs() < 0.01, "joint 2: {}", v[1].worst_excess);
    assert!((v[2].worst_excess - (2.0 - std::f64::consts::FRAC_PI_4)).abs() < 0.01, "joint 3: {}", v[2].worst_excess);
}
