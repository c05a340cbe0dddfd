//! From scenario text to the built blocks of its run, through the same functions as
//! `ftc run FILE`, so a C caller gets the same run and the same messages.

use std::ffi::{c_char, CStr};
use std::path::Path;

use ftc_core::run::{resolve_robot, AnyRun, RobotError};
use ftc_core::scenario::{RunSpec, Scenario, ScenarioError, ScenarioTextError};

/// How the scenario text is named in diagnostics (`scenario:12: timing.duration: ...`).
pub(crate) const SOURCE_NAME: &str = "scenario";

/// Why a handle could not be built; its Display is the message written back to C, the one
/// `ftc run` prints after "error: ".
#[derive(Debug, thiserror::Error)]
pub(crate) enum BuildError {
    #[error("the scenario text is NULL")]
    Null,
    #[error("the scenario text is not UTF-8 (byte {0})")]
    NotUtf8(usize),
    #[error(transparent)]
    Text(#[from] ScenarioTextError),
    #[error(transparent)]
    Robot(#[from] RobotError),
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    #[error("internal error: ftc panicked while building the {0}")]
    Panic(&'static str),
}

/// Parses, validates and builds the scenario's own `[run]`; robot files are relative to the
/// current directory. The error holds every problem of the text.
///
/// # Safety
/// `text` is NULL or a NUL-terminated string.
pub(crate) unsafe fn prepare(text: *const c_char) -> Result<AnyRun, BuildError> {
    if text.is_null() {
        return Err(BuildError::Null);
    }
    // SAFETY: the caller passes a NUL-terminated string.
    let text = unsafe { CStr::from_ptr(text) }.to_str().map_err(|e| BuildError::NotUtf8(e.valid_up_to()))?;
    let scenario = Scenario::from_toml(text, SOURCE_NAME)?;
    let spec = RunSpec::of(&scenario);
    let robot = resolve_robot(&scenario, Path::new("."))?;
    Ok(AnyRun::build(&scenario, &spec, &robot)?)
}
