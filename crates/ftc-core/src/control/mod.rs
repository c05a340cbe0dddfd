//! Controllers of section 4, the two baselines of section 5 and five baselines the field
//! uses (boundary-layer, super-twisting and adaptive-gain SMC, time-delay estimation, ADRC),
//! all producing joint torque.

pub mod adaptive_smc;
pub mod adrc;
pub mod ctc;
pub mod gfxtsmc;
pub mod nftsmc;
pub mod smc_boundary_layer;
pub mod super_twisting;
pub mod tde;

use nalgebra::SVector;

pub use adaptive_smc::{AdaptiveSmc, AdaptiveSmcParams};
pub use adrc::{Adrc, AdrcParams};
pub use ctc::{ComputedTorque, CtcParams};
pub use gfxtsmc::{GfxtsmcParams, NonsingularFixedTimeSmc};
pub use nftsmc::{NftsmcParams, NonsingularFastTerminalSmc};
pub use smc_boundary_layer::{BoundaryLayerSmc, SmcBoundaryLayerParams};
pub use super_twisting::{SuperTwistingParams, SuperTwistingSmc};
pub use tde::{TdeParams, TimeDelayControl};

use crate::state::JointState;
use crate::robot::DynamicsTerms;

/// Desired joint trajectory at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reference<const N: usize> {
    /// q_d = x_d, rad.
    pub q: SVector<f64, N>,
    /// q_d', rad/s.
    pub qd: SVector<f64, N>,
    /// q_d'', rad/s^2.
    pub qdd: SVector<f64, N>,
}

/// A controller block. Inputs: the sampled state, the reference, the nominal model at the
/// sampled state and the driving observer's compensation (zero if none); output: tau.
pub trait Controller<const N: usize>: Send {
    /// Short name used in outputs and on the command line, e.g. `gfxtsmc`.
    fn name(&self) -> &'static str;

    /// Whether the law subtracts an observer's compensation (only then can one drive it).
    fn uses_compensation(&self) -> bool;

    /// tau, N m, from the sampled state, the reference, the nominal M and C q' + G at the
    /// sampled state, and the compensation Omega_c, rad/s^2 (zero when no observer drives).
    fn torque(&mut self, x: &JointState<N>, r: &Reference<N>, nominal: &DynamicsTerms<N>, compensation: &SVector<f64, N>) -> SVector<f64, N>;

    /// A copy in the same state, to continue a shared run prefix; None for a law that
    /// cannot be copied (one written in Python), whose runs then go from the start.
    fn fork(&self) -> Option<Box<dyn Controller<N>>> {
        None
    }

    /// Back to the state before the first sample (integrators, adapted gains, delayed
    /// samples); nothing for a law without state.
    fn reset(&mut self) {}

    /// The time since the previous sample, s, given before [`Controller::torque`]: the online
    /// block's measured interval (exactly h on a regular clock). A law with state integrates
    /// it over this interval; until told, over its construction's h.
    fn set_interval(&mut self, dt: f64) {
        let _ = dt;
    }
}

/// The linear sliding variable `s = e' + Lambda e` (Slotine and Li 1991, (7.3) for n = 2),
/// rad/s, of one joint's e = q - q_d (rad) and e' (rad/s).
#[inline]
pub fn linear_surface(e: f64, ed: f64, lam: f64) -> f64 {
    ed + lam * e
}

/// `tau = M (q_d'' - Lambda e' - Omega_c + v) + C q' + G` for the laws on the linear surface,
/// with `v = reaching(i, s_i)` each joint's reaching term, rad/s^2: on the exact model s' = v
/// plus what the model and the compensation miss.
#[inline]
pub fn linear_surface_torque<const N: usize>(x: &JointState<N>, r: &Reference<N>, d: &DynamicsTerms<N>, comp: &SVector<f64, N>, lam: f64, mut reaching: impl FnMut(usize, f64) -> f64) -> SVector<f64, N> {
    let v = SVector::<f64, N>::from_fn(|i, _| {
        let (e, ed) = (x.q[i] - r.q[i], x.qd[i] - r.qd[i]);
        r.qdd[i] - lam * ed - comp[i] + reaching(i, linear_surface(e, ed, lam))
    });
    d.m * v + d.bias
}
