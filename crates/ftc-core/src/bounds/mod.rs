//! Fixed-time settling-time bounds (SPEC section 6).
//!
//! Three layers:
//! * [`lemma`]: Lemma 1 (Polyakov 2012) for `z' = -a [z]^p - b [z]^r` — the bound, its exact
//!   worst case and the settling-time integral it comes from;
//! * [`phases`]: the bound of each phase of the paper's closed loop (T_s, T_o for both
//!   observers, T_r, T_max) from the gains alone, as corrected by the SPEC;
//! * [`scenario`]: the same for a scenario, adding the conditions that depend on its faults
//!   and disturbances (the rate bound L of [`lipschitz`], the state condition g >= 1).
//!
//! [`comparison`] simulates each phase's comparison system, to check the bounds; [`study`]
//! holds the I/O-free parts of the closed-loop settling study; [`travel`] bounds how fast the
//! FxTSOSMO's estimate can move, a floor on its detection delay.
//!
//! A bound is only a number when every condition it rests on is shown to hold: a condition
//! that cannot be checked from the data in advance counts as not holding, and the bound then
//! carries `value: None` and says why in its conditions.

pub mod comparison;
mod integrate;
pub mod lemma;
pub mod lipschitz;
pub mod phases;
pub mod scenario;
pub mod study;
pub mod travel;

use serde::Serialize;

pub use lemma::{lemma1, lemma1_exact, lemma1_time, lemma1_value};
pub use lipschitz::{joint_rates, JointRate};
pub use phases::{fxtsmo_observer, fxtsosmo_best_k, fxtsosmo_observer, fxtsosmo_rate_limit, fxtsosmo_value, reaching_g_threshold, reaching_phase, sliding_phase, total};
pub use scenario::{BoundsError, ScenarioBounds};
pub use travel::{fxtsosmo_least_travel_time, fxtsosmo_max_travel, GainStart};

/// One premise of a bound: whether it holds, with the numbers that decide it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Condition {
    /// The premise, e.g. `k > L`.
    pub name: String,
    /// Whether it is shown to hold.
    pub holds: bool,
    /// The numbers that decide it, or why it cannot be checked.
    pub detail: String,
}

impl Condition {
    /// A premise and its verdict.
    pub fn new(name: impl Into<String>, holds: bool, detail: impl Into<String>) -> Self {
        Self { name: name.into(), holds, detail: detail.into() }
    }
}

/// A settling-time bound, s. `value` and `exact_worst_case` are `None` unless `applicable`,
/// and `applicable` means every condition holds.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Bound {
    /// The proven upper bound on the settling time, s.
    pub value: Option<f64>,
    /// The exact supremum of the settling time of the bound's comparison system over all
    /// initial values, where it has a closed form, s.
    pub exact_worst_case: Option<f64>,
    /// Every condition holds.
    pub applicable: bool,
    /// The premises the bound rests on.
    pub conditions: Vec<Condition>,
}

impl Bound {
    /// The numbers survive only if every condition holds.
    pub fn new(value: f64, exact_worst_case: Option<f64>, conditions: Vec<Condition>) -> Self {
        let applicable = conditions.iter().all(|c| c.holds);
        Self {
            value: applicable.then_some(value),
            exact_worst_case: if applicable { exact_worst_case } else { None },
            applicable,
            conditions,
        }
    }

    /// A bound whose formula cannot even be evaluated (e.g. an empty admissible gain set).
    pub fn not_applicable(conditions: Vec<Condition>) -> Self {
        Self { value: None, exact_worst_case: None, applicable: false, conditions }
    }

    /// Adds a premise; a failing one withdraws the numbers.
    pub fn with(mut self, condition: Condition) -> Self {
        if !condition.holds {
            self.value = None;
            self.exact_worst_case = None;
            self.applicable = false;
        }
        self.conditions.push(condition);
        self
    }
}

/// A gain outside the range its bound's proof needs.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{parameter} = {value}: must be {allowed}")]
pub struct GainError {
    /// Its scenario key, e.g. `controllers.gfxtsmc.gam`.
    pub parameter: String,
    /// The value given.
    pub value: f64,
    /// The range the proof needs.
    pub allowed: String,
}

/// Range checks that name the parameter, as the scenario's validation does.
pub(crate) fn positive(parameter: &str, value: f64) -> Result<(), GainError> {
    require(value.is_finite() && value > 0.0, parameter, value, "a finite number > 0")
}

pub(crate) fn open_range(parameter: &str, value: f64, lo: f64, hi: f64) -> Result<(), GainError> {
    let hi_text = if hi.is_finite() { hi.to_string() } else { "inf".into() };
    require(value > lo && value < hi, parameter, value, &format!("in ({lo}, {hi_text})"))
}

pub(crate) fn non_negative(parameter: &str, value: f64) -> Result<(), GainError> {
    require(value.is_finite() && value >= 0.0, parameter, value, "a finite number >= 0")
}

fn require(ok: bool, parameter: &str, value: f64, allowed: &str) -> Result<(), GainError> {
    if ok {
        Ok(())
    } else {
        Err(GainError { parameter: parameter.into(), value, allowed: allowed.into() })
    }
}

/// Seconds for a detail text, three decimals as in the SPEC.
pub(crate) fn secs(v: f64) -> String {
    format!("{v:.3} s")
}
