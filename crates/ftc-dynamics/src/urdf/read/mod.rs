//! URDF import of serial chains. URDF describes trees with fixed joints,
//! meshes and extensions; the reader reduces that to the serial chain the
//! algorithms need and says (in notes) what it merged or ignored.
//!
//! What is read, and how, is on [`Model::load_urdf_str`].

mod links;
mod notes;
mod transmission;

use nalgebra::Vector3;
use urdf_rs::JointType;

use crate::branches::Branches;
use crate::error::ModelError;
use crate::inertia_check::InertiaChecks;
use crate::loaded_model::LoadedModel;
use crate::model::{welded_to, JointInfo, JointKind, Model, RawJoint, DEFAULT_GRAVITY};
use crate::spatial::{Inertia, Iso};
use links::{joint_origin, link_inertia, Tree};

/// Options for [`Model::from_urdf_str_with`].
#[derive(Clone, Debug)]
pub struct UrdfOptions {
    /// Last link of the chain (default: follow the only moving branch).
    pub tip_link: Option<String>,
    /// Branches with moving joints beyond the tip or off the chain: locked
    /// at 0 as a rigid payload (default) or dropped.
    pub branches: Branches,
    /// Which masses and inertias load (default: what robot files have, see
    /// [`InertiaChecks`]); `Strict` is the CLI's `--strict`.
    pub checks: InertiaChecks,
    /// Gravity acceleration in the world frame (m/s²; URDF has no gravity;
    /// default `[0, 0, -9.81]`).
    pub gravity: Vector3<f64>,
}

impl Default for UrdfOptions {
    fn default() -> Self {
        UrdfOptions { tip_link: None, branches: Branches::Lock, checks: InertiaChecks::default(), gravity: Vector3::from(DEFAULT_GRAVITY) }
    }
}

impl Model {
    /// Model from URDF text with the default checks
    /// ([`InertiaChecks::Lenient`]), the chain ending at `tip_link` (or
    /// following the only moving branch); see [`Model::load_urdf_str`].
    pub fn from_urdf_str(xml: &str, tip_link: Option<&str>) -> Result<Model, ModelError> {
        Self::from_urdf_str_with(xml, &UrdfOptions { tip_link: tip_link.map(str::to_string), ..UrdfOptions::default() })
    }

    /// [`Model::from_urdf_str`] on the file at `path` (read as it is: for the
    /// checks and messages of the command-line tool use
    /// [`load_urdf_file`](crate::load_urdf_file)).
    pub fn from_urdf_file(path: &std::path::Path, tip_link: Option<&str>) -> Result<Model, ModelError> {
        let xml = std::fs::read_to_string(path).map_err(|e| ModelError::UrdfParse(format!("cannot read {}: {e}", path.display())))?;
        Self::from_urdf_str(&xml, tip_link)
    }

    /// Model from URDF text with `opts`, without the notes.
    pub fn from_urdf_str_with(xml: &str, opts: &UrdfOptions) -> Result<Model, ModelError> {
        Self::load_urdf_str(xml, opts).map(|l| l.model)
    }

    /// Model from URDF text with the notes of what loaded leniently or was
    /// ignored.
    ///
    /// The file is parsed with `urdf-rs`; the chain runs from the root
    /// link (the one that is no joint's child) to `tip_link`, or, without a tip,
    /// down the only branch that holds moving joints. Fixed joints are merged:
    /// the child's mass, first moment and inertia are added to the link it hangs
    /// from (parallel-axis theorem, in that link's frame), so is every branch
    /// below a fixed joint and everything below the tip (moving joints there
    /// count as locked at 0). Links fixed to the root join the world and drop
    /// out. A `continuous` joint is a revolute joint without limits. With a
    /// tip, branches holding moving joints beyond it or off the chain (a
    /// gripper's fingers) are locked at 0 as a payload or dropped
    /// ([`UrdfOptions::branches`]), each with a note; without one, a tree
    /// that branches is refused naming the link where it does.
    ///
    /// Motor inertia is not part of URDF proper; it is read, as Drake does, from
    /// `<transmission>` elements: `<joint name="..."/>` and in `<actuator>`
    /// `<drake:rotor_inertia value="Jm"/>` with `<drake:gear_ratio value="G"/>`
    /// (or `<mechanicalReduction>G</mechanicalReduction>`); armature = Jm G².
    ///
    /// Leniency (see [`crate::InertiaChecks`]): by default frame-only links,
    /// point masses, rod and plate inertias load, as in Pinocchio, each with a
    /// note; meshes (`package://` or not) and extension elements (`<gazebo>`,
    /// `<drake:...>`, ...) play no part in the dynamics and are noted too
    /// ([`Model::load_urdf_str`] returns the notes).
    pub fn load_urdf_str(xml: &str, opts: &UrdfOptions) -> Result<LoadedModel, ModelError> {
        let robot = urdf_rs::read_from_string(xml).map_err(|e| ModelError::UrdfParse(e.to_string()))?;
        let arm = transmission::armatures(xml)?;
        let tree = Tree::new(&robot, opts.checks, opts.branches)?;
        let mut notes = vec![];
        for l in &robot.links {
            notes.extend(link_inertia(l, opts.checks)?.1);
        }
        notes.extend(notes::scan(xml));
        let root = tree.root()?;
        let path = tree.chain(root, opts.tip_link.as_deref())?;
        let mut raw: Vec<RawJoint> = vec![];
        // Pose of the current link in the last moving child frame (or the world).
        let mut acc = Iso::IDENTITY;
        let mut world = Inertia::ZERO;
        let mut link = root;
        for j in &path {
            let onto = raw.last().map(|r| r.info.link.clone());
            tree.off_chain(link, &acc, Some(&j.child.link), welded_to(&mut raw, &mut world), onto.as_deref(), &mut notes)?;
            let origin = joint_origin(j)?;
            if j.joint_type == JointType::Fixed {
                acc = acc.compose(&origin);
            } else {
                let a = Vector3::from(*j.axis.xyz);
                let norm = a.norm();
                if !(norm.is_finite() && norm > 1e-12) {
                    return Err(ModelError::JointValue { joint: j.name.clone(), field: "axis", value: format!("{:?}", *j.axis.xyz), allowed: "must be a finite nonzero vector" });
                }
                let kind = if j.joint_type == JointType::Prismatic { JointKind::Prismatic } else { JointKind::Revolute };
                let lim = &j.limit;
                let qlim = (j.joint_type != JointType::Continuous && lim.lower.is_finite() && lim.upper.is_finite() && lim.lower < lim.upper).then_some([lim.lower, lim.upper]);
                raw.push(RawJoint {
                    tree: acc.compose(&origin),
                    axis: a / norm,
                    kind,
                    offset: 0.0,
                    inertia: Inertia::ZERO,
                    armature: arm.get(&j.name).copied().unwrap_or(0.0),
                    to_link: Iso::IDENTITY,
                    info: JointInfo {
                        name: j.name.clone(),
                        link: j.child.link.clone(),
                        kind,
                        qlim,
                        damping: j.dynamics.as_ref().map_or(0.0, |d| d.damping),
                        frictionloss: j.dynamics.as_ref().map_or(0.0, |d| d.friction),
                    },
                });
                acc = Iso::IDENTITY;
            }
            link = &j.child.link;
        }
        let Some(last) = raw.last_mut() else {
            return Err(ModelError::Structure("the chain has no revolute, continuous or prismatic joint".into()));
        };
        // The tip and everything below it ride on the last moving link.
        let onto = last.info.link.clone();
        tree.off_chain(link, &acc, None, &mut last.inertia, Some(&onto), &mut notes)?;
        Ok(LoadedModel { model: Model::assemble(robot.name.clone(), raw, acc, opts.gravity), notes })
    }
}
