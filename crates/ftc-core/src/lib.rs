//! ftc-core: the blocks of the paper's Fig. 1 — plant (robot dynamics with faults and
//! uncertainty), fault-diagnosis observers, controllers — and the sampled closed loop that
//! joins them. No files, no printing: I/O lives in the `ftc` binary.

pub mod bounds;
pub mod control;
pub mod fault;
pub mod lanes;
pub mod math;
pub mod metrics;
pub mod observer;
pub mod online;
pub mod plant;
pub mod robot;
pub mod scenario;
pub mod sweep;
pub mod sim;
pub mod trajectory;
