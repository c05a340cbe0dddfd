//! Fault-diagnosis observers of section 3: they observe q' and estimate the lumped term Omega.

pub mod adaptive_gain;
pub mod consistency;
pub mod detector;
pub mod fxtsmo;
pub mod fxtsosmo;
pub mod identification;

use nalgebra::SVector;

pub use adaptive_gain::{AdaptiveGain, AdaptiveGainParams};
pub use consistency::{classify, AlarmKind, ConsistencyParams, SensorConsistencyMonitor};
pub use detector::{DetectionScore, DetectionSummary, FaultDetector};
pub use fxtsmo::{FixedTimeSlidingModeObserver, FxtsmoParams};
pub use fxtsosmo::{Compensation, FixedTimeSuperTwistingObserver, FxtsosmoParams};
pub use identification::{FaultIdentifier, IdentifiedKind, JointIdentification};

/// An observer block. Inputs: measured q' and the nominal acceleration `M^-1 tau + f`
/// (both held over a sample); output: the estimate of Omega and the compensation a
/// controller driven by it subtracts.
pub trait Observer<const N: usize>: Send {
    /// Short name used in outputs, e.g. `fxtsosmo`.
    fn name(&self) -> &'static str;

    /// Restarts from `v(0) = q'(0)` and the initial adaptive gain.
    fn reset(&mut self, qd0: &SVector<f64, N>);

    /// Omega_hat.
    fn estimate(&self) -> SVector<f64, N>;

    /// What a controller driven by this observer subtracts, at the measured velocity `qd`.
    fn compensation(&self, qd: &SVector<f64, N>) -> SVector<f64, N> {
        let _ = qd;
        self.estimate()
    }

    /// The adaptive sliding gain k(t) of (26).
    fn gain(&self) -> SVector<f64, N>;

    /// Joints whose adaptive gain (26) may not grow over the next `advance` (anti-windup while
    /// their torque is on a limit, see `online::AntiWindup`); cleared by passing all false.
    fn hold_gain_growth(&mut self, joints: &[bool; N]);

    /// Advances the observer over one sample of length h, inputs held (SPEC section 3).
    fn advance(&mut self, h: f64, qd: &SVector<f64, N>, nominal_acceleration: &SVector<f64, N>);

    /// False once any internal state is non-finite.
    fn is_finite(&self) -> bool;

    /// A copy in the same state (see `Controller::fork`).
    fn fork(&self) -> Option<Box<dyn Observer<N>>> {
        None
    }
}
