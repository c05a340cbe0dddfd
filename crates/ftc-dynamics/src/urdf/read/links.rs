//! The link tree of a URDF file: who hangs from whom, and each link's
//! checked inertia. The reader walks it to pick the chain and to merge what
//! is fixed; kept apart so the walk reads without the bookkeeping.

use std::collections::{HashMap, HashSet};

use nalgebra::{Matrix3, Vector3};
use urdf_rs::{JointType, Robot};

use crate::branches::Branches;
use crate::error::ModelError;
use crate::inertia_check::{check, InertiaChecks, Refusal};
use crate::spatial::{Inertia, Iso};

fn pose_iso(p: &urdf_rs::Pose) -> Iso {
    Iso::from_xyz_rpy(*p.xyz, *p.rpy)
}

/// The link's inertia in its own frame, after validation, with a note if it
/// is degenerate.
pub(super) fn link_inertia(link: &urdf_rs::Link, checks: InertiaChecks) -> Result<(Inertia, Option<String>), ModelError> {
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

/// The links by name and the joints by parent and by child link.
pub(super) struct Tree<'a> {
    robot: &'a Robot,
    links: HashMap<&'a str, &'a urdf_rs::Link>,
    children: HashMap<&'a str, Vec<&'a urdf_rs::Joint>>,
    parent: HashMap<&'a str, &'a urdf_rs::Joint>,
    checks: InertiaChecks,
    branches: Branches,
}

impl<'a> Tree<'a> {
    pub fn new(robot: &'a Robot, checks: InertiaChecks, branches: Branches) -> Result<Self, ModelError> {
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
        Ok(Tree { robot, links, children, parent, checks, branches })
    }

    pub fn root(&self) -> Result<&'a str, ModelError> {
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

    /// The joints from `root` to the tip link (`tip`, or the end of the only
    /// branch that holds moving joints, down an unbranched fixed tail).
    pub fn chain(&self, root: &'a str, tip: Option<&str>) -> Result<Vec<&'a urdf_rs::Joint>, ModelError> {
        let path: Vec<&'a urdf_rs::Joint> = match tip {
            Some(tip) => {
                if !self.links.contains_key(tip) {
                    return Err(ModelError::Structure(format!("tip link '{tip}' is not defined")));
                }
                let mut p = vec![];
                let mut l = tip;
                while let Some(j) = self.parent.get(l) {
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
                    let moving: Vec<&&urdf_rs::Joint> = self.kids(l).iter().filter(|j| j.joint_type != JointType::Fixed || self.has_moving(&j.child.link)).collect();
                    match moving.as_slice() {
                        [] => {
                            // Follow an unbranched fixed tail to put the end effector at its end.
                            match self.kids(l) {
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
        Ok(path)
    }

    /// Inertia of `link` and of its subtrees but `skip` (the next link of the
    /// chain), added to `acc` in the frame `pose` (as `subtree_inertia`);
    /// the subtrees holding moving joints are branches, locked at 0 or
    /// left out as the tree's `branches` says, each with a note. `onto` names the link
    /// that carries them (None: the world).
    pub fn off_chain(&self, link: &str, pose: &Iso, skip: Option<&str>, acc: &mut Inertia, onto: Option<&str>, notes: &mut Vec<String>) -> Result<(), ModelError> {
        *acc = acc.add(&link_inertia(self.links[link], self.checks)?.0.to_parent(pose));
        for j in self.kids(link) {
            if Some(j.child.link.as_str()) == skip {
                continue;
            }
            if j.joint_type != JointType::Fixed || self.has_moving(&j.child.link) {
                let mut names = vec![];
                self.moving_names(j, &mut names);
                let what = format!("URDF joint '{}' to link '{}' and the links below it (moving joint{} {})", j.name, j.child.link, if names.len() == 1 { "" } else { "s" }, names.join(", "));
                notes.push(match (self.branches, onto) {
                    (Branches::Drop, _) => format!("{what}: dropped (--branches drop): no part of the model, their mass left out"),
                    (Branches::Lock, None) => format!("{what}: off the chain and fixed to the world: no part of the model"),
                    (Branches::Lock, Some(l)) => format!("{what}: locked at 0 and merged into '{l}' as a rigid payload"),
                });
                if self.branches == Branches::Drop {
                    continue;
                }
            }
            self.subtree_inertia(&j.child.link, &pose.compose(&joint_origin(j)?), None, acc)?;
        }
        Ok(())
    }

    fn moving_names(&self, j: &urdf_rs::Joint, out: &mut Vec<String>) {
        if j.joint_type != JointType::Fixed {
            out.push(j.name.clone());
        }
        for c in self.kids(&j.child.link) {
            self.moving_names(c, out);
        }
    }

    /// Inertia of `link` and its whole subtree (joints at 0), in the frame
    /// `pose` (pose of `link` in the target frame). `skip` is a child not to
    /// include (the next link of the chain).
    pub fn subtree_inertia(&self, link: &str, pose: &Iso, skip: Option<&str>, acc: &mut Inertia) -> Result<(), ModelError> {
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

pub(super) fn joint_origin(j: &urdf_rs::Joint) -> Result<Iso, ModelError> {
    let o = &j.origin;
    if o.xyz.iter().chain(o.rpy.iter()).any(|v| !v.is_finite()) {
        return Err(ModelError::JointValue { joint: j.name.clone(), field: "origin", value: format!("xyz {:?} rpy {:?}", *o.xyz, *o.rpy), allowed: "must be finite" });
    }
    Ok(pose_iso(o))
}
