//! MJCF, MuJoCo's model format: read into a [`Model`](crate::Model) and
//! written back out.
//!
//! The two directions share nothing but the format. The reader resolves a
//! file as MuJoCo's compiler would (includes, default classes, angle units)
//! so a model means the same here as in MuJoCo ([`read`](mod@read)); the writer must
//! produce what MuJoCo accepts, which for degenerate inertias takes a proof
//! of its own ([`write`](mod@write)).

mod read;
mod write;

pub use read::MjcfReadOptions;
pub use write::{to_mjcf, Integrator, MjcfOptions};
