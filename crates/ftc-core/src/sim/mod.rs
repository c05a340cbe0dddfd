//! The sampled closed loop of Fig. 1 (SPEC section 3) and what it records.

pub mod closed_loop;
pub mod recording;
pub mod sink;

pub use closed_loop::{advance, advance_lanes, simulate, Checkpoint, Run, Limits, MeasurementNoise, Outcome, SimResult, StopReason, Timing};
pub use recording::{ColumnSpec, Recording};
pub use sink::{Recorder, RecordingSink, Sample};
