//! ftc-run: the application layer of ftc, between the library core (`ftc-core`: the blocks and
//! the closed loop) and the fronts (the `ftc` binary, the Python package). Jobs of runs in
//! parallel, sweeps (resume, shards, merge, lockstep groups), the output files (metrics.json,
//! timing.json, runs/*.csv; results.parquet behind the `parquet` feature), and the studies'
//! computations. It prints nothing: progress goes to a [`Progress`] callback, results come back
//! as values and files, and figures are drawn by whatever implements [`Figures`] (the
//! `ftc-figures` crate).

#![warn(missing_docs)]

pub mod bench;
pub mod benchmark;
pub mod bounds_report;
pub mod dynamics_query;
mod error;
pub mod evaluate;
pub mod external_plant;
mod figures;
pub mod jobs;
pub mod observer_study;
pub mod output;
mod progress;
pub mod robot_text;
pub mod robustness;
pub mod run_files;
pub mod scenario_file;
pub mod settle;
pub mod sweep;
pub mod tune;

pub use error::Error;
pub use figures::{FigureFailure, Figures, NoFigures};
pub use progress::{NoProgress, Progress};
