//! The sampled closed loop of Fig. 1 (SPEC section 3) and what it records.

pub mod closed_loop;
pub mod recording;

pub use closed_loop::{simulate, Limits, MeasurementNoise, SimResult, StopReason, Timing};
pub use recording::{ColumnSpec, Recording};
