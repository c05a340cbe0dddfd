//! Errors from building or reducing a model. Every message names the table
//! row, link or joint, the offending value and what is allowed, because the
//! person who reads it is editing a robot file and needs to know where to look.

use thiserror::Error;

/// Why a model could not be built from a DH table, a URDF or MJCF file, or
/// reduced ([`Model::lock`](crate::Model::lock),
/// [`Model::to_fixed`](crate::Model::to_fixed)), or why it could not be
/// written as MJCF.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    /// A DH table entry out of range.
    #[error("DH table '{table}', link {link} (1-based): {field} = {value}; {allowed}")]
    Dh {
        /// The table's name.
        table: String,
        /// The row, 1-based (0 for a table-wide field such as gravity).
        link: usize,
        /// The field, by its table name (`m`, `I`, `qlim`, ...).
        field: &'static str,
        /// The value as given (Debug form).
        value: String,
        /// What the field allows.
        allowed: &'static str,
    },

    /// A DH table with no rows (the table's name).
    #[error("DH table '{0}' has no links; a model needs at least one joint")]
    NoLinks(String),

    /// URDF text that is not well-formed XML or not URDF (the parser's message).
    #[error("malformed URDF: {0}")]
    UrdfParse(String),

    /// A URDF joint type a serial fixed-base chain cannot hold.
    #[error("URDF joint '{joint}' has type '{kind}'; supported types: revolute, continuous, prismatic, fixed")]
    UnsupportedJoint {
        /// The joint's name.
        joint: String,
        /// Its type (`floating`, `planar`).
        kind: String,
    },

    /// A URDF link mass that is negative or not finite (kg).
    #[error("URDF link '{link}': mass = {value} kg; a mass must be finite and positive (a link with zero mass must also have zero inertia)")]
    Mass {
        /// The link's name.
        link: String,
        /// The mass, kg.
        value: f64,
    },

    /// A URDF link inertia that no rigid body has (kg m²).
    #[error("URDF link '{link}': inertia (ixx, iyy, izz, ixy, ixz, iyz) = {values:?} {problem}")]
    Inertia {
        /// The link's name.
        link: String,
        /// The six values as the file gives them, kg m².
        values: [f64; 6],
        /// What is wrong, with the principal moments where they tell.
        problem: String,
    },

    /// A URDF joint value (origin, axis, transmission) out of range.
    #[error("URDF joint '{joint}': {field} = {value}; {allowed}")]
    JointValue {
        /// The joint's name.
        joint: String,
        /// The element or attribute.
        field: &'static str,
        /// The value as given.
        value: String,
        /// What is allowed.
        allowed: &'static str,
    },

    /// A URDF tree that branches into more than one moving chain.
    #[error("URDF link '{link}' has {count} branches with moving joints ({children}); only serial chains are supported: pass a tip link to end the chain (--tip {link}, the link where the chain branches, or a link further down one branch; robot.tip_link in a scenario): the branches beyond it and off the chain are then locked as a rigid payload, or left out with --branches drop")]
    Branching {
        /// The link where the tree branches.
        link: String,
        /// How many branches hold moving joints.
        count: usize,
        /// The branches, as `joint 'j' to 'child'`.
        children: String,
    },

    /// A URDF whose links and joints do not form one tree (the problem).
    #[error("URDF: {0}")]
    Structure(String),

    /// A model body MuJoCo cannot hold, found while writing MJCF.
    #[error("MJCF export: body '{body}': {problem}")]
    MjcfExport {
        /// The body (the model's link name).
        body: String,
        /// Why MuJoCo would refuse it.
        problem: String,
    },

    /// An [`MjcfOptions`](crate::MjcfOptions) value out of range.
    #[error("MJCF export option {field} = {value}; {allowed}")]
    MjcfOption {
        /// The option's field name.
        field: &'static str,
        /// The value as given.
        value: String,
        /// What is allowed.
        allowed: String,
    },

    /// `file:line: <element name="...">: problem` (the file an `<include>` brought in, if so).
    #[error("{file}:{line}: {element}: {problem}")]
    Mjcf {
        /// The file (or the label given for MJCF text).
        file: String,
        /// The 1-based line of the element (0 when the file cannot be read).
        line: u32,
        /// The element, as `<tag name="...">`.
        element: String,
        /// What is wrong, naming the attribute and its value.
        problem: String,
    },

    /// [`Model::to_fixed`](crate::Model::to_fixed) with the wrong number of joints.
    #[error("model '{model}' has {found} joints, not the {expected} of FixedModel<{expected}>")]
    DofMismatch {
        /// The model's name.
        model: String,
        /// The `N` asked for.
        expected: usize,
        /// The model's number of joints.
        found: usize,
    },

    /// A locked joint index past the last joint.
    #[error("lock: joint index {index} (0-based) is out of range; the model has {dof} joints")]
    LockIndex {
        /// The index given, 0-based.
        index: usize,
        /// The model's number of joints.
        dof: usize,
    },

    /// A joint locked twice.
    #[error("lock: joint index {index} (0-based) is given twice")]
    LockDuplicate {
        /// The index given twice, 0-based.
        index: usize,
    },

    /// A joint locked at a value that is not finite.
    #[error("lock: joint {index} (0-based) value {value} is not finite")]
    LockValue {
        /// The joint, 0-based.
        index: usize,
        /// The value given (rad or m).
        value: f64,
    },

    /// Every joint locked: nothing would move.
    #[error("lock: locking all {dof} joints leaves no degree of freedom")]
    LockAll {
        /// The model's number of joints.
        dof: usize,
    },
}
