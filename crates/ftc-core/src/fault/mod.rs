//! Faults and uncertainty of the plant (1), each a piece that knows where it enters.

pub mod profile;
pub mod signal;
pub mod friction;
pub mod sensor;

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

pub use friction::{Friction, FrictionTerm, JointFriction};
pub use profile::TimeProfile;
pub use signal::{TrigSeries, TrigTerm};
pub use sensor::{SensorFault, SensorFaultKind, SensorFaults};

/// What a fault does to its joint, and so where it enters (1) (SPEC section 1).
#[derive(Clone, Debug, PartialEq)]
pub enum FaultKind {
    /// `phi_i(t)`, acceleration units, added outside `M^-1` as (1) prints.
    Additive {
        /// phi_i(t), rad/s^2.
        signal: TrigSeries,
    },
    /// An additive actuator fault in torque units: the joint receives `tau_i + gamma f_i(t)`
    /// (inside `M^-1`, like tau_d; the additive faults of the field's fault classes, sized in
    /// N m).
    AdditiveTorque {
        /// f_i(t), N m.
        signal: TrigSeries,
    },
    /// `phi_i = -c tau_i` read as actuator loss of effectiveness: the joint receives
    /// `(1 - c gamma_i) tau_i` (torque units, inside `M^-1`).
    LossOfEffectiveness {
        /// c_i, the fraction of torque lost once the fault has developed, in [0, 1].
        c: f64,
    },
    /// `phi_i = -c tau_i` added to the acceleration, as (1) literally prints (SPEC erratum).
    LiteralTorqueProportional {
        /// c_i, rad/s^2 per N m.
        c: f64,
    },
}

/// One fault on one joint with its time profile (4). In scenario files the joint number is
/// 1-based and the fault is one flat table: `joint`, `onset`, `rate` (or `ramp`), `kind` and
/// the kind's parameters (`signal` or `c`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(from = "FaultRepr", into = "FaultRepr")]
pub struct Fault {
    /// The joint it acts on: 1-based in a scenario, 0-based once built into a plant's
    /// [`Uncertainty`].
    pub joint: usize,
    /// gamma_i(t - T_f) of (4).
    pub profile: TimeProfile,
    /// What it does and where it enters (1).
    pub kind: FaultKind,
}

/// The flat file form of [`Fault`] (serde cannot combine `flatten` with unknown-key checks).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
enum FaultRepr {
    Additive {
        joint: usize,
        onset: f64,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        rate: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        ramp: Option<f64>,
        signal: TrigSeries,
    },
    AdditiveTorque {
        joint: usize,
        onset: f64,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        rate: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        ramp: Option<f64>,
        signal: TrigSeries,
    },
    LossOfEffectiveness {
        joint: usize,
        onset: f64,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        rate: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        ramp: Option<f64>,
        c: f64,
    },
    LiteralTorqueProportional {
        joint: usize,
        onset: f64,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        rate: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        ramp: Option<f64>,
        c: f64,
    },
}

/// A fault without `rate` keeps 0 there (validation asks for a rate > 0 or a ramp); a ramp's
/// profile writes no rate back.
fn profile(onset: f64, rate: Option<f64>, ramp: Option<f64>) -> TimeProfile {
    TimeProfile { onset, rate: rate.unwrap_or(0.0), ramp }
}

impl From<FaultRepr> for Fault {
    fn from(r: FaultRepr) -> Self {
        let (joint, profile, kind) = match r {
            FaultRepr::Additive { joint, onset, rate, ramp, signal } => (joint, profile(onset, rate, ramp), FaultKind::Additive { signal }),
            FaultRepr::AdditiveTorque { joint, onset, rate, ramp, signal } => (joint, profile(onset, rate, ramp), FaultKind::AdditiveTorque { signal }),
            FaultRepr::LossOfEffectiveness { joint, onset, rate, ramp, c } => (joint, profile(onset, rate, ramp), FaultKind::LossOfEffectiveness { c }),
            FaultRepr::LiteralTorqueProportional { joint, onset, rate, ramp, c } => (joint, profile(onset, rate, ramp), FaultKind::LiteralTorqueProportional { c }),
        };
        Fault { joint, profile, kind }
    }
}

impl From<Fault> for FaultRepr {
    fn from(f: Fault) -> Self {
        let (joint, onset, ramp) = (f.joint, f.profile.onset, f.profile.ramp);
        let rate = (ramp.is_none() || f.profile.rate != 0.0).then_some(f.profile.rate);
        match f.kind {
            FaultKind::Additive { signal } => FaultRepr::Additive { joint, onset, rate, ramp, signal },
            FaultKind::AdditiveTorque { signal } => FaultRepr::AdditiveTorque { joint, onset, rate, ramp, signal },
            FaultKind::LossOfEffectiveness { c } => FaultRepr::LossOfEffectiveness { joint, onset, rate, ramp, c },
            FaultKind::LiteralTorqueProportional { c } => FaultRepr::LiteralTorqueProportional { joint, onset, rate, ramp, c },
        }
    }
}

/// Everything time-dependent in (1) at one instant, evaluated once per distinct time so the
/// RK4 stages that share a time share it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeInputs<const N: usize> {
    /// `1 - c gamma` per joint from losses of effectiveness (torque units).
    pub torque_scale: SVector<f64, N>,
    /// `c gamma` per joint from literal `-c tau` faults (acceleration per N m).
    pub literal_gain: SVector<f64, N>,
    /// Additive faults, rad/s^2.
    pub acceleration: SVector<f64, N>,
    /// tau_d(t), N m.
    pub disturbance: SVector<f64, N>,
}

/// Everything the nominal model does not know: faults, friction F (61), disturbance tau_d (62).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Uncertainty<const N: usize> {
    /// The faults, on 0-based joints.
    pub faults: Vec<Fault>,
    /// F(q, q') of (61), torque units, inside `M^-1`.
    pub friction: Option<Friction<N>>,
    /// tau_d(t) per joint, torque units, inside `M^-1`.
    pub disturbance: Option<[TrigSeries; N]>,
    /// Damping and dry friction of a mismatched plant (the scenario's `[plant]`).
    pub joint_friction: Option<JointFriction<N>>,
}

impl<const N: usize> Uncertainty<N> {
    /// The time-dependent inputs at t (faults' profiles (4) and signals, tau_d).
    #[inline]
    pub fn time_inputs(&self, t: f64) -> TimeInputs<N> {
        self.time_inputs_with(t, |_, s| s.eval(t), |_, s| s.eval(t))
    }

    /// [`Uncertainty::time_inputs`] with the additive faults' signals (by fault index) and the
    /// disturbance (by joint) valued at t by the caller, who may hold them already (plants in
    /// lanes sharing a signal); a signal is asked for only when its fault acts.
    #[inline(always)]
    pub fn time_inputs_with(&self, t: f64, signal: impl Fn(usize, &TrigSeries) -> f64, disturbance: impl Fn(usize, &TrigSeries) -> f64) -> TimeInputs<N> {
        let mut u: TimeInputs<N> = TimeInputs {
            torque_scale: SVector::repeat(1.0),
            literal_gain: SVector::zeros(),
            acceleration: SVector::zeros(),
            disturbance: SVector::zeros(),
        };
        let (mut added_torque, mut torque_faults) = (SVector::<f64, N>::zeros(), false);
        for (i, f) in self.faults.iter().enumerate() {
            let gamma = f.profile.gamma(t);
            if gamma == 0.0 {
                continue;
            }
            match &f.kind {
                FaultKind::Additive { signal: s } => u.acceleration[f.joint] += gamma * signal(i, s),
                FaultKind::AdditiveTorque { signal: s } => {
                    added_torque[f.joint] += gamma * signal(i, s);
                    torque_faults = true;
                }
                FaultKind::LossOfEffectiveness { c } => u.torque_scale[f.joint] -= c * gamma,
                FaultKind::LiteralTorqueProportional { c } => u.literal_gain[f.joint] += c * gamma,
            }
        }
        if let Some(d) = &self.disturbance {
            for (j, (ui, di)) in u.disturbance.iter_mut().zip(d.iter()).enumerate() {
                *ui = disturbance(j, di);
            }
        }
        // (1) subtracts tau_d: a torque the actuator adds is a negative disturbance (kept off the
        // sum when there is none, so runs without such faults stay bit for bit what they were).
        if torque_faults {
            u.disturbance -= added_torque;
        }
        u
    }

    /// Whether `other` has the same fault signals (fault by fault, whatever the profiles) and
    /// disturbance: then both value them alike at any time, bit for bit.
    pub fn same_signals(&self, other: &Self) -> bool {
        fn signal(f: &Fault) -> Option<&TrigSeries> {
            match &f.kind {
                FaultKind::Additive { signal } | FaultKind::AdditiveTorque { signal } => Some(signal),
                _ => None,
            }
        }
        self.faults.len() == other.faults.len() && self.faults.iter().zip(&other.faults).all(|(a, b)| signal(a) == signal(b)) && self.disturbance == other.disturbance
    }

    /// Whether [`Uncertainty::friction_torque`] can be nonzero.
    pub fn has_friction(&self) -> bool {
        self.friction.is_some() || self.joint_friction.is_some()
    }

    /// F(q, q') of (61) plus the plant's joint friction, zero if the scenario has neither.
    #[inline]
    pub fn friction_torque(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SVector<f64, N> {
        let f = self.model_friction_torque(q, qd);
        match &self.joint_friction {
            Some(j) => f + j.torque(qd),
            None => f,
        }
    }

    /// F(q, q') of (61) alone (what a plant with its own joint friction, MuJoCo, is given).
    #[inline]
    pub fn model_friction_torque(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SVector<f64, N> {
        match &self.friction {
            Some(f) => f.torque(q, qd),
            None => SVector::zeros(),
        }
    }
}
