//! Robot models as text (`ftc robot show`): a built-in or DH file as its DH table (TOML), and
//! any rigid-body model, however loaded, as the engine's model for URDF or MJCF export.

use std::path::Path;

use ftc_core::robot::Robot;
use ftc_core::run::RobotSource;
use ftc_core::scenario::engine_name;
use ftc_dynamics::{DhTable, Model};

use crate::Error;

/// The DH table of a built-in (`builtin`) or of a DH file, as TOML; only models without locks
/// have one (a URDF or MJCF model has none).
pub fn dh_table_text(builtin: Option<&str>, dh_file: Option<&Path>, locked: bool) -> Result<String, Error> {
    let table: Option<DhTable> = match (builtin, dh_file) {
        (Some(name), _) if !locked => engine_name(name).and_then(ftc_dynamics::builtin_table),
        (None, Some(f)) if !locked => Some(toml::from_str(&ftc_dynamics::read_text(f, "DH table")?).map_err(|e| Error::Input(format!("{}: {e}", f.display())))?),
        _ => None,
    };
    let t = table.ok_or_else(|| Error::Input("this model has no DH table (a URDF or MJCF file, or joints locked): add --urdf or --mjcf".into()))?;
    toml::to_string(&t).map_err(|e| Error::Input(e.to_string()))
}

/// The rigid-body model of `source` with 1-based locks, and the loader's notes; the closed form
/// is refused (it is no rigid-body model).
pub fn rigid_body_model(source: &RobotSource, locks: &[(usize, f64)]) -> Result<(Model, Vec<String>), Error> {
    match source.resolve(locks)? {
        (Robot::RigidBody(m), notes) => Ok((m, notes)),
        (Robot::ClosedFormAkb, _) => Err(Error::Input("the closed-form puma560-akb is no rigid-body model; show puma560-akb-links".into())),
    }
}
