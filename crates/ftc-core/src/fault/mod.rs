//! Faults and uncertainty of the plant (1), each a piece that knows where it enters.

pub mod profile;
pub mod signal;
pub mod friction;

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

pub use friction::{Friction, FrictionTerm};
pub use profile::TimeProfile;
pub use signal::{TrigSeries, TrigTerm};

/// What a fault does to its joint, and so where it enters (1) (SPEC section 1).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum FaultKind {
    /// `phi_i(t)`, acceleration units, added outside `M^-1` as (1) prints.
    Additive { signal: TrigSeries },
    /// `phi_i = -c tau_i` read as actuator loss of effectiveness: the joint receives
    /// `(1 - c gamma_i) tau_i` (torque units, inside `M^-1`).
    LossOfEffectiveness { c: f64 },
    /// `phi_i = -c tau_i` added to the acceleration, as (1) literally prints (SPEC erratum).
    LiteralTorqueProportional { c: f64 },
}

/// One fault on one joint (0-based index) with its time profile (4).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fault {
    pub joint: usize,
    pub profile: TimeProfile,
    #[serde(flatten)]
    pub kind: FaultKind,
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
    pub faults: Vec<Fault>,
    pub friction: Option<Friction<N>>,
    /// tau_d(t) per joint, torque units, inside `M^-1`.
    pub disturbance: Option<[TrigSeries; N]>,
}

impl<const N: usize> Uncertainty<N> {
    /// The time-dependent inputs at t (faults' profiles (4) and signals, tau_d).
    #[inline]
    pub fn time_inputs(&self, t: f64) -> TimeInputs<N> {
        let mut u: TimeInputs<N> = TimeInputs {
            torque_scale: SVector::repeat(1.0),
            literal_gain: SVector::zeros(),
            acceleration: SVector::zeros(),
            disturbance: SVector::zeros(),
        };
        for f in &self.faults {
            let gamma = f.profile.gamma(t);
            if gamma == 0.0 {
                continue;
            }
            match &f.kind {
                FaultKind::Additive { signal } => u.acceleration[f.joint] += gamma * signal.eval(t),
                FaultKind::LossOfEffectiveness { c } => u.torque_scale[f.joint] -= c * gamma,
                FaultKind::LiteralTorqueProportional { c } => u.literal_gain[f.joint] += c * gamma,
            }
        }
        if let Some(d) = &self.disturbance {
            for (ui, di) in u.disturbance.iter_mut().zip(d.iter()) {
                *ui = di.eval(t);
            }
        }
        u
    }

    /// F(q, q') of (61), zero if the scenario has no friction.
    #[inline]
    pub fn friction_torque(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SVector<f64, N> {
        match &self.friction {
            Some(f) => f.torque(q, qd),
            None => SVector::zeros(),
        }
    }
}
