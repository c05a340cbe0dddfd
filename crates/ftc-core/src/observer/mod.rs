//! Fault-diagnosis observers of section 3: they observe q' and estimate the lumped term Omega.

pub mod adaptive_gain;
pub mod consistency;
pub mod detector;
pub mod filtered_bound;
pub mod fxtsmo;
pub mod fxtsosmo;
pub mod healthy_bound;
pub mod identification;
pub mod momentum;
pub mod ndo;
pub mod nuisance;

use nalgebra::{SMatrix, SVector};

use crate::robot::DynamicsTerms;

pub use adaptive_gain::{AdaptiveGain, AdaptiveGainParams};
pub use consistency::{classify, AlarmKind, ConsistencyParams, SensorConsistencyMonitor};
pub use detector::{DetectionDomain, DetectionScore, DetectionSummary, FaultDetector};
pub use fxtsmo::{FixedTimeSlidingModeObserver, FxtsmoParams};
pub use fxtsosmo::{Compensation, FixedTimeSuperTwistingObserver, FxtsosmoParams};
pub use filtered_bound::FilteredResidualBound;
pub use healthy_bound::{HealthyResidualBound, UncertaintySpec};
pub use identification::{FaultIdentifier, IdentificationParams, IdentifiedKind, JointIdentification};
pub use momentum::{GeneralizedMomentumObserver, MomentumParams};
pub use ndo::{NdoParams, NonlinearDisturbanceObserver};

/// What an observer is given at a sample t_k, held over [t_k, t_k + h] (SPEC section 3).
#[derive(Clone, Copy, Debug)]
pub struct ObserverInput<'a, const N: usize> {
    /// Measured q, rad.
    pub q: &'a SVector<f64, N>,
    /// Measured q', rad/s.
    pub qd: &'a SVector<f64, N>,
    /// The torque the observers are fed (the applied one unless `observer_torque` says
    /// otherwise), N m.
    pub tau: &'a SVector<f64, N>,
    /// The nominal model at the measurement: M(q) and C(q, q') q' + G(q).
    pub dynamics: &'a DynamicsTerms<N>,
    /// `M^-1 (tau - C q' - G)` for that torque, rad/s^2.
    pub nominal_acceleration: &'a SVector<f64, N>,
    /// `C(q, q')^T q' - G(q)` of the nominal model, N m: computed only when some observer
    /// asks for it ([`Observer::needs_momentum_drift`]), None otherwise.
    pub momentum_drift: Option<&'a SVector<f64, N>>,
}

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

    /// The whole state (k, rho, w_eq) of the FxTSOSMO's gain (26), from which
    /// `bounds::travel` bounds how fast its estimate can move; None for other observers.
    fn adaptive_gain(&self) -> Option<&AdaptiveGain<N>> {
        None
    }

    /// Joints whose adaptive gain (26) may not grow over the next `advance` (anti-windup while
    /// their torque is on a limit, see `online::AntiWindup`); cleared by passing all false.
    fn hold_gain_growth(&mut self, joints: &[bool; N]);

    /// Advances the observer over one sample of length h, inputs held (SPEC section 3).
    fn advance(&mut self, h: f64, input: &ObserverInput<'_, N>);

    /// The observer's residual in its own [`Observer::residual_unit`]: Omega_hat itself for
    /// the sliding-mode observers, the momentum residual r (N m) for the generalized-momentum
    /// observer, as the field thresholds it on real arms. A campaign's threshold grid tests
    /// this; the online block's detector tests Omega_hat (rad/s^2) for every observer, or
    /// [`Observer::fault_torque`] (N m) in the torque domain, so that one `[detection]
    /// threshold` applies to all.
    fn residual(&self) -> SVector<f64, N> {
        self.estimate()
    }

    /// The estimated fault torque, N m, given the nominal M(q) at the sample: `M Omega_hat`;
    /// the momentum observer's r itself (what `[detection] domain = "torque"` thresholds).
    fn fault_torque(&self, m: &SMatrix<f64, N, N>) -> SVector<f64, N> {
        m * self.estimate()
    }

    /// The unit of [`Observer::residual`].
    fn residual_unit(&self) -> &'static str {
        "rad/s^2"
    }

    /// K, 1/s, for a residual that follows what it observes through the first-order filter
    /// `r_(k+1) = (1 - K h) r_k + K h x_k` (the momentum observer, the NDO): the healthy bound
    /// passed through the same filter bounds it ([`FilteredResidualBound`]). None for the
    /// sliding-mode observers, whose residual is no linear filter.
    fn residual_bandwidth(&self) -> Option<f64> {
        None
    }

    /// Whether [`ObserverInput::momentum_drift`] must be computed for this observer.
    fn needs_momentum_drift(&self) -> bool {
        false
    }

    /// False once any internal state is non-finite.
    fn is_finite(&self) -> bool;

    /// A copy in the same state (see `Controller::fork`).
    fn fork(&self) -> Option<Box<dyn Observer<N>>> {
        None
    }
}
