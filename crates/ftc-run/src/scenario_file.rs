//! Scenario files from disk: read with the checks a user needs before parsing (size, text,
//! UTF-8), then parsed with every problem reported at once.

use std::path::Path;

use ftc_core::scenario::Scenario;

use crate::Error;

/// The scenario in `path`; messages name the file, and each problem its line and key.
pub fn load_scenario(path: &Path) -> Result<Scenario, Error> {
    let text = ftc_dynamics::read_text(path, "scenario")?;
    Ok(Scenario::from_toml(&text, &path.display().to_string())?)
}
