//! Rigid-body dynamics of serial manipulators (revolute and prismatic joints),
//! in the style of Pinocchio: an immutable [`Model`] built from a DH table,
//! a URDF or MJCF file ([`Model::load_urdf_str`], [`Model::load_mjcf_file`],
//! lenient as [`InertiaChecks`] says) or a built-in name, and allocation-free
//! algorithms. [`to_urdf`] and [`to_mjcf`] write a model back out;
//! [`load_dh_file`], [`load_urdf_file`] and [`load_mjcf_file`] read robot
//! files from disk with the command-line tool's checks and messages.
//!
//! * Fixed size: [`FixedModel<N>`] (from [`Model::to_fixed`]) keeps everything
//!   in stack arrays and takes/returns `SVector`/`SMatrix`; no call allocates.
//! * Any size: [`Model`] with a [`Data`] workspace made once by [`Data::new`];
//!   results are references into the workspace.
//!
//! Dynamics convention (as the Robotics Toolbox): `tau = M(q) qdd +
//! C(q, qd) qd + G(q)`, with the reflected motor inertia ("armature", `Jm G²`
//! for DH models) on the diagonal of `M` and so in `tau`; `G` is the torque
//! that holds the arm still. Gravity defaults to `[0, 0, -9.81]` m/s² in the
//! world (base) frame. No friction.
//!
//! Algorithms (Featherstone, *Rigid Body Dynamics Algorithms*, 2008): RNEA
//! ([`rnea`](FixedModel::rnea), [`bias`](FixedModel::bias),
//! [`gravity`](FixedModel::gravity)), CRBA ([`mass_matrix`](FixedModel::mass_matrix)),
//! forward dynamics by Cholesky of M, forward kinematics and the geometric
//! Jacobian.
//!
//! ```
//! use ftc_dynamics::{builtin, Data};
//! use nalgebra::{DVector, SVector};
//!
//! let puma = builtin("puma560").unwrap();
//! // Fixed size, no allocation per call.
//! let p6 = puma.to_fixed::<6>().unwrap();
//! let q = SVector::<f64, 6>::from([0.1, 0.5, -0.3, 0.0, 0.2, 0.0]);
//! let qd = SVector::<f64, 6>::repeat(0.5);
//! let tau = p6.rnea(&q, &qd, &SVector::zeros());
//! assert!((tau - p6.bias(&q, &qd)).norm() < 1e-12);
//! let qdd = p6.forward_dynamics(&q, &qd, &tau);
//! assert!(qdd.norm() < 1e-9);
//! // The arm with the wrist locked at 0, run-time size.
//! let arm = puma.lock(&[(3, 0.0), (4, 0.0), (5, 0.0)]).unwrap();
//! let mut data = Data::new(&arm);
//! let m = arm.mass_matrix(&mut data, &DVector::from_vec(vec![0.1, 0.5, -0.3]));
//! assert_eq!(m.shape(), (3, 3));
//! ```

#![warn(missing_docs)]

mod branches;
mod builtin;
mod crba;
mod data;
mod dh;
mod energy;
mod error;
mod files;
mod forward_dynamics;
mod gravity;
mod inertia_check;
mod kinematics;
mod loaded_model;
mod lock;
mod mjcf;
mod mismatch;
mod model;
mod rnea;
pub mod spatial;
mod urdf;
mod xml;

pub use branches::{Branches, BRANCHES};
pub use builtin::{builtin, builtin_table, BUILTIN_NAMES};
pub use data::Data;
pub use dh::{DhConvention, DhLink, DhTable, InertiaSpec, Placement};
pub use error::ModelError;
pub use files::{load_dh_file, load_mjcf_file, load_urdf_file, read_text, FileError, RobotFileError, MAX_FILE_BYTES};
pub use inertia_check::{InertiaChecks, PSD_TOLERANCE, TRIANGLE_TOLERANCE};
pub use loaded_model::LoadedModel;
pub use mjcf::{to_mjcf, Integrator, MjcfOptions, MjcfReadOptions};
pub use model::{FixedModel, JointInfo, JointKind, Model};
pub use urdf::{to_urdf, UrdfOptions};
