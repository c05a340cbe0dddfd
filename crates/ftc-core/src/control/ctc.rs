//! Computed-torque control (ref. \[40\]): `tau = M (q_d'' - Kd e' - Kp e) + C q' + G`.

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use super::{Controller, Reference};
use crate::state::JointState;
use crate::robot::DynamicsTerms;

/// The CTC's gains (SPEC section 5: Kp = 200, Kd = 10).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CtcParams {
    /// Kp, 1/s^2.
    pub kp: f64,
    /// Kd, 1/s.
    pub kd: f64,
}

impl Default for CtcParams {
    fn default() -> Self {
        Self { kp: 200.0, kd: 10.0 }
    }
}

/// The CTC baseline of section 5; no fault compensation.
#[derive(Clone, Debug)]
pub struct ComputedTorque {
    /// Its gains.
    pub p: CtcParams,
}

impl<const N: usize> Controller<N> for ComputedTorque {
    fn fork(&self) -> Option<Box<dyn Controller<N>>> {
        Some(Box::new(self.clone()))
    }

    fn name(&self) -> &'static str {
        "ctc"
    }

    fn uses_compensation(&self) -> bool {
        false
    }

    fn torque(&mut self, x: &JointState<N>, r: &Reference<N>, d: &DynamicsTerms<N>, _c: &SVector<f64, N>) -> SVector<f64, N> {
        let e = x.q - r.q;
        let ed = x.qd - r.qd;
        d.m * (r.qdd - ed * self.p.kd - e * self.p.kp) + d.bias
    }
}
