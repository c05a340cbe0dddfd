//! The adaptive threshold's bound (beyond the paper): how large a healthy arm's residual can
//! be at this state, from the model's declared uncertainty (`[uncertainty]`).
//!
//! A true arm within the uncertainty is `(M + dM) a + b + db + tau_f = tau_p`, the model's
//! nominal acceleration `a_n = M^-1 (tau - b)` for the torque `tau` the observers are fed. Its
//! lumped term is then exactly
//!
//! `Omega = a - a_n = -M^-1 (dM a + db + tau_f + tau - tau_p)`,
//!
//! and the momentum residual converges to the torque in the brackets. Each part is bounded
//! per joint by a difference of two model evaluations, exact because each uncertainty enters
//! the dynamics linearly: the motor inertia `(1 + e) Jm` with `|e| <= A` gives `dM a` of at
//! most `|tau_A(a) - tau(a)|` (`tau_X(a) = M_X a + b_X`, the model X at the same state); a
//! point mass `m` in `[0, P]` at the tool, whose inertial parameters are linear in m, at most
//! `|tau_P(a) - tau(a)|`; friction at most `damping |q'| + frictionloss`; an actuation delay
//! of D samples at most `|tau_k - tau_(k-D)|`. The regressor would bound independent errors of
//! every inertial parameter as well, but needs one model evaluation per parameter: the
//! declared uncertainties are the ones a campaign's plants carry, two evaluations per sample.
//! The bound in the acceleration residual's unit is `|M^-1| B` (entrywise absolute values).
//! Observers follow Omega with a lag, so both bounds are held: each decays from its last
//! peak with the time constant `hold`.

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use crate::robot::{DynamicsTerms, MismatchError, MismatchedModel, RobotModel};

/// What the model may get wrong, as declared for the adaptive threshold (`[uncertainty]`):
/// every true arm within it gives a healthy residual under the bound of
/// [`HealthyResidualBound`]. The fields mirror `[plant]`'s, as bounds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UncertaintySpec {
    /// Largest viscous damping per joint, N m s/rad; empty: none.
    #[serde(default)]
    pub damping: Vec<f64>,
    /// Largest dry friction per joint, N m; empty: none.
    #[serde(default)]
    pub frictionloss: Vec<f64>,
    /// Largest relative error of the motors' reflected inertia, either sign.
    #[serde(default)]
    pub armature_error: f64,
    /// Largest point mass at the tool, kg (from none up to it).
    #[serde(default)]
    pub payload: f64,
    /// Samples of actuation delay the plant may have.
    #[serde(default)]
    pub actuation_delay: usize,
    /// Time constant with which the bound decays from its last peak, s: the observers follow
    /// Omega with a lag.
    #[serde(default = "default_uncertainty_hold")]
    pub hold: f64,
}

/// 50 ms: beyond the paper's 20 ms dwell and the FxTSMO filter's time constant.
pub fn default_uncertainty_hold() -> f64 {
    0.05
}

impl Default for UncertaintySpec {
    fn default() -> Self {
        Self { damping: vec![], frictionloss: vec![], armature_error: 0.0, payload: 0.0, actuation_delay: 0, hold: default_uncertainty_hold() }
    }
}

/// The bound's state: the corner models, the fed torques of the delay, the held bounds.
#[derive(Clone, Debug)]
pub struct HealthyResidualBound<R, const N: usize> {
    armature: Option<R>,
    payload: Option<R>,
    damping: [f64; N],
    frictionloss: [f64; N],
    /// The last D fed torques, oldest at `next` once the ring is full.
    past: Vec<SVector<f64, N>>,
    next: usize,
    decay: f64,
    acceleration: SVector<f64, N>,
    torque: SVector<f64, N>,
}

impl<R: RobotModel<N> + MismatchedModel, const N: usize> HealthyResidualBound<R, N> {
    /// The bound for arms within `u` around `nominal`, sampled every `h` s. Fails when the
    /// model cannot carry the uncertainty (e.g. a payload on the closed-form arm).
    pub fn new(nominal: &R, u: &UncertaintySpec, h: f64) -> Result<Self, MismatchError> {
        let rename = |field: &'static str| move |e: MismatchError| MismatchError { field, ..e };
        let armature = (u.armature_error != 0.0).then(|| nominal.mismatched(u.armature_error, 0.0).map_err(rename("uncertainty.armature_error"))).transpose()?;
        let payload = (u.payload != 0.0).then(|| nominal.mismatched(0.0, u.payload).map_err(rename("uncertainty.payload"))).transpose()?;
        let per_joint = |v: &[f64]| std::array::from_fn(|i| v.get(i).copied().unwrap_or(0.0));
        Ok(Self {
            armature,
            payload,
            damping: per_joint(&u.damping),
            frictionloss: per_joint(&u.frictionloss),
            past: vec![SVector::zeros(); u.actuation_delay],
            next: 0,
            decay: (-h / u.hold).exp(),
            acceleration: SVector::zeros(),
            torque: SVector::zeros(),
        })
    }
}

impl<R: RobotModel<N>, const N: usize> HealthyResidualBound<R, N> {
    /// Nothing held, no torque fed yet.
    pub fn reset(&mut self) {
        self.past.iter_mut().for_each(|t| *t = SVector::zeros());
        self.next = 0;
        self.acceleration = SVector::zeros();
        self.torque = SVector::zeros();
    }

    /// The bound at a sample: measured `q`, `qd`, the acceleration `a` the arm is taken to
    /// have, the torque `tau` the observers are fed and the nominal model there.
    pub fn update(&mut self, q: &SVector<f64, N>, qd: &SVector<f64, N>, a: &SVector<f64, N>, tau: &SVector<f64, N>, nominal: &DynamicsTerms<N>) {
        let model_torque = nominal.m * a + nominal.bias;
        let corner = |model: &Option<R>| model.as_ref().map_or(SVector::zeros(), |r| {
            let d = r.dynamics(q, qd);
            (d.m * a + d.bias - model_torque).abs()
        });
        let mut b = corner(&self.armature) + corner(&self.payload);
        for i in 0..N {
            b[i] += self.damping[i] * qd[i].abs() + self.frictionloss[i];
        }
        if let Some(oldest) = self.past.get_mut(self.next) {
            b += (tau - *oldest).abs();
            *oldest = *tau;
            self.next = (self.next + 1) % self.past.len();
        }
        let to_acceleration = nominal.m.try_inverse().map_or(SVector::repeat(f64::INFINITY), |inv| inv.abs() * b);
        for i in 0..N {
            self.torque[i] = b[i].max(self.torque[i] * self.decay);
            self.acceleration[i] = to_acceleration[i].max(self.acceleration[i] * self.decay);
        }
    }

    /// The bound on a healthy Omega_hat (and on every residual in rad/s^2).
    pub fn acceleration(&self) -> &SVector<f64, N> {
        &self.acceleration
    }

    /// The bound on a healthy momentum residual, N m.
    pub fn torque(&self) -> &SVector<f64, N> {
        &self.torque
    }

    /// The bound in `unit` (an observer's `residual_unit`).
    pub fn in_unit(&self, unit: &str) -> &SVector<f64, N> {
        if unit == "N m" {
            &self.torque
        } else {
            &self.acceleration
        }
    }
}
