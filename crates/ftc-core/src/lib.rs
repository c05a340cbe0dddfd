//! ftc-core: the blocks of the paper's Fig. 1 — plant (robot dynamics with faults and
//! uncertainty), fault-diagnosis observers, controllers, the online block that joins them —
//! and the sampled closed loop that drives a plant with it; scenarios and sweeps as data, and
//! the runs built from them. No printing and no files of its own: the robot files a scenario
//! names are read by ftc-dynamics' loaders; everything else with I/O lives in `ftc-run` and the
//! `ftc` binary.

#![warn(missing_docs)]

pub mod bounds;
pub mod campaign;
pub mod control;
pub mod fault;
pub mod lanes;
pub mod math;
pub mod metrics;
pub mod observer;
pub mod online;
pub mod plant;
pub mod robot;
pub mod run;
pub mod scenario;
pub mod seed;
pub mod sim;
pub mod state;
pub mod sweep;
pub mod trajectory;

/// The README's Rust snippet, compiled and run as a doctest so that it cannot go stale.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;
