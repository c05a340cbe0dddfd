//! The sampled closed loop of Fig. 1 (SPEC section 3) and what it records.

pub mod closed_loop;
pub mod recorder;
pub mod recording;

pub use closed_loop::{advance, advance_lockstep, simulate, Checkpoint, LockstepRun, MeasurementNoise, Outcome, SimResult, StopReason};
pub use recorder::{Recorder, RecordingSink, Sample, SCALING_COLUMNS};
pub use recording::{ColumnSpec, Recording};
