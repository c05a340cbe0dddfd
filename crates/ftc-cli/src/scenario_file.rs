//! Reading a scenario file from disk, with the checks a user needs before parsing.

use std::path::Path;

use ftc_core::scenario::Scenario;

/// Scenario files are small; anything larger is not one (and is not read into memory).
const MAX_BYTES: u64 = 1 << 20;

pub fn load(path: &Path) -> Result<Scenario, String> {
    let text = read_text(path, "scenario")?;
    Scenario::from_toml(&text, &path.display().to_string()).map_err(|e| e.to_string())
}

/// The text of a small input file (`what` names its kind in messages): missing files,
/// folders, oversized and binary files are refused with a reason.
pub fn read_text(path: &Path, what: &str) -> Result<String, String> {
    let shown = path.display();
    let meta = std::fs::metadata(path).map_err(|e| format!("cannot read {what} file {shown}: {e}"))?;
    if meta.is_dir() {
        return Err(format!("{shown} is a directory; give a {what} file (TOML), e.g. from `ftc scenario show paper-fault > my.toml`"));
    }
    if meta.len() > MAX_BYTES {
        return Err(format!("{shown} is {} bytes; a {what} file may be at most {MAX_BYTES} bytes", meta.len()));
    }
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read {what} file {shown}: {e}"))?;
    if bytes.contains(&0) {
        return Err(format!("{shown} is a binary file, not a TOML {what} file"));
    }
    String::from_utf8(bytes).map_err(|e| format!("{shown} is not UTF-8 text (byte {}), not a TOML {what} file", e.utf8_error().valid_up_to()))
}
