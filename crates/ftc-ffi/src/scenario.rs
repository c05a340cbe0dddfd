//! From scenario text to the built blocks of its run, through the same functions as
//! `ftc run FILE`, so a C caller gets the same run and the same messages.

use std::ffi::{c_char, CStr};
use std::path::Path;

use ftc_core::run::{resolve_robot, AnyRun};
use ftc_core::scenario::{RunSpec, Scenario};

/// How the scenario text is named in diagnostics (`scenario:12: timing.duration: ...`).
pub(crate) const SOURCE_NAME: &str = "scenario";

/// Parses, validates and builds the scenario's own `[run]`; robot files are relative to the
/// current directory. The error is the full message `ftc run` prints after "error: ", with
/// every problem of the text.
///
/// # Safety
/// `text` is NULL or a NUL-terminated string.
pub(crate) unsafe fn prepare(text: *const c_char) -> Result<AnyRun, String> {
    if text.is_null() {
        return Err("the scenario text is NULL".into());
    }
    // SAFETY: the caller passes a NUL-terminated string.
    let text = unsafe { CStr::from_ptr(text) }.to_str().map_err(|e| format!("the scenario text is not UTF-8 (byte {})", e.valid_up_to()))?;
    let scenario = Scenario::from_toml(text, SOURCE_NAME).map_err(|e| e.to_string())?;
    let spec = RunSpec::of(&scenario);
    let robot = resolve_robot(&scenario, Path::new(".")).map_err(|e| e.to_string())?;
    AnyRun::build(&scenario, &spec, &robot).map_err(|e| e.to_string())
}
