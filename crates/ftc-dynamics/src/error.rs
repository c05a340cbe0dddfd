//! Errors from building or reducing a model. Every message names the table
//! row, link or joint, the offending value and what is allowed.

use thiserror::Error;

#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    #[error("DH table '{table}', link {link} (1-based): {field} = {value}; {allowed}")]
    Dh { table: String, link: usize, field: &'static str, value: String, allowed: &'static str },

    #[error("DH table '{0}' has no links; a model needs at least one joint")]
    NoLinks(String),

    #[error("malformed URDF: {0}")]
    UrdfParse(String),

    #[error("URDF joint '{joint}' has type '{kind}'; supported types: revolute, continuous, prismatic, fixed")]
    UnsupportedJoint { joint: String, kind: String },

    #[error("URDF link '{link}': mass = {value} kg; a mass must be finite and positive (a link with zero mass must also have zero inertia)")]
    Mass { link: String, value: f64 },

    #[error("URDF link '{link}': inertia (ixx, iyy, izz, ixy, ixz, iyz) = {values:?} {problem}")]
    Inertia { link: String, values: [f64; 6], problem: String },

    #[error("URDF joint '{joint}': {field} = {value}; {allowed}")]
    JointValue { joint: String, field: &'static str, value: String, allowed: &'static str },

    #[error("URDF link '{link}' has {count} branches with moving joints ({children}); only serial chains are supported: pass a tip link to choose one branch")]
    Branching { link: String, count: usize, children: String },

    #[error("URDF: {0}")]
    Structure(String),

    #[error("MJCF export: body '{body}': {problem}")]
    MjcfExport { body: String, problem: String },

    #[error("MJCF export option {field} = {value}; {allowed}")]
    MjcfOption { field: &'static str, value: String, allowed: String },

    /// `file:line: <element name="...">: problem` (the file an `<include>` brought in, if so).
    #[error("{file}:{line}: {element}: {problem}")]
    Mjcf { file: String, line: u32, element: String, problem: String },

    #[error("model '{model}' has {found} joints, not the {expected} of FixedModel<{expected}>")]
    DofMismatch { model: String, expected: usize, found: usize },

    #[error("lock: joint index {index} (0-based) is out of range; the model has {dof} joints")]
    LockIndex { index: usize, dof: usize },

    #[error("lock: joint index {index} (0-based) is given twice")]
    LockDuplicate { index: usize },

    #[error("lock: joint {index} (0-based) value {value} is not finite")]
    LockValue { index: usize, value: f64 },

    #[error("lock: locking all {dof} joints leaves no degree of freedom")]
    LockAll { dof: usize },
}
