//! L, the bound on |dOmega/dt| that the FxTSOSMO bound (23) needs, from a scenario's data.
//!
//! Omega_i = (M^-1 (-F - tau_d - c gamma tau))_i + sum of joint i's additive faults gamma phi
//! (SPEC section 4). Only the additive faults are known functions of time: for them
//! `d/dt (gamma phi) = gamma' phi + gamma phi'`, evaluated exactly (closed-form derivatives)
//! on a time grid over the run's duration, with the onset instants themselves on the grid,
//! where `gamma'` jumps to r and contributes `r |phi(T_f)|`. Every other term depends on the
//! state or the torque, so its rate is not known before the run: losses of effectiveness
//! (which reach every joint through M^-1), the literal `-c tau` faults, friction, tau_d.

use serde::Serialize;

use crate::fault::{FaultKind, TimeProfile, TrigSeries};
use crate::scenario::{Scenario, PAPER_JOINTS};

/// A term of Omega_i whose rate depends on the state or the torque.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StateTerm {
    /// When it starts acting, s.
    pub start: f64,
    /// What the term is and why its rate is unknown.
    pub what: String,
}

/// What is known about |dOmega_i/dt| for one joint over the scenario's duration.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JointRate {
    /// 1-based.
    pub joint: usize,
    /// sup |d/dt sum gamma phi| of the joint's additive faults, onsets included, rad/s^3.
    pub additive: f64,
    /// sup |sum gamma phi'|: the rate of the fault signals once on, without the onset term,
    /// rad/s^3.
    pub additive_smooth: f64,
    /// sup |sum gamma phi|, rad/s^2.
    pub additive_max_abs: f64,
    /// sup |dOmega_i/dt| before any state-dependent term starts: L is at least this, rad/s^3.
    pub lower_bound: f64,
    /// The terms of Omega_i whose rate the data do not give.
    pub state_dependent: Vec<StateTerm>,
    /// L itself, rad/s^3: known only when no term depends on the state.
    pub l: Option<f64>,
}

fn d_dt(s: &TrigSeries, t: f64) -> f64 {
    s.terms.iter().map(|k| k.omega * (k.sin * (k.omega * t).cos() - k.cos * (k.omega * t).sin())).sum()
}

/// `gamma'(t)`, the right derivative at the onset.
fn gamma_rate(p: &TimeProfile, t: f64) -> f64 {
    if t < p.onset {
        return 0.0;
    }
    match p.ramp {
        // A step has no finite rate; `state_terms` withdraws L for it.
        Some(ramp) if ramp > 0.0 => {
            if t < p.onset + ramp {
                1.0 / ramp
            } else {
                0.0
            }
        }
        Some(_) => 0.0,
        None => p.rate * (-p.rate * (t - p.onset)).exp(),
    }
}

/// Grid step: a fiftieth of the fastest time scale among the faults, at most 1 ms; the sup of
/// a sinusoid sampled that finely is within (omega dt)^2/2 < 2e-4 of the true one.
fn grid(s: &Scenario) -> Vec<f64> {
    let mut fastest: f64 = 1.0;
    for f in &s.faults {
        fastest = fastest.max(match f.profile.ramp {
            Some(ramp) if ramp > 0.0 => 1.0 / ramp,
            Some(_) => 1.0,
            None => f.profile.rate,
        });
        if let FaultKind::Additive { signal } = &f.kind {
            for k in &signal.terms {
                fastest = fastest.max(k.omega.abs());
            }
        }
    }
    let duration = s.timing.duration;
    let dt = (0.02 / fastest).min(1e-3);
    let n = (duration / dt).ceil() as usize;
    let mut t: Vec<f64> = (0..=n).map(|k| (k as f64 * dt).min(duration)).collect();
    t.extend(s.faults.iter().map(|f| f.profile.onset).filter(|&o| o <= duration));
    t.sort_by(f64::total_cmp);
    t
}

fn state_terms(s: &Scenario, joint: usize) -> Vec<StateTerm> {
    let mut v = Vec::new();
    if s.friction.is_some() {
        v.push(StateTerm { start: 0.0, what: "friction F(q, q') (61) depends on the state".into() });
    }
    if s.disturbance.is_some() {
        v.push(StateTerm { start: 0.0, what: "tau_d(t) (62) enters through M(q)^-1, which depends on the state".into() });
    }
    for f in &s.faults {
        let on = f.profile.onset;
        if f.profile.ramp == Some(0.0) && f.joint == joint {
            v.push(StateTerm { start: on, what: format!("a step fault on joint {joint} at {on} s: dOmega/dt has no bound at its onset") });
        }
        match f.kind {
            FaultKind::AdditiveTorque { .. } => v.push(StateTerm {
                start: on,
                what: format!("an additive torque fault on joint {} from {on} s enters through M(q)^-1, which depends on the state", f.joint),
            }),
            FaultKind::LossOfEffectiveness { c } => v.push(StateTerm {
                start: on,
                what: format!("loss of effectiveness c = {c} on joint {} from {on} s: -M^-1 c gamma tau depends on the torque and reaches every joint through M^-1", f.joint),
            }),
            FaultKind::LiteralTorqueProportional { c } if f.joint == joint => {
                v.push(StateTerm { start: on, what: format!("literal -{c} tau_{joint} from {on} s depends on the torque") })
            }
            _ => {}
        }
    }
    v
}

/// Per joint, what the scenario's data say about L (joints 1-based, as in the scenario).
pub fn joint_rates(s: &Scenario) -> Vec<JointRate> {
    let t = grid(s);
    (1..=PAPER_JOINTS)
        .map(|joint| {
            let additive: Vec<(&TimeProfile, &TrigSeries)> = s
                .faults
                .iter()
                .filter(|f| f.joint == joint)
                .filter_map(|f| match &f.kind {
                    FaultKind::Additive { signal } => Some((&f.profile, signal)),
                    _ => None,
                })
                .collect();
            let state_dependent = state_terms(s, joint);
            let unknown_from = state_dependent.iter().map(|x| x.start).fold(f64::INFINITY, f64::min);
            let (mut rate, mut smooth, mut max_abs, mut lower) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
            for &ti in &t {
                let (mut r, mut sm, mut v) = (0.0, 0.0, 0.0);
                for (p, sig) in &additive {
                    let g = p.gamma(ti);
                    let phi = sig.eval(ti);
                    r += gamma_rate(p, ti) * phi + g * d_dt(sig, ti);
                    sm += g * d_dt(sig, ti);
                    v += g * phi;
                }
                rate = rate.max(r.abs());
                smooth = smooth.max(sm.abs());
                max_abs = max_abs.max(v.abs());
                if ti < unknown_from {
                    lower = lower.max(r.abs());
                }
            }
            let l = state_dependent.is_empty().then_some(rate);
            JointRate { joint, additive: rate, additive_smooth: smooth, additive_max_abs: max_abs, lower_bound: lower, state_dependent, l }
        })
        .collect()
}
