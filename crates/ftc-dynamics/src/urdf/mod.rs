//! URDF, the robot description of ROS: read into a [`Model`](crate::Model)
//! and written back out.
//!
//! Reading and writing live apart because they share no code and are read for
//! different reasons: the reader is where the leniency towards real robot
//! files lives ([`read`](mod@read)), the writer decides how a model's body frames map
//! onto URDF links ([`write`](mod@write)).

mod read;
mod write;

pub use read::UrdfOptions;
pub use write::to_urdf;
