//! The one error type of the application layer: every failure names what it concerns (a file,
//! a field, a case) and says what to do; its Display is the message the CLI prints.

use std::path::PathBuf;

use ftc_core::robot::ArmError;
use ftc_core::run::RobotError;
use ftc_core::scenario::{ScenarioError, ScenarioTextError};
use ftc_core::sweep::SweepError as SweepSpecError;

use crate::output::OutputError;

/// What went wrong in ftc-run.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A scenario is invalid, or names something unknown, or combines what cannot go together.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// A scenario file's text has problems (each with its line and key).
    #[error(transparent)]
    ScenarioText(#[from] ScenarioTextError),
    /// A bound could not be evaluated for the scenario.
    #[error(transparent)]
    Bounds(#[from] ftc_core::bounds::BoundsError),
    /// A sweep axis's key path does not lead to a number of the scenario.
    #[error(transparent)]
    KeyPath(#[from] ftc_core::sweep::KeyPathError),
    /// A robot could not be resolved or read.
    #[error(transparent)]
    Robot(#[from] RobotError),
    /// A text input file could not be read (missing, a folder, too large, binary, not UTF-8).
    #[error(transparent)]
    Text(#[from] ftc_dynamics::FileError),
    /// A model could not be used as asked (locks, export).
    #[error(transparent)]
    Model(#[from] ftc_dynamics::ModelError),
    /// A robot has too few or too many joints for a run.
    #[error(transparent)]
    Arm(#[from] ArmError),
    /// An output folder or file could not be written.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A sweep file's axes or sampling are invalid.
    #[error("{context}{error}")]
    SweepSpec {
        /// Where: `FILE: ` or empty.
        context: String,
        /// The field and the problem.
        error: SweepSpecError,
    },
    /// A file that should hold a table could not be read, or holds another one.
    #[error("{0}")]
    Table(String),
    /// A value given on the command line or in a call is out of range.
    #[error("{flag} = {value}: {allowed}")]
    Option {
        /// The option, e.g. `--cases`.
        flag: &'static str,
        /// The value given.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// Input that is not what it should be, with the reason.
    #[error("{0}")]
    Input(String),
    /// A file could not be read or written.
    #[error("cannot {action} {path}: {source}")]
    Io {
        /// `read`, `write`, `append to`, `remove`, `create`.
        action: &'static str,
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A figure could not be drawn.
    #[error("{0}")]
    Figure(crate::FigureFailure),
}

impl Error {
    /// An I/O error on `path` while doing `action`.
    pub fn io(action: &'static str, path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> Error {
        let path = path.into();
        move |source| Error::Io { action, path, source }
    }
}
