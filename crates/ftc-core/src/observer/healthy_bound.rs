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
//! of up to D samples at most `max_(d <= D) |tau_k - tau_(k-d)|`. The regressor would bound independent errors of
//! every inertial parameter as well, but needs one model evaluation per parameter: the
//! declared uncertainties are the ones a campaign's plants carry, two evaluations per sample.
//! The bound in the acceleration residual's unit is `|M^-1| B` (entrywise absolute values).
//! The sliding-mode observers follow Omega with a lag no linear law describes, so for them
//! both bounds are held: each decays from its last peak with the time constant `hold`. A
//! residual that is a first-order filter of what it observes (the momentum observer, the
//! NDO) gets the model's part held and the delay's own response instead (`filtered_bound`).

use nalgebra::{SMatrix, SVector};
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
    /// Samples of actuation delay the plant may have (any number up to it).
    #[serde(default)]
    pub actuation_delay: usize,
    /// Time constant with which the bound decays from its last peak, s: the sliding-mode
    /// observers follow Omega with a lag (for a linear observer, the delay's part is filtered
    /// instead).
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
    /// The last D fed torques; tau_(k-d) at `(next + D - d) % D` once the ring is full.
    past: Vec<SVector<f64, N>>,
    next: usize,
    decay: f64,
    acceleration: SVector<f64, N>,
    torque: SVector<f64, N>,
    /// The model's part alone (inertia, payload, friction), held: a linear observer's bound
    /// adds the delay's own response to it ([`super::FilteredResidualBound`]).
    model_acceleration: SVector<f64, N>,
    model_torque: SVector<f64, N>,
    /// `tau_(k-d) - tau_k` for d = 1..D at this sample: what a plant d samples late received
    /// beyond what the observers were fed.
    late: Vec<SVector<f64, N>>,
    mass: SMatrix<f64, N, N>,
    inverse: SMatrix<f64, N, N>,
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
            model_acceleration: SVector::zeros(),
            model_torque: SVector::zeros(),
            late: vec![SVector::zeros(); u.actuation_delay],
            mass: SMatrix::zeros(),
            inverse: SMatrix::zeros(),
        })
    }
}

impl<R: RobotModel<N>, const N: usize> HealthyResidualBound<R, N> {
    /// Nothing held, no torque fed yet.
    pub fn reset(&mut self) {
        self.past.iter_mut().for_each(|t| *t = SVector::zeros());
        self.late.iter_mut().for_each(|t| *t = SVector::zeros());
        self.next = 0;
        self.acceleration = SVector::zeros();
        self.torque = SVector::zeros();
        self.model_acceleration = SVector::zeros();
        self.model_torque = SVector::zeros();
    }

    /// The bound at a sample: measured `q`, `qd`, the acceleration `a` the arm is taken to
    /// have, the torque `tau` the observers are fed and the nominal model there.
    pub fn update(&mut self, q: &SVector<f64, N>, qd: &SVector<f64, N>, a: &SVector<f64, N>, tau: &SVector<f64, N>, nominal: &DynamicsTerms<N>) {
        let model_torque = nominal.m * a + nominal.bias;
        let corner = |model: &Option<R>| model.as_ref().map_or(SVector::zeros(), |r| {
            let d = r.dynamics(q, qd);
            (d.m * a + d.bias - model_torque).abs()
        });
        let mut model = corner(&self.armature) + corner(&self.payload);
        for i in 0..N {
            model[i] += self.damping[i] * qd[i].abs() + self.frictionloss[i];
        }
        // The plant may be any number d <= D of samples late: the worst of their differences.
        let mut b = model;
        let depth = self.past.len();
        if depth > 0 {
            let mut worst = SVector::<f64, N>::zeros();
            for (d, late) in self.late.iter_mut().enumerate() {
                *late = self.past[(self.next + depth - 1 - d) % depth] - tau;
                worst = worst.sup(&late.abs());
            }
            b += worst;
            self.past[self.next] = *tau;
            self.next = (self.next + 1) % depth;
        }
        self.mass = nominal.m;
        self.inverse = nominal.m.try_inverse().unwrap_or(SMatrix::repeat(f64::INFINITY));
        let inverse_abs = self.inverse.abs();
        let (to_acceleration, model_acceleration) = (inverse_abs * b, inverse_abs * model);
        for i in 0..N {
            self.torque[i] = b[i].max(self.torque[i] * self.decay);
            self.acceleration[i] = to_acceleration[i].max(self.acceleration[i] * self.decay);
            self.model_torque[i] = model[i].max(self.model_torque[i] * self.decay);
            self.model_acceleration[i] = model_acceleration[i].max(self.model_acceleration[i] * self.decay);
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

    /// The model's part of [`Self::torque`] (no delay), held, N m.
    pub fn model_torque(&self) -> &SVector<f64, N> {
        &self.model_torque
    }

    /// The model's part of [`Self::acceleration`] (no delay), held, rad/s^2.
    pub fn model_acceleration(&self) -> &SVector<f64, N> {
        &self.model_acceleration
    }

    /// D, the declared `actuation_delay`.
    pub fn actuation_delay(&self) -> usize {
        self.past.len()
    }

    /// `tau_(k-d) - tau_k` for d = 1 ..= D at this sample, N m.
    pub fn late_torques(&self) -> &[SVector<f64, N>] {
        &self.late
    }

    /// M at this sample.
    pub fn mass(&self) -> &SMatrix<f64, N, N> {
        &self.mass
    }

    /// M^-1 at this sample (infinite where M is singular).
    pub fn inverse(&self) -> &SMatrix<f64, N, N> {
        &self.inverse
    }

    /// The bound in `unit` (an observer's `residual_unit`).
    pub fn in_unit(&self, unit: &str) -> &SVector<f64, N> {
        in_unit(unit, &self.torque, &self.acceleration)
    }
}

/// Whether an observer's `residual_unit` is a torque (the momentum residual) rather than an
/// acceleration.
pub(super) fn is_torque_unit(unit: &str) -> bool {
    unit == "N m"
}

/// The torque or the acceleration bound, whichever `unit` is.
pub(super) fn in_unit<'a, const N: usize>(unit: &str, torque: &'a SVector<f64, N>, acceleration: &'a SVector<f64, N>) -> &'a SVector<f64, N> {
    if is_torque_unit(unit) {
        torque
    } else {
        acceleration
    }
}
