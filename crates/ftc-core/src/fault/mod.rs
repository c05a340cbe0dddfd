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

/// The effect of all faults at one instant: a per-joint torque scale and an acceleration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaultEffect<const N: usize> {
    pub torque_scale: SVector<f64, N>,
    pub acceleration: SVector<f64, N>,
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
    /// Fault effect at time t for the held torque tau.
    #[inline]
    pub fn fault_effect(&self, t: f64, tau: &SVector<f64, N>) -> FaultEffect<N> {
        let mut torque_scale = SVector::<f64, N>::repeat(1.0);
        let mut acceleration = SVector::<f64, N>::zeros();
        for f in &self.faults {
            let gamma = f.profile.gamma(t);
            if gamma == 0.0 {
                continue;
            }
            match &f.kind {
                FaultKind::Additive { signal } => acceleration[f.joint] += gamma * signal.eval(t),
                FaultKind::LossOfEffectiveness { c } => torque_scale[f.joint] -= c * gamma,
                FaultKind::LiteralTorqueProportional { c } => acceleration[f.joint] -= c * gamma * tau[f.joint],
            }
        }
        FaultEffect { torque_scale, acceleration }
    }

    /// `F(q, q') + tau_d(t)`: the torque that uncertainty subtracts inside `M^-1`.
    #[inline]
    pub fn resisting_torque(&self, t: f64, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SVector<f64, N> {
        let mut r = match &self.friction {
            Some(f) => f.torque(q, qd),
            None => SVector::zeros(),
        };
        if let Some(d) = &self.disturbance {
            for (ri, di) in r.iter_mut().zip(d.iter()) {
                *ri += di.eval(t);
            }
        }
        r
    }
}
