//! The adaptive threshold's bound of a healthy residual (`observer::healthy_bound`) against
//! true arms drawn inside the declared uncertainty: their lumped term `Omega = a - a_n`, from
//! their own dynamics, is never above the bound, nor their momentum residual's limit
//! `M a + b - tau` above the torque bound; at a corner of the uncertainty the torque bound is
//! attained. Then the block in the closed loop: declared but fixed, it changes no alarm.

use ftc_core::observer::{FilteredResidualBound, GeneralizedMomentumObserver, HealthyResidualBound, MomentumParams, NonlinearDisturbanceObserver, Observer, ObserverInput};
use ftc_core::robot::{MismatchedModel, Puma560Akb, RigidBodyArm, RobotModel};
use ftc_core::run::BuiltRun;
use ftc_core::scenario::{PlantMismatch, RunSpec, Scenario, ThresholdMode, UncertaintySpec};
use nalgebra::SVector;
use proptest::prelude::*;

/// One true arm and sample, every uncertainty as a share of its bound.
#[derive(Clone, Debug)]
struct Draw<const N: usize> {
    q: [f64; N],
    qd: [f64; N],
    a: [f64; N],
    tau: [f64; N],
    /// Motor inertia error, share of the bound (either sign).
    armature: f64,
    /// Payload, share of the bound.
    payload: f64,
    /// Viscous and dry friction per joint, shares of their bounds.
    friction: [(f64, f64); N],
}

fn draw<const N: usize>() -> impl Strategy<Value = Draw<N>> {
    (
        prop::array::uniform::<_, N>(-2.5..2.5f64),
        prop::array::uniform::<_, N>(-2.0..2.0f64),
        prop::array::uniform::<_, N>(-20.0..20.0f64),
        prop::array::uniform::<_, N>(-100.0..100.0f64),
        -1.0..1.0f64,
        0.0..1.0f64,
        prop::array::uniform::<_, N>((0.0..1.0f64, -1.0..1.0f64)),
    )
        .prop_map(|(q, qd, a, tau, armature, payload, friction)| Draw { q, qd, a, tau, armature, payload, friction })
}

/// The bound after the fed torques `fed` (oldest first), at the draw's state and acceleration.
fn bound_after<R: RobotModel<N> + MismatchedModel, const N: usize>(arm: &R, u: &UncertaintySpec, d: &Draw<N>, fed: &[SVector<f64, N>]) -> (SVector<f64, N>, SVector<f64, N>) {
    let (q, qd, a) = (SVector::from(d.q), SVector::from(d.qd), SVector::from(d.a));
    let nominal = arm.dynamics(&q, &qd);
    let mut b = HealthyResidualBound::new(arm, u, 1e-3).unwrap();
    for tau in fed {
        b.update(&q, &qd, &a, tau, &nominal);
    }
    (*b.acceleration(), *b.torque())
}

/// Omega and the momentum residual's limit of the true arm of `d` against the bound.
fn check<R: RobotModel<N> + MismatchedModel + Clone, const N: usize>(arm: &R, u: &UncertaintySpec, d: &Draw<N>) -> Result<(), TestCaseError> {
    let (q, qd, a) = (SVector::from(d.q), SVector::from(d.qd), SVector::from(d.a));
    let (e, m) = (d.armature * u.armature_error, d.payload * u.payload);
    let truth = if e != 0.0 || m != 0.0 { arm.mismatched(e, m).unwrap() } else { arm.clone() };
    let t = truth.dynamics(&q, &qd);
    let friction = SVector::<f64, N>::from_fn(|i, _| {
        let (v, c) = d.friction[i];
        let damping = u.damping.get(i).copied().unwrap_or(0.0);
        let dry = u.frictionloss.get(i).copied().unwrap_or(0.0);
        v * damping * qd[i] + c * dry * (qd[i] / 0.01).tanh()
    });
    // The torque that gives the true arm the acceleration a is what the plant receives: the
    // torque fed `actuation_delay` samples before this one (the draw's own torque without delay).
    let applied = t.m * a + t.bias + friction;
    let fed = if u.actuation_delay > 0 { SVector::from(d.tau) } else { applied };
    let history: Vec<SVector<f64, N>> = if u.actuation_delay == 0 { vec![applied] } else { std::iter::once(applied).chain(std::iter::repeat_n(fed, u.actuation_delay)).collect() };
    let (acc, torque) = bound_after(arm, u, d, &history);
    let nominal = arm.dynamics(&q, &qd);
    let omega = a - nominal.nominal_acceleration(&fed).unwrap();
    let external = nominal.m * a + nominal.bias - fed;
    for i in 0..N {
        prop_assert!(omega[i].abs() <= acc[i] * (1.0 + 1e-9) + 1e-9, "joint {}: |Omega| {} above the bound {}", i + 1, omega[i].abs(), acc[i]);
        prop_assert!(external[i].abs() <= torque[i] * (1.0 + 1e-9) + 1e-9, "joint {}: |M a + b - tau| {} above the bound {}", i + 1, external[i].abs(), torque[i]);
    }
    Ok(())
}

fn paper_uncertainty() -> UncertaintySpec {
    UncertaintySpec { damping: vec![2.0; 3], frictionloss: vec![5.0; 3], armature_error: 0.2, actuation_delay: 1, ..Default::default() }
}

fn link_table() -> RigidBodyArm<6> {
    RigidBodyArm::<6>::new(&ftc_dynamics::builtin("puma560-akb").unwrap()).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn closed_form_arm_inside_its_uncertainty_stays_under_the_bound(d in draw::<3>()) {
        check(&Puma560Akb::new(), &paper_uncertainty(), &d)?;
    }

    #[test]
    fn link_table_with_payload_stays_under_the_bound(d in draw::<6>()) {
        let u = UncertaintySpec { damping: vec![1.0; 6], frictionloss: vec![2.0; 6], armature_error: 0.2, payload: 2.0, ..Default::default() };
        check(&link_table(), &u, &d)?;
    }

    #[test]
    fn the_delay_term_covers_a_late_torque(d in draw::<6>()) {
        let u = UncertaintySpec { actuation_delay: 3, ..Default::default() };
        check(&link_table(), &u, &d)?;
    }

    /// At the corner e = +A, m = P (no friction, no delay) the true arm's residual torque is
    /// the bound itself, joint by joint: the bound is no wider than the uncertainty.
    #[test]
    fn at_a_corner_the_torque_bound_is_attained(d in draw::<6>()) {
        let u = UncertaintySpec { armature_error: 0.2, payload: 2.0, ..Default::default() };
        let arm = link_table();
        let (q, qd, a) = (SVector::from(d.q), SVector::from(d.qd), SVector::from(d.a));
        // Each part alone: |dM a + db| of one corner is the bound of that uncertainty.
        for (e, m, only) in [(0.2, 0.0, UncertaintySpec { payload: 0.0, ..u.clone() }), (0.0, 2.0, UncertaintySpec { armature_error: 0.0, ..u.clone() })] {
            let t = arm.mismatched(e, m).unwrap().dynamics(&q, &qd);
            let applied = t.m * a + t.bias;
            let (_, torque) = bound_after(&arm, &only, &d, &[applied]);
            let n = arm.dynamics(&q, &qd);
            let external = n.m * a + n.bias - applied;
            for i in 0..6 {
                prop_assert!((external[i].abs() - torque[i]).abs() <= 1e-9 * (1.0 + torque[i]), "joint {}: {} vs {}", i + 1, external[i].abs(), torque[i]);
            }
        }
    }
}

#[test]
fn the_bound_decays_from_its_peak_with_the_hold_time() {
    let arm = Puma560Akb::new();
    let (h, hold) = (1e-3, 0.05);
    let (q, z) = (SVector::from([0.1, -0.4, 0.3]), SVector::zeros());
    let n = arm.dynamics(&q, &z);
    // A constant part stays: dry friction at rest.
    let mut dry = HealthyResidualBound::new(&arm, &UncertaintySpec { frictionloss: vec![5.0, 0.0, 0.0], hold, ..Default::default() }, h).unwrap();
    for _ in 0..100 {
        dry.update(&q, &z, &z, &z, &n);
    }
    assert_eq!(dry.torque().as_slice(), &[5.0, 0.0, 0.0]);
    // A one-sample delay sees a torque step once; the held bound then decays as exp(-t / hold).
    let mut late = HealthyResidualBound::new(&arm, &UncertaintySpec { actuation_delay: 1, hold, ..Default::default() }, h).unwrap();
    let step = SVector::from([10.0, 0.0, -4.0]);
    late.update(&q, &z, &z, &step, &n);
    assert_eq!(late.torque().as_slice(), &[10.0, 0.0, 4.0]);
    for k in 1..=100 {
        late.update(&q, &z, &z, &step, &n);
        let expect = 10.0 * (-h / hold).exp().powi(k);
        assert!((late.torque()[0] - expect).abs() <= 1e-12 * 10.0, "after {k} samples: {} vs {expect}", late.torque()[0]);
    }
    assert!(late.acceleration()[0] > 0.0 && late.acceleration()[1] > 0.0, "M^-1 couples the joints: {}", late.acceleration());
    late.reset();
    assert_eq!(late.torque().as_slice(), &[0.0; 3]);
}

fn ctc_run() -> RunSpec {
    RunSpec::paper_runs().into_iter().find(|r| r.id == "fault-ctc").unwrap()
}

/// `[uncertainty]` with the default fixed threshold: not one alarm, detection time, error or
/// torque changes.
#[test]
fn a_declared_uncertainty_with_a_fixed_threshold_changes_no_alarm() {
    let mut plain = Scenario::paper_fault();
    plain.timing.duration = 12.0;
    let mut declared = plain.clone();
    declared.uncertainty = Some(paper_uncertainty());
    let (a, b) = (BuiltRun::akb(&plain, &ctc_run()).unwrap().simulate(), BuiltRun::akb(&declared, &ctc_run()).unwrap().simulate());
    assert_eq!(a.detection, b.detection);
    for c in ["e1", "e2", "e3", "tau1"] {
        assert_eq!(a.recording.column(c).unwrap(), b.recording.column(c).unwrap(), "{c}");
    }
}

/// The bound covers the friction the plant has (2 N m s/rad + 5 N m, the campaign's
/// `friction` condition): on a healthy arm the fixed threshold alarms and the adaptive one
/// raises fewer alarms.
#[test]
fn with_the_friction_declared_a_healthy_arm_stops_alarming() {
    let mut s = Scenario::paper_fault();
    s.faults.clear();
    s.timing.duration = 12.0;
    s.plant = Some(PlantMismatch { damping: vec![2.0; 3], frictionloss: vec![5.0; 3], ..Default::default() });
    let spec = RunSpec { id: "healthy".into(), scenario: s.name.clone(), controller: "gfxtsmc".into(), observer: Some("fxtsosmo".into()), monitors: vec![] };
    let alarms = |s: &Scenario| {
        let out = BuiltRun::akb(s, &spec).unwrap().simulate();
        out.detection.iter().find(|(n, _)| *n == "fxtsosmo").unwrap().1.false_alarms.iter().sum::<u32>()
    };
    let fixed = alarms(&s);
    let mut adaptive = s.clone();
    adaptive.uncertainty = Some(UncertaintySpec { damping: vec![2.0; 3], frictionloss: vec![5.0; 3], ..Default::default() });
    adaptive.detection.threshold_mode = ThresholdMode::Adaptive;
    let with_bound = alarms(&adaptive);
    assert!(fixed > 0, "the fixed threshold should alarm on this healthy arm with friction");
    assert!(with_bound < fixed, "adaptive {with_bound} vs fixed {fixed}");
}

#[test]
fn an_adaptive_threshold_needs_an_uncertainty_and_bad_bounds_are_named() {
    let mut s = Scenario::paper_fault();
    s.detection.threshold_mode = ThresholdMode::Adaptive;
    let msg = s.validate().err().unwrap().to_string();
    assert!(msg.contains("detection.threshold_mode") && msg.contains("[uncertainty]"), "{msg}");
    s.uncertainty = Some(UncertaintySpec { damping: vec![1.0], frictionloss: vec![1.0, -1.0, 0.0], armature_error: 1.5, payload: -2.0, actuation_delay: 5000, hold: 0.0 });
    let msg = s.validate().err().unwrap().to_string();
    for field in ["uncertainty.damping = 1 entries", "uncertainty.frictionloss[1] = -1", "uncertainty.armature_error = 1.5", "uncertainty.payload = -2", "uncertainty.actuation_delay = 5000", "uncertainty.hold = 0"] {
        assert!(msg.contains(field), "missing {field} in:\n{msg}");
    }
    assert!(!msg.contains("detection.threshold_mode"), "{msg}");
    // The closed form carries no payload: named at build, with the field.
    let mut p = Scenario::paper_fault();
    p.uncertainty = Some(UncertaintySpec { payload: 1.0, ..Default::default() });
    let msg = BuiltRun::akb(&p, &ctc_run()).err().unwrap().to_string();
    assert!(msg.contains("uncertainty.payload"), "{msg}");
}

/// One sample of an observer held at rest (q' = 0 throughout), fed `tau`: its residual then
/// obeys the first-order filter of `filtered_bound` exactly, driven by `G - tau`.
fn at_rest<O: Observer<3>>(o: &mut O, arm: &Puma560Akb, q: &SVector<f64, 3>, tau: &SVector<f64, 3>) {
    let z = SVector::zeros();
    let d = arm.dynamics(q, &z);
    let (a, drift) = (d.nominal_acceleration(tau).unwrap(), arm.momentum_drift(q, &z));
    o.advance(1e-3, &ObserverInput { q, qd: &z, tau, dynamics: &d, nominal_acceleration: &a, momentum_drift: Some(&drift) });
}

/// An arm at rest whose only model error is a plant `late` samples behind the fed torques
/// `fed`, the bound declaring up to `declared`: each step's residual of `o` (in `unit`) and its
/// filtered bound. The observer is fed `G - (tau_(k-late) - tau_k)`, which puts in exactly
/// what the late plant would.
fn late_plant<O: Observer<3>>(mut o: O, unit: &str, q: &SVector<f64, 3>, fed: &[SVector<f64, 3>], declared: usize, late: usize) -> Vec<(SVector<f64, 3>, SVector<f64, 3>)> {
    let arm = Puma560Akb::new();
    let (z, g) = (SVector::zeros(), arm.gravity(q));
    let mut bound = HealthyResidualBound::new(&arm, &UncertaintySpec { actuation_delay: declared, ..Default::default() }, 1e-3).unwrap();
    let mut filtered = FilteredResidualBound::<3>::new(50.0, 1e-3, unit, declared);
    o.reset(&z);
    let mut out = vec![];
    for k in 0..fed.len() {
        bound.update(q, &z, &z, &fed[k], &arm.dynamics(q, &z));
        filtered.update(&bound);
        out.push((o.residual(), *filtered.in_unit(unit)));
        let received = if k >= late { fed[k - late] } else { SVector::zeros() };
        at_rest(&mut o, &arm, q, &(g - (received - fed[k])));
    }
    out
}

fn torques() -> impl Strategy<Value = Vec<SVector<f64, 3>>> {
    prop::collection::vec(prop::array::uniform3(-50.0..50.0f64).prop_map(SVector::from), 20..400)
}

/// Every step's |residual| under its bound; with one sample declared and had, equal to it.
fn under_and_tight(rows: &[(SVector<f64, 3>, SVector<f64, 3>)], declared: usize, late: usize) -> Result<(), TestCaseError> {
    for (k, (r, b)) in rows.iter().enumerate() {
        for i in 0..3 {
            prop_assert!(r[i].abs() <= b[i] * (1.0 + 1e-9) + 1e-9, "step {k}, joint {}: |residual| {} above {}", i + 1, r[i].abs(), b[i]);
            if declared == 1 && late == 1 {
                prop_assert!((r[i].abs() - b[i]).abs() <= 1e-9 * (1.0 + b[i]), "step {k}, joint {}: |residual| {} against {}", i + 1, r[i].abs(), b[i]);
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The momentum residual r (N m) of an arm whose plant is 0 to D samples late stays under
    /// the bound at every step, in the loop's order (bound, residual tested, observer
    /// advanced); with one sample declared and had, it equals the bound: the delay's part is
    /// the residual's own response, with its lag, gain and sign.
    #[test]
    fn the_delays_response_is_the_momentum_residuals_own(q in prop::array::uniform3(-2.5..2.5f64), fed in torques(), declared in 1..4usize, late in 0..4usize) {
        let late = late.min(declared);
        let rows = late_plant(GeneralizedMomentumObserver::<3>::new(MomentumParams { gain: 50.0 }), "N m", &SVector::from(q), &fed, declared, late);
        under_and_tight(&rows, declared, late)?;
    }

    /// The NDO's estimate (rad/s^2) likewise, its input `M^-1 (tau_(k-d) - tau_k)`.
    #[test]
    fn the_delays_response_is_the_ndos_own(q in prop::array::uniform3(-2.5..2.5f64), fed in torques(), declared in 1..4usize, late in 0..4usize) {
        let late = late.min(declared);
        let rows = late_plant(NonlinearDisturbanceObserver::<3>::new(MomentumParams { gain: 50.0 }), "rad/s^2", &SVector::from(q), &fed, declared, late);
        under_and_tight(&rows, declared, late)?;
    }
}

/// A torque that flips between +A and -A every sample: the held delay term keeps |2 A|, the
/// residual's response to it settles at `2 A c / (2 - c)` (c = K h = 0.05), 0.0513 A.
#[test]
fn a_chattering_torque_is_held_at_its_peak_and_filtered_to_its_response() {
    let arm = Puma560Akb::new();
    let (q, z) = (SVector::from([0.1, -0.4, 0.3]), SVector::zeros());
    let n = arm.dynamics(&q, &z);
    let mut bound = HealthyResidualBound::new(&arm, &UncertaintySpec { actuation_delay: 1, ..Default::default() }, 1e-3).unwrap();
    let mut filtered = FilteredResidualBound::<3>::new(50.0, 1e-3, "N m", 1);
    for k in 0..2000 {
        let a = if k % 2 == 0 { 3.0 } else { -3.0 };
        bound.update(&q, &z, &z, &SVector::from([a, 0.0, a / 3.0]), &n);
        filtered.update(&bound);
    }
    assert!((bound.torque()[0] - 6.0).abs() < 1e-12, "held {}", bound.torque());
    let c: f64 = 0.05;
    let response = 2.0 * c / (2.0 - c);
    for (i, amplitude) in [(0, 3.0), (1, 0.0), (2, 1.0)] {
        assert!((filtered.torque()[i] - response * amplitude).abs() < 1e-9, "joint {}: {} against {}", i + 1, filtered.torque()[i], response * amplitude);
    }
    filtered.reset();
    assert_eq!(filtered.torque().as_slice(), &[0.0; 3]);
}

/// Per sample after the warm-up: each slot's mean residual bound.
struct MeanBound {
    from: f64,
    samples: f64,
    sum: Vec<SVector<f64, 3>>,
}

impl ftc_core::sim::Recorder<3> for MeanBound {
    fn record(&mut self, s: &ftc_core::sim::Sample<'_, 3>) {
        if s.t < self.from {
            return;
        }
        self.sum.resize(s.observers.len(), SVector::zeros());
        for (sum, o) in self.sum.iter_mut().zip(s.observers) {
            *sum += o.diagnosis().residual_bound;
        }
        self.samples += 1.0;
    }
}

/// In the closed loop under measurement noise, with one sample of delay declared, the NDO's
/// bound (rad/s^2) is below the FxTSOSMO's held `|M^-1| |tau_k - tau_(k-1)|` on every joint:
/// the noise's torque chatter is what the hold kept.
#[test]
fn under_noise_the_linear_observers_bound_is_tighter_than_the_held_one() {
    let mut s = Scenario::paper_fault();
    s.faults.clear();
    s.timing.duration = 6.0;
    s.noise = Some(ftc_core::scenario::SensorNoise { position_std: vec![1e-4; 3], velocity_std: vec![1e-3; 3], seed: 7 });
    s.uncertainty = Some(UncertaintySpec { actuation_delay: 1, ..Default::default() });
    s.detection.threshold_mode = ThresholdMode::Adaptive;
    let spec = RunSpec { id: "healthy".into(), scenario: s.name.clone(), controller: "gfxtsmc".into(), observer: Some("fxtsosmo".into()), monitors: vec!["ndo".into()] };
    let mut mean = MeanBound { from: 2.0, samples: 0.0, sum: vec![] };
    BuiltRun::akb(&s, &spec).unwrap().simulate_into(&mut mean);
    let (held, filtered) = (mean.sum[0] / mean.samples, mean.sum[1] / mean.samples);
    for i in 0..3 {
        assert!(filtered[i] < 0.9 * held[i], "joint {}: filtered {} against held {}", i + 1, filtered[i], held[i]);
    }
}
