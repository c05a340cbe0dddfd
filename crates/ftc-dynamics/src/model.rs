//! The immutable model: a serial chain of 1-DoF joints.
//!
//! It is a leaf, as in Pinocchio: the model holds the chain's constants and
//! each algorithm (RNEA, CRBA, kinematics, ...) is a file of its own on top,
//! so a new algorithm never changes the model and the model never depends on
//! an algorithm.
//!
//! Internally every joint moves about (revolute) or along (prismatic) the local
//! z axis of its *body frame*, the frame attached to the moving link right
//! after the joint's motion. Arbitrary joint axes (URDF) are rotated onto z
//! when the model is built, so the algorithms never multiply by a general
//! motion subspace. Body `i`'s pose in its parent (body `i-1`, or the world
//! for `i = 0`) is `tree_i * J(q_i + offset_i)` with `J` = `Rz` or `Tz`.
//!
//! The user-facing *link frame* of each joint (the DH frame i, or the URDF child
//! link frame) is kept as the fixed transform `to_link` from the body frame;
//! the end-effector frame as `ee` from the last body frame.

use nalgebra::{DVector, Matrix3, Rotation3, SVector, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::ModelError;
use crate::spatial::{Inertia, Iso};

/// Joint type of a 1-DoF joint.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum JointKind {
    /// Turns about its axis; the joint coordinate is an angle (rad), the
    /// generalised force a torque (N m).
    #[default]
    Revolute,
    /// Slides along its axis; the joint coordinate is a length (m), the
    /// generalised force a force (N).
    Prismatic,
}

#[derive(Clone, Copy, Debug)]
pub(crate) struct Body {
    pub tree: Iso,
    pub kind: JointKind,
    pub offset: f64,
    /// In the body frame.
    pub inertia: Inertia,
    /// Reflected motor inertia (`Jm G^2`), added to `M_ii`.
    pub armature: f64,
}

impl Body {
    /// Pose of the body frame in its parent at joint value `q` (offset added
    /// here): `tree * Rz(q + offset)` or `tree * Tz(q + offset)`.
    #[inline(always)]
    pub(crate) fn joint_transform(&self, q: f64) -> Iso {
        let qj = q + self.offset;
        let r = &self.tree.rot;
        match self.kind {
            JointKind::Revolute => {
                let (s, c) = qj.sin_cos();
                // tree.rot * Rz(q): only the first two columns change.
                let c0 = r.column(0);
                let c1 = r.column(1);
                let mut rot = *r;
                rot.set_column(0, &(c0 * c + c1 * s));
                rot.set_column(1, &(c1 * c - c0 * s));
                Iso { rot, trans: self.tree.trans }
            }
            JointKind::Prismatic => Iso { rot: *r, trans: self.tree.trans + r.column(2) * qj },
        }
    }

    /// The body's pose in its parent at `q = 0`, as the writers put it:
    /// `tree * Rz(offset)` (or `* Tz(offset)`), the offset folded in.
    pub(crate) fn pose_at_zero(&self) -> Iso {
        let offset = match self.kind {
            JointKind::Revolute => Iso::rot_z(self.offset),
            JointKind::Prismatic => Iso::translation(0.0, 0.0, self.offset),
        };
        self.tree.compose(&offset)
    }
}

/// Every body's [`Body::joint_transform`] at `q`, into `xs`.
#[inline(always)]
pub(crate) fn joint_transforms(bodies: &[Body], q: &[f64], xs: &mut [Iso]) {
    for ((x, b), &qi) in xs.iter_mut().zip(bodies).zip(q) {
        *x = b.joint_transform(qi);
    }
}

/// Descriptive data of a joint, not used by the algorithms.
#[derive(Clone, Debug, PartialEq)]
pub struct JointInfo {
    /// The joint's name (from the file, or `joint{i}` for DH tables, 1-based).
    pub name: String,
    /// Name of the link this joint moves.
    pub link: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// `[lower, upper]` in the model's joint coordinate (rad or m), if known.
    pub qlim: Option<[f64; 2]>,
    /// Viscous friction (N m s/rad or N s/m) the source file gives (URDF
    /// `<dynamics damping>`, MJCF `damping`); kept for a plant that models
    /// friction, never used by the rigid-body algorithms (no friction here).
    pub damping: f64,
    /// Dry friction (N m or N) the source gives (URDF `friction`, MJCF
    /// `frictionloss`); kept like `damping`.
    pub frictionloss: f64,
}

/// General model for any number of joints (heap storage, built once).
#[derive(Clone, Debug)]
pub struct Model {
    pub(crate) name: String,
    pub(crate) bodies: Vec<Body>,
    pub(crate) to_link: Vec<Iso>,
    pub(crate) ee: Iso,
    pub(crate) gravity: Vector3<f64>,
    pub(crate) joints: Vec<JointInfo>,
}

/// Model with a compile-time number of joints: stack arrays only, so every
/// algorithm on it runs without touching the heap.
#[derive(Clone, Copy, Debug)]
pub struct FixedModel<const N: usize> {
    pub(crate) bodies: [Body; N],
    pub(crate) to_link: [Iso; N],
    pub(crate) ee: Iso,
    pub(crate) gravity: Vector3<f64>,
}

/// A joint as a model source describes it, before axis alignment.
pub(crate) struct RawJoint {
    /// Parent link frame (previous `RawJoint`'s child frame) to joint frame.
    pub tree: Iso,
    /// Unit axis in the joint frame.
    pub axis: Vector3<f64>,
    pub kind: JointKind,
    pub offset: f64,
    /// In the child frame (joint frame moved by the joint).
    pub inertia: Inertia,
    pub armature: f64,
    /// Child frame to the user-facing link frame.
    pub to_link: Iso,
    pub info: JointInfo,
}

pub(crate) const DEFAULT_GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// While a reader walks a chain: the inertia that what it meets now is welded
/// to, the last moving joint's child (`raw`'s last), or the world before the
/// first moving joint.
pub(crate) fn welded_to<'a>(raw: &'a mut [RawJoint], world: &'a mut Inertia) -> &'a mut Inertia {
    match raw.last_mut() {
        Some(r) => &mut r.inertia,
        None => world,
    }
}

fn align_z(axis: &Vector3<f64>) -> Matrix3<f64> {
    let z = Vector3::z();
    if (axis - z).norm() < 1e-15 {
        Matrix3::identity()
    } else if (axis + z).norm() < 1e-15 {
        Iso::rot_x(std::f64::consts::PI).rot
    } else {
        Rotation3::rotation_between(&z, axis).map(|r| r.into_inner()).unwrap_or_else(|| Iso::rot_x(std::f64::consts::PI).rot)
    }
}

impl Model {
    /// Rotates each raw child frame `B` to `B' = B R_a` with `R_a z = axis`, so
    /// `Rot(axis, q) R_a = R_a Rz(q)`: the joint becomes a z joint and everything
    /// expressed in `B` is re-expressed in `B'`.
    pub(crate) fn assemble(name: String, raw: Vec<RawJoint>, ee: Iso, gravity: Vector3<f64>) -> Model {
        let mut bodies = Vec::with_capacity(raw.len());
        let mut to_link = Vec::with_capacity(raw.len());
        let mut joints = Vec::with_capacity(raw.len());
        // Pose of the previous raw child frame in the previous body frame.
        let mut prev = Iso::IDENTITY;
        for r in raw {
            let ra = align_z(&r.axis);
            let ra_iso = Iso::new(ra, Vector3::zeros());
            let back = Iso::new(ra.transpose(), Vector3::zeros());
            bodies.push(Body {
                tree: prev.compose(&r.tree).compose(&ra_iso),
                kind: r.kind,
                offset: r.offset,
                inertia: r.inertia.to_parent(&back),
                armature: r.armature,
            });
            to_link.push(back.compose(&r.to_link));
            joints.push(r.info);
            prev = back;
        }
        Model { name, bodies, to_link, ee: prev.compose(&ee), gravity, joints }
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.bodies.len()
    }

    /// Panics unless `v` (named `what` in the message) has one entry per joint.
    #[track_caller]
    pub(crate) fn check_len(&self, what: &str, v: &DVector<f64>) {
        assert_eq!(v.len(), self.dof(), "{what} has {} entries; model '{}' has {} joints", v.len(), self.name, self.dof());
    }

    /// The robot's name (the DH table's, the URDF `<robot name>`, the MJCF `model`).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Each joint's name, link, kind, limits and the friction its file gave, base first.
    pub fn joints(&self) -> &[JointInfo] {
        &self.joints
    }

    /// Gravity acceleration in the world (base) frame, m/s².
    pub fn gravity_vector(&self) -> Vector3<f64> {
        self.gravity
    }

    /// The same arm under gravity acceleration `g` (world frame, m/s²).
    pub fn with_gravity(mut self, g: Vector3<f64>) -> Model {
        self.gravity = g;
        self
    }

    /// Places the robot's base (DH frame 0 / URDF root) at `base` in the world.
    pub fn with_base(mut self, base: Iso) -> Model {
        if let Some(b) = self.bodies.first_mut() {
            b.tree = base.compose(&b.tree);
        }
        self
    }

    /// Appends a tool transform to the end-effector frame.
    pub fn with_tool(mut self, tool: Iso) -> Model {
        self.ee = self.ee.compose(&tool);
        self
    }

    /// The same arm under another name.
    pub fn with_name(mut self, name: &str) -> Model {
        self.name = name.to_string();
        self
    }

    /// Reflected motor inertia of each joint (kg m² or kg; added to the diagonal of M).
    pub fn armature(&self) -> Vec<f64> {
        self.bodies.iter().map(|b| b.armature).collect()
    }

    /// Copy without motor inertia (the rigid-body part only).
    pub fn without_armature(&self) -> Model {
        let mut m = self.clone();
        m.bodies.iter_mut().for_each(|b| b.armature = 0.0);
        m
    }

    /// Total mass of the moving links, kg.
    pub fn total_mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.inertia.m).sum()
    }

    /// Stack-allocated copy for a known number of joints.
    pub fn to_fixed<const N: usize>(&self) -> Result<FixedModel<N>, ModelError> {
        if self.dof() != N {
            return Err(ModelError::DofMismatch { model: self.name.clone(), expected: N, found: self.dof() });
        }
        Ok(FixedModel {
            bodies: std::array::from_fn(|i| self.bodies[i]),
            to_link: std::array::from_fn(|i| self.to_link[i]),
            ee: self.ee,
            gravity: self.gravity,
        })
    }
}

impl<const N: usize> FixedModel<N> {
    /// Number of joints.
    pub const DOF: usize = N;

    /// Every body's pose in its parent at `q`, built in place (no identity
    /// fill to overwrite).
    #[inline(always)]
    pub(crate) fn joint_transforms(&self, q: &SVector<f64, N>) -> [Iso; N] {
        std::array::from_fn(|i| self.bodies[i].joint_transform(q[i]))
    }

    /// Gravity acceleration in the world (base) frame, m/s².
    pub fn gravity_vector(&self) -> Vector3<f64> {
        self.gravity
    }
}
