//! Robot files from disk: the one place where a path a user typed (or a
//! scenario names) becomes text and then a model.
//!
//! It lives here, below every crate that runs scenarios, so that a library
//! which must not print or touch the command line (the C library, the Python
//! package) reads robot files exactly as the command-line tool does, with
//! the same refusals and the same messages. The checks come before parsing
//! because a parser's message about a folder, a 2 GB log or a PNG given by
//! mistake would say nothing useful.

use std::path::{Path, PathBuf};

use thiserror::Error;

use crate::branches::Branches;
use crate::dh::DhTable;
use crate::error::ModelError;
use crate::inertia_check::InertiaChecks;
use crate::loaded_model::LoadedModel;
use crate::mjcf::MjcfReadOptions;
use crate::model::Model;
use crate::urdf::UrdfOptions;

/// Largest input file read, in bytes (1 MiB). Robot and scenario files are
/// a few kB; anything larger is not one and is not read into memory.
pub const MAX_FILE_BYTES: u64 = 1 << 20;

/// Why a small text input file was not read. `what` is the kind of file the
/// caller expected ("DH table", "URDF", "scenario", ...), as the messages
/// name it. The messages are the command-line tool's, word for word.
#[derive(Debug, Error)]
pub enum FileError {
    /// The file is missing or unreadable; the operating system's reason
    /// ends the message (so it is not repeated as a `source`).
    #[error("cannot read {what} file {}: {error}", .path.display())]
    Read {
        /// The path as given.
        path: PathBuf,
        /// The kind of file expected.
        what: String,
        /// The operating system's error.
        error: std::io::Error,
    },
    /// The path is a folder.
    #[error("{} is a directory; give a {what} file (TOML), e.g. from `ftc scenario show paper-fault > my.toml`", .path.display())]
    Directory {
        /// The path as given.
        path: PathBuf,
        /// The kind of file expected.
        what: String,
    },
    /// The file is larger than [`MAX_FILE_BYTES`].
    #[error("{} is {bytes} bytes; a {what} file may be at most {MAX_FILE_BYTES} bytes", .path.display())]
    TooLarge {
        /// The path as given.
        path: PathBuf,
        /// The kind of file expected.
        what: String,
        /// The file's size, in bytes.
        bytes: u64,
    },
    /// The file holds a NUL byte, which no text file does.
    #[error("{} is a binary file, not a TOML {what} file", .path.display())]
    Binary {
        /// The path as given.
        path: PathBuf,
        /// The kind of file expected.
        what: String,
    },
    /// The file is not valid UTF-8.
    #[error("{} is not UTF-8 text (byte {valid_up_to}), not a TOML {what} file", .path.display())]
    NotUtf8 {
        /// The path as given.
        path: PathBuf,
        /// The kind of file expected.
        what: String,
        /// Offset (0-based) of the first byte that is not UTF-8.
        valid_up_to: usize,
    },
}

/// Why a robot file did not give a model. The message names the file: either
/// as a prefix `{path}: ` before the loader's own message, or (MJCF) in the
/// loader's `file:line:` form.
#[derive(Debug, Error)]
pub enum RobotFileError {
    /// The file could not be read as text.
    #[error(transparent)]
    File(#[from] FileError),
    /// A DH table file that is not TOML of a [`DhTable`] (unknown keys included).
    #[error("{}: {error}", .path.display())]
    DhToml {
        /// The DH table file.
        path: PathBuf,
        /// The TOML parser's message (with line and column).
        error: toml::de::Error,
    },
    /// A DH table that parses but is not a valid model
    /// ([`Model::from_dh`]'s refusal).
    #[error("{}: {error}", .path.display())]
    Dh {
        /// The DH table file.
        path: PathBuf,
        /// What is wrong with the table.
        error: ModelError,
    },
    /// A URDF file that does not give a serial chain
    /// ([`Model::load_urdf_str`]'s refusal).
    #[error("{}: {error}", .path.display())]
    Urdf {
        /// The URDF file.
        path: PathBuf,
        /// What is wrong with the file.
        error: ModelError,
    },
    /// An MJCF file that does not give a serial chain
    /// ([`Model::load_mjcf_file`]'s refusal, which names file and line).
    #[error(transparent)]
    Mjcf(ModelError),
}

/// The text of a small input file (`what` names its kind in messages).
/// Missing files, folders, files larger than [`MAX_FILE_BYTES`], binary
/// files (a NUL byte) and files that are not UTF-8 are refused, each with
/// its reason ([`FileError`]).
pub fn read_text(path: &Path, what: &str) -> Result<String, FileError> {
    let read = |error| FileError::Read { path: path.to_path_buf(), what: what.to_string(), error };
    let meta = std::fs::metadata(path).map_err(read)?;
    if meta.is_dir() {
        return Err(FileError::Directory { path: path.to_path_buf(), what: what.to_string() });
    }
    if meta.len() > MAX_FILE_BYTES {
        return Err(FileError::TooLarge { path: path.to_path_buf(), what: what.to_string(), bytes: meta.len() });
    }
    let bytes = std::fs::read(path).map_err(read)?;
    if bytes.contains(&0) {
        return Err(FileError::Binary { path: path.to_path_buf(), what: what.to_string() });
    }
    String::from_utf8(bytes).map_err(|e| FileError::NotUtf8 { path: path.to_path_buf(), what: what.to_string(), valid_up_to: e.utf8_error().valid_up_to() })
}

/// A model from a DH table file (TOML, the fields of [`DhTable`]).
pub fn load_dh_file(path: &Path) -> Result<Model, RobotFileError> {
    let text = read_text(path, "DH table")?;
    let table: DhTable = toml::from_str(&text).map_err(|error| RobotFileError::DhToml { path: path.to_path_buf(), error })?;
    Model::from_dh(&table).map_err(|error| RobotFileError::Dh { path: path.to_path_buf(), error })
}

/// A model from a URDF file with the loader's notes: the chain ends at link
/// `tip` (or follows the only moving branch), moving branches off it locked
/// or dropped as `branches` says, inertias checked as `checks` says.
pub fn load_urdf_file(path: &Path, tip: Option<&str>, branches: Branches, checks: InertiaChecks) -> Result<LoadedModel, RobotFileError> {
    let text = read_text(path, "URDF")?;
    let opts = UrdfOptions { tip_link: tip.map(str::to_string), branches, checks, ..UrdfOptions::default() };
    Model::load_urdf_str(&text, &opts).map_err(|error| RobotFileError::Urdf { path: path.to_path_buf(), error })
}

/// A model from an MJCF file with the loader's notes (`<include>`s resolved
/// relative to the file's folder): the chain ends at body `tip` (or follows
/// the only branch with joints), branches off it locked or dropped as
/// `branches` says, inertias checked as `checks` says.
pub fn load_mjcf_file(path: &Path, tip: Option<&str>, branches: Branches, checks: InertiaChecks) -> Result<LoadedModel, RobotFileError> {
    Model::load_mjcf_file_with(path, &MjcfReadOptions { tip: tip.map(str::to_string), branches, checks }).map_err(RobotFileError::Mjcf)
}
