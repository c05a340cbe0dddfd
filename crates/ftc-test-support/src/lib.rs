//! Helpers the tests of every ftc crate share (a dev-dependency only, never shipped): a
//! counting allocator for the no-allocation tests, the reference data of `shared/reference`,
//! golden files that a flag regenerates, and the repository's root.

#![warn(missing_docs)]

pub mod alloc;
pub mod golden;
pub mod reference;

use std::path::{Component, Path, PathBuf};

/// The repository's root (where `Cargo.lock` is), from this crate's own location.
pub fn repo_root() -> PathBuf {
    tidy(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../.."))
}

/// `path` with `.` and `dir/..` taken out, for messages.
pub fn tidy(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir if matches!(out.components().next_back(), Some(Component::Normal(_))) => {
                out.pop();
            }
            c => out.push(c),
        }
    }
    out
}
