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
}

impl Status {
    /// The number the C ABI returns.
    pub fn code(self) -> i32 {
        self as i32
    }

    /// One line for messages.
    pub fn describe(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::NonFiniteMeasurement => "a measured position or velocity is not finite",
            Status::MeasurementOutOfRange => "a measured position or velocity is outside the scenario's limits",
            Status::NonFiniteTorque => "the control law produced a non-finite torque",
            Status::SingularMassMatrix => "the nominal mass matrix is not positive definite",
            Status::ObserverDiverged => "an observer state turned non-finite",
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
    /// Why (never [`Status::Ok`]).
    pub status: Status,
    /// The offending joint (0-based) for measurement and torque errors, the observer slot for
    /// [`Status::ObserverDiverged`].
    pub index: usize,
    /// The offending value (NaN where there is none).
    pub value: f64,
    /// What to apply this sample: the safe output, or for the step on which an observer
    /// diverged, the torque computed before it did.
    pub tau: SVector<f64, N>,
}

impl<const N: usize> std::fmt::Display for StepError<N> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.status {
            Status::NonFiniteMeasurement | Status::MeasurementOutOfRange => write!(f, "{} (joint {}: {})", self.status.describe(), self.index + 1, self.value),
            Status::NonFiniteTorque => write!(f, "{} (tau{} = {})", self.status.describe(), self.index + 1, self.value),
            Status::ObserverDiverged => write!(f, "{} (observer slot {})", self.status.describe(), self.index),
            _ => f.write_str(self.status.describe()),
        }
    }
}
