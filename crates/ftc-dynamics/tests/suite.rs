//! Every integration test of this crate in one binary (one link instead of one per file);
//! the allocation-counting tests stay apart because they install their own global allocator.

mod common;
mod bad_input;
mod dh;
mod files;
mod menagerie;
mod mjcf;
mod physics;
mod reference_armstrong;
mod reference_rtb;
mod robot_files;
mod urdf;
