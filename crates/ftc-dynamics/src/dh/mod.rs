//! Denavit–Hartenberg tables with link inertial parameters, in the Robotics
//! Toolbox's conventions and field names, because the reference models (and
//! most published arm parameters) are RTB tables: a table copied from RTB
//! gives RTB's numbers here, to 1e-9 (tests/reference_rtb.rs). The
//! conventions themselves are on [`DhTable`].

mod read;
mod table;

pub use table::{DhConvention, DhLink, DhTable, InertiaSpec, Placement};
