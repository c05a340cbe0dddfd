//! A model with what the loader noticed on the way: the notes are returned,
//! not printed, so the library never writes to a terminal and the caller
//! decides (the CLI prints them with `--verbose`).

use crate::model::Model;

/// A model read from a file and the notes about what the loader accepted
/// leniently or ignored (frame-only links, point masses, rod and plate
/// inertias, meshes, extension elements, friction kept aside). The CLI
/// prints the notes with `--verbose`; nothing in them changes the dynamics.
#[derive(Clone, Debug)]
pub struct LoadedModel {
    /// The model read.
    pub model: Model,
    /// One sentence per thing accepted leniently or ignored, naming the
    /// link, body or element.
    pub notes: Vec<String>,
}
