//! The edge of ftc: scenario files, the one dispatch per run on robot type and joint count,
//! CSV / JSON / Parquet output, figures and sweeps. The `ftc` binary, the Python package and
//! the C ABI all reach the simulator through this crate and `ftc-core`; `ftc-core` itself
//! does no I/O.

pub mod bench;
pub mod bounds_cmd;
pub mod dynamics;
pub mod figures;
pub mod latency;
pub mod output;
pub mod plant_model;
pub mod report;
pub mod reproduce;
pub mod robot_args;
pub mod robots;
pub mod robustness;
pub mod runner;
pub mod scenario_file;
pub mod settle;
pub mod study;
pub mod sweep;
