//! Every integration test of this crate in one binary (one link instead of one per file);
//! the allocation-counting tests stay apart because they install their own global allocator.

mod common;
mod accommodation;
mod bounds;
mod campaign;
mod baselines;
mod clock;
mod closed_loop;
mod control_laws;
mod detection_domain;
mod fault_kinds;
mod healthy_bound;
mod lanes;
mod limits;
mod metrics_stream;
mod mismatch;
mod momentum;
mod ndo;
mod observers;
mod online;
mod other_arms;
mod reference_akb;
mod scenario_fuzz;
mod sensor;
mod threshold_grid;
mod time_scaling;
