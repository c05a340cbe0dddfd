//! URDF import (serial chains) and export.
//!
//! Import: the file is parsed with `urdf-rs`; the chain runs from the root
//! link (the one that is no joint's child) to `tip_link`, or, without a tip,
//! down the only branch that holds moving joints. Fixed joints are merged:
//! the child's mass, first moment and inertia are added to the link it hangs
//! from (parallel-axis theorem, in that link's frame), so is every branch
//! below a fixed joint and everything below the tip (moving joints there
//! count as locked at 0). Links fixed to the root join the world and drop
//! out. A `continuous` joint is a revolute joint without limits.
//!
//! Motor inertia is not part of URDF proper; it is read, as Drake does, from
//! `<transmission>` elements: `<joint name="..."/>` and in `<actuator>`
//! `<drake:rotor_inertia value="Jm"/>` with `<drake:gear_ratio value="G"/>`
//! (or `<mechanicalReduction>G</mechanicalReduction>`); armature = Jm G².
//!
//! Leniency (see [`crate::InertiaChecks`]): by default frame-only links,
//! point masses, rod and plate inertias load, as in Pinocchio, each with a
//! note; meshes (`package://` or not) and extension elements (`<gazebo>`,
//! `<drake:...>`, ...) play no part in the dynamics and are noted too
//! ([`Model::load_urdf_str`] returns the notes).
//!
//! Export ([`to_urdf`]) writes one URDF link per joint in its body frame
//! (the frame right after the joint's motion; for standard DH that is DH
//! frame i-1 turned by q_i, not DH frame i), joint offsets folded into the
//! joint origins, the end effector as the fixed child link `tool`, and the
//! armature as transmissions (rotor inertia = armature, gear ratio 1).

use std::collections::{HashMap, HashSet};
use std::fmt::Write as _;

use nalgebra::{Matrix3, Vector3};
use urdf_rs::{JointType, Robot};

use crate::error::ModelError;
use crate::inertia_check::{check, InertiaChecks, Refusal};
use crate::loaded_model::LoadedModel;
use crate::model::{JointInfo, JointKind, Model, RawJoint, DEFAULT_GRAVITY};
use crate::spatial::{Inertia, Iso};

/// Options for [`Model::from_urdf_str_with`].
#[derive(Clone, Debug)]
pub struct UrdfOptions {
    /// Last link of the chain (default: follow the only moving branch).
    pub tip_link: Option<String>,
    /// Which masses and inertias load (default: what robot files have, see
    /// [`InertiaChecks`]); `Strict` is the CLI's `--strict`.
    pub checks: InertiaChecks,
    pub gravity: Vector3<f64>,
}

impl Default for UrdfOptions {
    fn default() -> Self {
        UrdfOptions { tip_link: None, checks: InertiaChecks::default(), gravity: Vector3::from(DEFAULT_GRAVITY) }
    }
}

fn pose_iso(p: &urdf_rs::Pose) -> Iso {
    Iso::from_xyz_rpy(*p.xyz, *p.rpy)
}

/// The link's inertia in its own frame, after validation, with a note if it
/// is degenerate.
fn link_inertia(link: &urdf_rs::Link, checks: InertiaChecks) -> Result<(Inertia, Option<String>), ModelError> {
    let inl = &link.inertial;
    let m = inl.mass.value;
    let i = &inl.inertia;
    let values = [i.ixx, i.iyy, i.izz, i.ixy, i.ixz, i.iyz];
    let err = |problem: String| ModelError::Inertia { link: link.name.clone(), values, problem };
    if inl.origin.xyz.iter().chain(inl.origin.rpy.iter()).any(|v| !v.is_finite()) {
        return Err(err(format!("has a non-finite inertial origin {:?} {:?}", *inl.origin.xyz, *inl.origin.rpy)));
    }
    let mat = Matrix3::new(i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz);
    let note = match check(m, &mat, checks) {
        Ok(n) => n.map(|n| format!("URDF link '{}': {n}", link.name)),
        Err(Refusal::Mass(value)) => return Err(ModelError::Mass { link: link.name.clone(), value }),
        Err(Refusal::Inertia(problem)) => return Err(err(problem)),
    };
    let frame = pose_iso(&inl.origin);
    Ok((Inertia::from_com(m, Vector3::zeros(), mat).to_parent(&frame), note))
}

/// Rotor inertia and gear ratio per joint name, from `<transmission>` elements.
fn armatures(xml: &str) -> Result<HashMap<String, f64>, ModelError> {
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut out = HashMap::new();
    let (mut inside, mut joint, mut rotor, mut gear) = (false, None::<String>, None::<f64>, None::<f64>);
    let mut in_reduction = false;
    let bad = |e: String| ModelError::UrdfParse(format!("in <transmission>: {e}"));
    let num = |s: &str, what: &str| s.trim().parse::<f64>().map_err(|_| ModelError::UrdfParse(format!("in <transmission>: {what} = '{s}' is not a number")));
    loop {
        let ev = reader.read_event().map_err(|e| ModelError::UrdfParse(e.to_string()))?;
        match &ev {
            Event::Start(e) | Event::Empty(e) => {
                let name = e.name();
                let attr = |key: &str| -> Result<Option<String>, ModelError> {
                    match e.try_get_attribute(key).map_err(|x| bad(x.to_string()))? {
                        Some(a) => Ok(Some(a.unescape_value().map_err(|x| bad(x.to_string()))?.into_owned())),
                        None => Ok(None),
                    }
                };
                match name.as_ref() {
                    b"transmission" => {
                        inside = true;
                        (joint, rotor, gear) = (None, None, None);
                    }
                    b"joint" if inside => joint = attr("name")?,
                    b"drake:rotor_inertia" if inside => rotor = attr("value")?.map(|v| num(&v, "rotor_inertia")).transpose()?,
                    b"drake:gear_ratio" if inside => gear = attr("value")?.map(|v| num(&v, "gear_ratio")).transpose()?,
                    b"mechanicalReduction" if inside && matches!(ev, Event::Start(_)) => in_reduction = true,
                    _ => {}
                }
            }
            Event::Text(t) if in_reduction && gear.is_none() => {
                let s = t.decode().map_err(|x| bad(x.to_string()))?;
                gear = Some(num(&s, "mechanicalReduction")?);
            }
            Event::End(e) => match e.name().as_ref() {
                b"mechanicalReduction" => in_reduction = false,
                b"transmission" => {
                    inside = false;
                    if let (Some(j), Some(r)) = (joint.take(), rotor) {
                        let g = gear.unwrap_or(1.0);
                        if !(r.is_finite() && r >= 0.0 && g.is_finite()) {
                            return Err(ModelError::JointValue { joint: j, field: "rotor inertia, gear ratio", value: format!("{r}, {g}"), allowed: "rotor inertia must be finite and >= 0, gear ratio finite" });
                        }
                        out.insert(j, r * g * g);
                    }
                }
                _ => {}
            },
            Event::Eof => break,
            _ => {}
        }
    }
    Ok(out)
}

struct Tree<'a> {
    robot: &'a Robot,
    links: HashMap<&'a str, &'a urdf_rs::Link>,
    children: HashMap<&'a str, Vec<&'a urdf_rs::Joint>>,
    parent: HashMap<&'a str, &'a urdf_rs::Joint>,
    checks: InertiaChecks,
}

impl<'a> Tree<'a> {
    fn new(robot: &'a Robot, checks: InertiaChecks) -> Result<Self, ModelError> {
        let mut links = HashMap::new();
        for l in &robot.links {
            if links.insert(l.name.as_str(), l).is_some() {
                return Err(ModelError::Structure(format!("link '{}' is defined twice", l.name)));
            }
        }
        let mut children: HashMap<&str, Vec<&urdf_rs::Joint>> = HashMap::new();
        let mut parent = HashMap::new();
        let mut names = HashSet::new();
        for j in &robot.joints {
            if !names.insert(j.name.as_str()) {
                return Err(ModelError::Structure(format!("joint '{}' is defined twice", j.name)));
            }
            match j.joint_type {
                JointType::Revolute | JointType::Continuous | JointType::Prismatic | JointType::Fixed => {}
                ref other => return Err(ModelError::UnsupportedJoint { joint: j.name.clone(), kind: format!("{other:?}").to_lowercase() }),
            }
            for l in [&j.parent.link, &j.child.link] {
                if !links.contains_key(l.as_str()) {
                    return Err(ModelError::Structure(format!("joint '{}' refers to link '{l}', which is not defined", j.name)));
                }
            }
            if parent.insert(j.child.link.as_str(), j).is_some() {
                return Err(ModelError::Structure(format!("link '{}' is the child of two joints", j.child.link)));
            }
            children.entry(j.parent.link.as_str()).or_default().push(j);
        }
        Ok(Tree { robot, links, children, parent, checks })
    }

    fn root(&self) -> Result<&'a str, ModelError> {
        let roots: Vec<&str> = self.robot.links.iter().map(|l| l.name.as_str()).filter(|l| !self.parent.contains_key(l)).collect();
        match roots.as_slice() {
            [r] => Ok(r),
            [] => Err(ModelError::Structure("no root link (the joints form a cycle)".into())),
            many => Err(ModelError::Structure(format!("{} root links ({}); a robot has one", many.len(), many.join(", ")))),
        }
    }

    fn kids(&self, link: &str) -> &[&'a urdf_rs::Joint] {
        self.children.get(link).map(Vec::as_slice).unwrap_or(&[])
    }

    fn has_moving(&self, link: &str) -> bool {
        self.kids(link).iter().any(|j| j.joint_type != JointType::Fixed || self.has_moving(&j.child.link))
    }

    /// Inertia of `link` and its whole subtree (joints at 0), in the frame
    /// `pose` (pose of `link` in the target frame). `skip` is a child not to
    /// include (the next link of the chain).
    fn subtree_inertia(&self, link: &str, pose: &Iso, skip: Option<&str>, acc: &mut Inertia) -> Result<(), ModelError> {
        *acc = acc.add(&link_inertia(self.links[link], self.checks)?.0.to_parent(pose));
        for j in self.kids(link) {
            if Some(j.child.link.as_str()) == skip {
                continue;
            }
            let child_pose = pose.compose(&joint_origin(j)?);
            self.subtree_inertia(&j.child.link, &child_pose, None, acc)?;
        }
        Ok(())
    }
}

fn joint_origin(j: &urdf_rs::Joint) -> Result<Iso, ModelError> {
    let o = &j.origin;
    if o.xyz.iter().chain(o.rpy.iter()).any(|v| !v.is_finite()) {
        return Err(ModelError::JointValue { joint: j.name.clone(), field: "origin", value: format!("xyz {:?} rpy {:?}", *o.xyz, *o.rpy), allowed: "must be finite" });
    }
    Ok(pose_iso(o))
}

impl Model {
    /// Model from URDF text with the default (physical) checks; see
    /// [`Model::from_urdf_str_with`].
    pub fn from_urdf_str(xml: &str, tip_link: Option<&str>) -> Result<Model, ModelError> {
        Self::from_urdf_str_with(xml, &UrdfOptions { tip_link: tip_link.map(str::to_string), ..UrdfOptions::default() })
    }

    pub fn from_urdf_file(path: &std::path::Path, tip_link: Option<&str>) -> Result<Model, ModelError> {
        let xml = std::fs::read_to_string(path).map_err(|e| ModelError::UrdfParse(format!("cannot read {}: {e}", path.display())))?;
        Self::from_urdf_str(&xml, tip_link)
    }

    pub fn from_urdf_str_with(xml: &str, opts: &UrdfOptions) -> Result<Model, ModelError> {
        Self::load_urdf_str(xml, opts).map(|l| l.model)
    }

    /// Model from URDF text with the notes of what loaded leniently or was
    /// ignored (see the module docs).
    pub fn load_urdf_str(xml: &str, opts: &UrdfOptions) -> Result<LoadedModel, ModelError> {
        let robot = urdf_rs::read_from_string(xml).map_err(|e| ModelError::UrdfParse(e.to_string()))?;
        let arm = armatures(xml)?;
        let tree = Tree::new(&robot, opts.checks)?;
        let mut notes = vec![];
        for l in &robot.links {
            notes.extend(link_inertia(l, opts.checks)?.1);
        }
        notes.extend(crate::urdf_notes::scan(xml));
        let root = tree.root()?;
        // The chain of joints from the root to the tip.
        let path: Vec<&urdf_rs::Joint> = match &opts.tip_link {
            Some(tip) => {
                if !tree.links.contains_key(tip.as_str()) {
                    return Err(ModelError::Structure(format!("tip link '{tip}' is not defined")));
                }
                let mut p = vec![];
                let mut l = tip.as_str();
                while let Some(j) = tree.parent.get(l) {
                    p.push(*j);
                    l = &j.parent.link;
                }
                p.reverse();
                p
            }
            None => {
                let mut p = vec![];
                let mut l = root;
                loop {
                    let moving: Vec<&&urdf_rs::Joint> = tree.kids(l).iter().filter(|j| j.joint_type != JointType::Fixed || tree.has_moving(&j.child.link)).collect();
                    match moving.as_slice() {
                        [] => {
                            // Follow an unbranched fixed tail to put the end effector at its end.
                            match tree.kids(l) {
                                [j] => {
                                    p.push(*j);
                                    l = &j.child.link;
                                }
                                _ => break,
                            }
                        }
                        [j] => {
                            p.push(**j);
                            l = &j.child.link;
                        }
                        many => {
                            let names: Vec<String> = many.iter().map(|j| format!("joint '{}' to '{}'", j.name, j.child.link)).collect();
                            return Err(ModelError::Branching { link: l.to_string(), count: many.len(), children: names.join(", ") });
                        }
                    }
                }
                p
            }
        };
        // Branches off the chain above the tip may only be fixed.
        for (k, j) in path.iter().enumerate() {
            let l = j.parent.link.as_str();
            let off: Vec<String> = tree.kids(l).iter().filter(|c| c.name != j.name && (c.joint_type != JointType::Fixed || tree.has_moving(&c.child.link))).map(|c| format!("joint '{}' to '{}'", c.name, c.child.link)).collect();
            if !off.is_empty() {
                return Err(ModelError::Branching { link: l.to_string(), count: off.len() + 1, children: format!("joint '{}' to '{}' on the chain, {}", path[k].name, path[k].child.link, off.join(", ")) });
            }
        }
        let mut raw: Vec<RawJoint> = vec![];
        // Pose of the current link in the last moving child frame (or the world).
        let mut acc = Iso::IDENTITY;
        let mut world = Inertia::ZERO;
        let mut link = root;
        for (k, j) in path.iter().enumerate() {
            let target = match raw.last_mut() {
                Some(r) => &mut r.inertia,
                None => &mut world,
            };
            tree.subtree_inertia(link, &acc, Some(&j.child.link), target)?;
            let origin = joint_origin(j)?;
            let _ = k;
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
        tree.subtree_inertia(link, &acc, None, &mut last.inertia)?;
        Ok(LoadedModel { model: Model::assemble(robot.name.clone(), raw, acc, opts.gravity), notes })
    }
}

fn xyz_rpy(x: &Iso) -> String {
    let t = x.trans;
    let r = x.rpy();
    format!("xyz=\"{:?} {:?} {:?}\" rpy=\"{:?} {:?} {:?}\"", t.x, t.y, t.z, r[0], r[1], r[2])
}

/// URDF text of a model (see the module docs for the frames used). Loading
/// it back gives the same M, bias, gravity torque and end-effector pose;
/// use [`InertiaChecks::PsdOnly`] for DH tables with rotor-like links.
pub fn to_urdf(model: &Model) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "<?xml version=\"1.0\"?>");
    let _ = writeln!(s, "<robot name=\"{}\" xmlns:drake=\"http://drake.mit.edu\">", escape(&model.name));
    let names: Vec<String> = model.joints.iter().map(|j| escape(&j.link)).collect();
    let base = unique("base", &names);
    let tool = unique("tool", &names);
    let _ = writeln!(s, "  <link name=\"{base}\"/>");
    let mut parent = base.clone();
    for (i, b) in model.bodies.iter().enumerate() {
        let info = &model.joints[i];
        let c = b.inertia.com();
        let ic = b.inertia.i_com();
        let _ = writeln!(s, "  <link name=\"{}\">", names[i]);
        let _ = writeln!(s, "    <inertial>\n      <origin xyz=\"{:?} {:?} {:?}\" rpy=\"0 0 0\"/>\n      <mass value=\"{:?}\"/>", c.x, c.y, c.z, b.inertia.m);
        let _ = writeln!(s, "      <inertia ixx=\"{:?}\" iyy=\"{:?}\" izz=\"{:?}\" ixy=\"{:?}\" ixz=\"{:?}\" iyz=\"{:?}\"/>\n    </inertial>\n  </link>", ic[(0, 0)], ic[(1, 1)], ic[(2, 2)], ic[(0, 1)], ic[(0, 2)], ic[(1, 2)]);
        let offset = match b.kind {
            JointKind::Revolute => Iso::rot_z(b.offset),
            JointKind::Prismatic => Iso::translation(0.0, 0.0, b.offset),
        };
        let origin = b.tree.compose(&offset);
        let kind = match (b.kind, info.qlim) {
            (JointKind::Prismatic, _) => "prismatic",
            (JointKind::Revolute, Some(_)) => "revolute",
            (JointKind::Revolute, None) => "continuous",
        };
        let _ = writeln!(s, "  <joint name=\"{}\" type=\"{kind}\">\n    <origin {}/>\n    <parent link=\"{parent}\"/>\n    <child link=\"{}\"/>\n    <axis xyz=\"0 0 1\"/>", escape(&info.name), xyz_rpy(&origin), names[i]);
        if let Some([lo, hi]) = info.qlim {
            let _ = writeln!(s, "    <limit lower=\"{lo:?}\" upper=\"{hi:?}\" effort=\"0\" velocity=\"0\"/>");
        }
        let _ = writeln!(s, "  </joint>");
        parent = names[i].clone();
    }
    let _ = writeln!(s, "  <link name=\"{tool}\"/>\n  <joint name=\"{tool}_fixed\" type=\"fixed\">\n    <origin {}/>\n    <parent link=\"{parent}\"/>\n    <child link=\"{tool}\"/>\n  </joint>", xyz_rpy(&model.ee));
    for (b, info) in model.bodies.iter().zip(&model.joints) {
        if b.armature != 0.0 {
            let j = escape(&info.name);
            let _ = writeln!(s, "  <transmission name=\"{j}_transmission\">\n    <type>transmission_interface/SimpleTransmission</type>\n    <joint name=\"{j}\"/>\n    <actuator name=\"{j}_motor\">\n      <drake:rotor_inertia value=\"{:?}\"/>\n      <drake:gear_ratio value=\"1\"/>\n    </actuator>\n  </transmission>", b.armature);
        }
    }
    let _ = writeln!(s, "</robot>");
    s
}

fn unique(base: &str, taken: &[String]) -> String {
    let mut n = base.to_string();
    while taken.contains(&n) {
        n.push('_');
    }
    n
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}
