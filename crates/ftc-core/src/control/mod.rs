//! Controllers of section 4 and the two baselines of section 5, all producing joint torque.

pub mod ctc;
pub mod gfxtsmc;
pub mod nftsmc;

use nalgebra::SVector;

pub use ctc::{ComputedTorque, CtcParams};
pub use gfxtsmc::{GfxtsmcParams, NonsingularFixedTimeSmc};
pub use nftsmc::{NftsmcParams, NonsingularFastTerminalSmc};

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
}
