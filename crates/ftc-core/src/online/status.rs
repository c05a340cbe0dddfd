//! What a step of the online block can report besides a torque, and what it outputs then.

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

/// Result code of one step; 0 is success (the C ABI returns these numbers).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[repr(i32)]
pub enum Status {
    /// The torque is the control law's, after the limits.
    Ok = 0,
    /// A measured q or q' is NaN or infinite. Output: the safe torque.
    NonFiniteMeasurement = 1,
    /// A measured |q| or |q'| exceeds the scenario's `limits`. Output: the safe torque.
    MeasurementOutOfRange = 2,
    /// The control law produced a non-finite torque. Output: the safe torque.
    NonFiniteTorque = 3,
    /// The nominal mass matrix at the measured q is not invertible. Output: the safe torque.
    SingularMassMatrix = 4,
    /// An observer's state turned non-finite while advancing over this sample. The torque of
    /// this step is valid (it was computed before); every later step returns this status and
    /// the safe torque until `reset`.
    ObserverDiverged = 5,
    /// The interval since the previous step exceeds `1.1 h` but not `online.max_clock_gap`
    /// periods (a missed sample, late jitter). The torque is the control law's, valid; the
    /// observers were first caught up over the gap with the previous step's inputs held.
    SamplesMissed = 6,
    /// The interval since the previous step is shorter than `0.9 h` (early beyond the jitter
    /// band). The torque is the control law's, valid; the observers end this step at t + h.
    EarlySample = 7,
    /// t equals the previous step's time. Nothing changes; the output is the torque the
    /// previous call returned.
    RepeatedTimestamp = 8,
    /// t is earlier than the previous step's time, or not finite. Nothing changes; the output
    /// is the safe torque.
    BackwardTimestamp = 9,
    /// The interval since the previous step exceeds `online.max_clock_gap` periods. The output
    /// is the safe torque, and the block is reset: the observers restart from the next
    /// measurement, which any later t is accepted as (the diagnosis so far is lost).
    ClockJump = 10,
}

impl Status {
    /// The number the C ABI returns.
    pub fn code(self) -> i32 {
        self as i32
    }

    /// Whether the torque output with this status is the control law's (after the limits), to
    /// be applied as on success: [`Status::Ok`], [`Status::SamplesMissed`] and
    /// [`Status::EarlySample`].
    pub fn torque_is_valid(self) -> bool {
        matches!(self, Status::Ok | Status::SamplesMissed | Status::EarlySample)
    }

    /// Every status, in code order.
    pub const ALL: [Status; 11] = [
        Status::Ok,
        Status::NonFiniteMeasurement,
        Status::MeasurementOutOfRange,
        Status::NonFiniteTorque,
        Status::SingularMassMatrix,
        Status::ObserverDiverged,
        Status::SamplesMissed,
        Status::EarlySample,
        Status::RepeatedTimestamp,
        Status::BackwardTimestamp,
        Status::ClockJump,
    ];

    /// One line for messages.
    pub fn describe(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::NonFiniteMeasurement => "a measured position or velocity is not finite",
            Status::MeasurementOutOfRange => "a measured position or velocity is outside the scenario's limits",
            Status::NonFiniteTorque => "the control law produced a non-finite torque",
            Status::SingularMassMatrix => "the nominal mass matrix is not positive definite",
            Status::ObserverDiverged => "an observer state turned non-finite",
            Status::SamplesMissed => "samples were missed: the observers were caught up over the gap (the torque is valid)",
            Status::EarlySample => "the sample came early: shorter than 0.9 sample periods after the previous one (the torque is valid)",
            Status::RepeatedTimestamp => "the sample time repeats the previous step's: nothing changed, the previous torque was returned",
            Status::BackwardTimestamp => "the sample time is earlier than the previous step's or not finite",
            Status::ClockJump => "the sample time jumped beyond online.max_clock_gap: the block was reset",
        }
    }
}

/// What the block outputs when a step cannot produce a trustworthy torque (scenario field
/// `online.bad_measurement`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SafeOutput {
    /// The last torque that a successful step returned (zero before the first).
    #[default]
    Hold,
    /// Zero torque.
    Zero,
}

/// A step that did not succeed: why, where, and the torque to apply instead.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepError<const N: usize> {
    /// Why (never [`Status::Ok`]; [`Status::torque_is_valid`] tells whether `tau` is the
    /// control law's).
    pub status: Status,
    /// The offending joint (0-based) for measurement and torque errors, the observer slot for
    /// [`Status::ObserverDiverged`].
    pub index: usize,
    /// The offending value (NaN where there is none); for the clock's statuses (6 to 10) the
    /// interval t - t_prev, s (t itself when it is not finite).
    pub value: f64,
    /// What to apply this sample: the safe output, the control law's torque when
    /// [`Status::torque_is_valid`], the previous call's torque on a repeated timestamp, or for
    /// the step on which an observer diverged, the torque computed before it did.
    pub tau: SVector<f64, N>,
}

impl<const N: usize> std::fmt::Display for StepError<N> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.status {
            Status::NonFiniteMeasurement | Status::MeasurementOutOfRange => write!(f, "{} (joint {}: {})", self.status.describe(), self.index + 1, self.value),
            Status::NonFiniteTorque => write!(f, "{} (tau{} = {})", self.status.describe(), self.index + 1, self.value),
            Status::ObserverDiverged => write!(f, "{} (observer slot {})", self.status.describe(), self.index),
            Status::SamplesMissed | Status::EarlySample | Status::RepeatedTimestamp | Status::BackwardTimestamp | Status::ClockJump => {
                if self.value.is_finite() {
                    write!(f, "{} (t - t_prev = {} s)", self.status.describe(), self.value)
                } else {
                    write!(f, "{} (t = {})", self.status.describe(), self.value)
                }
            }
            _ => f.write_str(self.status.describe()),
        }
    }
}
