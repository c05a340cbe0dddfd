//! What the binary reports when a command fails: the message, and the exit code (2 for bad
//! input, 1 for a failure while working).

use std::fmt::Display;

/// An error for the user.
pub struct Failure {
    pub code: u8,
    pub message: String,
}

impl Failure {
    /// Bad input: exit code 2.
    pub fn input(e: impl Display) -> Self {
        Self { code: 2, message: e.to_string() }
    }

    /// A failure while working (writing files, drawing figures): exit code 1.
    pub fn io(e: impl Display) -> Self {
        Self { code: 1, message: e.to_string() }
    }

    /// Input errors exit 2; failures to write or draw exit 1.
    pub fn of(e: ftc_run::Error) -> Self {
        match e {
            ftc_run::Error::Output(_) | ftc_run::Error::Io { .. } | ftc_run::Error::Figure(_) => Self::io(e),
            _ => Self::input(e),
        }
    }
}
