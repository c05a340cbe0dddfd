//! Conventional sliding-mode control with a boundary layer (Slotine and Li, Applied Nonlinear
//! Control, 1991, ch. 7): `s = e' + Lambda e` (7.3), `tau = M (q_d'' - Lambda e' - Omega_c -
//! K sat(s / phi)) + C q' + G` with the saturation of section 7.2, e = q - q_d as in the CTC.
//! Inside the layer on the exact model `e'' + (Lambda + K/phi) e' + (K Lambda/phi) e = 0`.

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use super::{linear_surface_torque, Controller, Reference};
use crate::math::sat_layer;
use crate::robot::DynamicsTerms;
use crate::state::JointState;

/// The boundary-layer SMC's gains. Defaults: Lambda = 10 1/s, the CTC's Kd (the same weight
/// of e' against e); K = 51 rad/s^2, the NFTSMC's reaching gain (= Gamma + a of the GFxTSMC,
/// for a fair comparison); phi = 0.5 rad/s, so the layer's pole -K/phi = -102 1/s lies a
/// decade above Lambda, with h K / phi = 0.1 at h = 1 ms, far inside the sampled layer's
/// limit of 2.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SmcBoundaryLayerParams {
    /// Lambda of `s = e' + Lambda e`, 1/s.
    pub lam: f64,
    /// Switching gain K, rad/s^2.
    pub k: f64,
    /// Boundary-layer width phi, rad/s.
    pub phi: f64,
}

impl Default for SmcBoundaryLayerParams {
    fn default() -> Self {
        Self { lam: 10.0, k: 51.0, phi: 0.5 }
    }
}

/// The boundary-layer SMC; it subtracts a driving observer's compensation.
#[derive(Clone, Debug)]
pub struct BoundaryLayerSmc {
    /// Its gains.
    pub p: SmcBoundaryLayerParams,
}

impl<const N: usize> Controller<N> for BoundaryLayerSmc {
    fn fork(&self) -> Option<Box<dyn Controller<N>>> {
        Some(Box::new(self.clone()))
    }

    fn name(&self) -> &'static str {
        "smc"
    }

    fn uses_compensation(&self) -> bool {
        true
    }

    fn torque(&mut self, x: &JointState<N>, r: &Reference<N>, d: &DynamicsTerms<N>, comp: &SVector<f64, N>) -> SVector<f64, N> {
        let p = self.p;
        linear_surface_torque(x, r, d, comp, p.lam, |_, s| -p.k * sat_layer(s, p.phi))
    }
}
