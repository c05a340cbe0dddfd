//! One module per command: its arguments (clap) and what it does and prints.

pub mod bench;
pub mod benchmark;
pub mod bounds;
pub mod dynamics;
pub mod evaluate;
pub mod observer_study;
pub mod paper;
pub mod robot;
pub mod robustness;
pub mod run;
pub mod scenario;
pub mod settle;
pub mod sweep;
pub mod sweep_merge;
pub mod tune;
