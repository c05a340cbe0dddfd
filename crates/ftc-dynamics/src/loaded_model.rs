//! A model with what the loader noticed on the way.

use crate::model::Model;

/// A model read from a file and the notes about what the loader accepted
/// leniently or ignored (frame-only links, point masses, rod and plate
/// inertias, meshes, extension elements, friction kept aside). The CLI
/// prints the notes with `--verbose`; nothing in them changes the dynamics.
#[derive(Clone, Debug)]
pub struct LoadedModel {
    pub model: Model,
    pub notes: Vec<String>,
}
