//! The families of run blocks a handle holds: one `ByArm` value per handle (the closed-form AKB
//! arm, or a rigid-body arm of 1..=MAX_JOINTS joints), one match per call (`with_arm!`), and
//! everything inside monomorphised for its arm type.

use ftc_core::online::FaultTolerantController;
use ftc_core::robot::{Arm, ArmFamily, ByArm};

use crate::plant::PlantRun;

/// The online blocks: `ByArm<OnlineBlocks>` holds a [`FaultTolerantController`].
pub(crate) struct OnlineBlocks;

impl ArmFamily for OnlineBlocks {
    type Of<R: Arm<N>, const N: usize> = FaultTolerantController<R, N>;
}

/// The plants with their state: `ByArm<Plants>` holds a [`PlantRun`].
pub(crate) struct Plants;

impl ArmFamily for Plants {
    type Of<R: Arm<N>, const N: usize> = PlantRun<R, N>;
}

/// The online block of whichever arm type.
pub(crate) type Online = ByArm<OnlineBlocks>;

/// The plant of whichever arm type.
pub(crate) type Plant = ByArm<Plants>;
