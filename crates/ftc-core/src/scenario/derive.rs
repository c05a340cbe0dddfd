//! `paper-fault` carried to another arm by stated rules: the reference (60) mapped into the
//! arm's joint ranges, the additive fault sized by the torque the arm's motion needs, the
//! losses of effectiveness and every gain kept as the paper gives them.

use std::f64::consts::PI;

use ftc_dynamics::{Data, Model};
use nalgebra::DVector;

use super::*;
use crate::fault::{FaultKind, TimeProfile, TrigTerm};

/// Amplitude of each joint's harmonic as a share of its half-range: half of the range is left
/// between the reference and the limits, for the tracking error and the faults' transients.
pub const REFERENCE_RANGE_FRACTION: f64 = 0.5;

/// |q_d'| bound on joints whose model gives no velocity limit (no built-in does), rad/s: the
/// paper's (60) peaks at omega = 0.63 rad/s, every industrial arm's rated speed is above 1.
pub const DEFAULT_VELOCITY_LIMIT: f64 = 1.0;

/// Amplitude of joints without a range (no qlim): (60)'s 1 rad about qpos 0.
pub const UNLIMITED_AMPLITUDE: f64 = 1.0;

/// Peak of the additive torque fault as a share of the peak |tau_1| the fault-free motion
/// needs (inverse dynamics along q_d): no model here gives effort limits.
pub const ADDITIVE_TORQUE_FRACTION: f64 = 0.5;

/// Step of the inverse-dynamics walk that finds each joint's peak demand, s (the motion's
/// fastest harmonic has a 10 s period).
pub const DEMAND_STEP: f64 = 0.01;

/// The paper's phi_1 of (59): `9 sin(t/2) + 8.5 cos(t/2) + 12 cos(t/2)`, rad/s^2.
pub fn paper_additive_terms() -> Vec<TrigTerm> {
    vec![TrigTerm { sin: 9.0, cos: 0.0, omega: 0.5 }, TrigTerm { sin: 0.0, cos: 8.5, omega: 0.5 }, TrigTerm { sin: 0.0, cos: 12.0, omega: 0.5 }]
}

/// Every fault of the paper develops with the spec's default rate r = 10 1/s (abrupt).
pub(super) fn fault(joint: usize, onset: f64, kind: FaultKind) -> Fault {
    Fault { joint, profile: TimeProfile::exponential(onset, 10.0), kind }
}

/// Peak |sum| of terms that share one frequency: the length of (sum of sines, sum of cosines).
pub fn same_frequency_peak(terms: &[TrigTerm]) -> f64 {
    let (s, c) = terms.iter().fold((0.0, 0.0), |(s, c), t| (s + t.sin, c + t.cos));
    s.hypot(c)
}

/// One joint's harmonic: (60)'s shape of joint `1 + (i mod 3)`, unit amplitude, about `home`.
fn shape(i: usize, amplitude: f64, home: f64) -> HarmonicJoint {
    match i % 3 {
        0 => HarmonicJoint { cos_amp: amplitude, sin_amp: 0.0, phase: 0.0, offset: home },
        1 => HarmonicJoint { cos_amp: amplitude, sin_amp: 0.0, phase: PI / 2.0, offset: home },
        _ => HarmonicJoint { cos_amp: 0.0, sin_amp: amplitude, phase: PI / 2.0, offset: home },
    }
}

/// Home and amplitude of a joint: the middle of its range and [`REFERENCE_RANGE_FRACTION`] of
/// the half-range, capped so that `amplitude omega` stays below the velocity limit.
pub fn home_and_amplitude(qlim: Option<[f64; 2]>, velocity_limit: f64, omega: f64) -> (f64, f64) {
    let (home, amplitude) = match qlim {
        Some([lo, hi]) => (0.5 * (lo + hi), REFERENCE_RANGE_FRACTION * 0.5 * (hi - lo)),
        None => (0.0, UNLIMITED_AMPLITUDE),
    };
    (home, amplitude.min(velocity_limit / omega))
}

/// (60) on an arm with these joint ranges: one harmonic per joint at (60)'s omega.
pub fn derived_reference(qlim: &[Option<[f64; 2]>]) -> TrajectorySpec {
    let omega = PI / 5.0;
    let joints = qlim
        .iter()
        .enumerate()
        .map(|(i, lim)| {
            let (home, amplitude) = home_and_amplitude(*lim, DEFAULT_VELOCITY_LIMIT, omega);
            shape(i, amplitude, home)
        })
        .collect();
    TrajectorySpec::Harmonic { omega, joints }
}

/// q_d, q_d', q_d'' of a harmonic reference every [`DEMAND_STEP`] over `duration`, to `f`.
fn walk_harmonic(omega: f64, joints: &[HarmonicJoint], duration: f64, mut f: impl FnMut(f64, &DVector<f64>, &DVector<f64>, &DVector<f64>)) {
    let n = joints.len();
    let (mut q, mut qd, mut qdd) = (DVector::zeros(n), DVector::zeros(n), DVector::zeros(n));
    for k in 0..=(duration / DEMAND_STEP).round() as usize {
        let t = k as f64 * DEMAND_STEP;
        for (i, j) in joints.iter().enumerate() {
            let (s, c) = (omega * t + j.phase).sin_cos();
            let base = j.cos_amp * c + j.sin_amp * s;
            (q[i], qd[i], qdd[i]) = (base + j.offset, omega * (j.sin_amp * c - j.cos_amp * s), -omega * omega * base);
        }
        f(t, &q, &qd, &qdd);
    }
}

/// Peak |tau_i| of the inverse dynamics along the reference over `duration`, per joint, N m.
pub fn peak_demand(model: &Model, reference: &TrajectorySpec, duration: f64) -> Vec<f64> {
    peak_of_faulted(model, reference, duration, &[]).unwrap_or_else(|| vec![0.0; model.dof()])
}

/// Peak |tau_i| over the scenario's duration that a controller knowing the faults exactly would
/// command to keep the arm on its (harmonic) reference, N m: with the acceleration faults phi,
/// the torque faults f and the losses c of (1) at their profiles gamma,
/// `tau_i = (ID(q_d, q_d', q_d'' - phi) - f)_i / (1 - c_i gamma_i)`, the inverse dynamics of
/// the faulted plant. The ideal fault-tolerant demand, independent of any law. A total loss
/// (c gamma = 1) and the literal (SPEC erratum) kind have no such torque: they count as
/// infinite and as absent. None for a reference that is not harmonic or has not one joint per
/// model joint.
pub fn peak_faulted_demand(model: &Model, s: &Scenario) -> Option<Vec<f64>> {
    peak_of_faulted(model, &s.trajectory, s.timing.duration, &s.faults)
}

/// [`peak_faulted_demand`] of `faults` along `reference` (none: the fault-free demand, bit for
/// bit, since the faults' terms are then exactly 0 and 1).
fn peak_of_faulted(model: &Model, reference: &TrajectorySpec, duration: f64, faults: &[Fault]) -> Option<Vec<f64>> {
    let n = model.dof();
    let TrajectorySpec::Harmonic { omega, joints } = reference else { return None };
    if joints.len() != n {
        return None;
    }
    let mut data = Data::new(model);
    let mut peak = vec![0.0f64; n];
    let (mut acc, mut torque, mut kept) = (DVector::zeros(n), DVector::zeros(n), DVector::zeros(n));
    walk_harmonic(*omega, joints, duration, |t, q, qd, qdd| {
        acc.copy_from(qdd);
        torque.fill(0.0);
        kept.fill(1.0);
        for f in faults.iter().filter(|f| (1..=n).contains(&f.joint)) {
            let (j, g) = (f.joint - 1, f.profile.gamma(t));
            match &f.kind {
                FaultKind::Additive { signal } => acc[j] -= g * signal.eval(t),
                FaultKind::AdditiveTorque { signal } => torque[j] += g * signal.eval(t),
                FaultKind::LossOfEffectiveness { c } => kept[j] *= 1.0 - c * g,
                FaultKind::LiteralTorqueProportional { .. } => {}
            }
        }
        let id = model.rnea(&mut data, q, qd, &acc);
        for i in 0..n {
            let need = (id[i] - torque[i]).abs();
            peak[i] = peak[i].max(if kept[i] > 0.0 { need / kept[i] } else { f64::INFINITY });
        }
    });
    Some(peak)
}

impl Scenario {
    /// `paper-fault` on `model` (the arm `robot` names): reference inside the joint ranges,
    /// additive fault in N m on joint 1, the paper's losses on joints 2 and 3, paper's gains.
    pub fn paper_fault_on(name: &str, description: &str, robot: RobotSpec, model: &Model) -> Scenario {
        let n = model.dof();
        let qlim: Vec<Option<[f64; 2]>> = model.joints().iter().map(|j| j.qlim).collect();
        let mut s = Self::paper_fault();
        s.name = name.into();
        s.description = description.into();
        s.robot = robot;
        s.trajectory = derived_reference(&qlim);
        // The paper's +-0.1 rad start error, alternating, kept inside the margin the range leaves.
        let offset = |i: usize| {
            let size = qlim[i].map_or(0.1, |[lo, hi]| 0.1f64.min(0.25 * (hi - lo) * (1.0 - REFERENCE_RANGE_FRACTION)));
            if i.is_multiple_of(2) { size } else { -size }
        };
        s.initial = InitialState { position_offset: (0..n).map(offset).collect(), velocity: vec![0.0; n] };
        let scale = ADDITIVE_TORQUE_FRACTION * peak_demand(model, &s.trajectory, s.timing.duration)[0] / same_frequency_peak(&paper_additive_terms());
        let terms = paper_additive_terms().into_iter().map(|t| TrigTerm { sin: scale * t.sin, cos: scale * t.cos, omega: t.omega }).collect();
        s.faults = vec![fault(1, 10.0, FaultKind::AdditiveTorque { signal: TrigSeries { offset: 0.0, terms } })];
        s.faults.extend([(2, 0.5), (3, 0.35)].into_iter().filter(|&(j, _)| j <= n).map(|(j, c)| fault(j, 20.0, FaultKind::LossOfEffectiveness { c })));
        s.detection.threshold = vec![2.0; n];
        s.joint_limits.reference = ReferenceCheck::Error;
        s
    }

    /// `paper-fault` on a built-in rigid-body robot by [`Scenario::paper_fault_on`]'s rules.
    pub fn paper_fault_on_builtin(name: &str, description: &str, robot: &str) -> Option<Scenario> {
        let model = ftc_dynamics::builtin(engine_name(robot)?)?;
        let spec = RobotSpec { builtin: Some(robot.into()), dh: None, urdf: None, mjcf: None, tip_link: None, branches: None, lock: vec![] };
        Some(Self::paper_fault_on(name, description, spec, &model))
    }
}
