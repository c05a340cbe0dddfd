//! What happens to the parts of a robot file that hang off the chain: a
//! gripper's fingers beyond the tip, a second arm, a sensor on a joint. They
//! are no part of the serial chain the algorithms take, but their mass rides
//! on it, so by default they stay as a rigid payload.

use std::fmt;
use std::str::FromStr;

/// Branches beyond the tip or off the chain that hold joints (URDF: moving
/// joints; MJCF: hinge or slide joints).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Branches {
    /// Each joint fixed at its reference pose (URDF: joint value 0; MJCF:
    /// MuJoCo's `qpos0`, the joint's `ref`, 0 unless given: every body at its
    /// pose in the file) and the bodies merged into the link they hang from.
    #[default]
    Lock,
    /// Left out, mass and all, as if the file did not have them.
    Drop,
}

/// The names `--branches` and the scenario's `robot.branches` take.
pub const BRANCHES: [&str; 2] = ["lock", "drop"];

impl FromStr for Branches {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "lock" => Ok(Branches::Lock),
            "drop" => Ok(Branches::Drop),
            other => Err(format!("'{other}': branches are lock (a rigid payload, the default) or drop")),
        }
    }
}

impl fmt::Display for Branches {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(if *self == Branches::Lock { "lock" } else { "drop" })
    }
}
