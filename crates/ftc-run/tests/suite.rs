//! Every integration test of this crate in one binary (one link instead of one per file);
//! the allocation-counting tests stay apart because they install their own global allocator.

mod benchmark;
mod campaigns;
mod robustness;
mod tune;
