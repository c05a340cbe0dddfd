//! The walk down an MJCF body tree: welded subtrees merged into the link
//! they ride on, bodies fixed to the world left out, the one chain of moving
//! bodies followed (to the tip body, if one is given), and the branches off
//! that chain locked as a payload or dropped.

use super::reader::{has_joint, pose, Kid, Reader};
use super::tree::El;
use crate::branches::Branches;
use crate::error::ModelError;
use crate::spatial::Iso;

/// The bodies directly under `el`, through `<frame>`s.
fn bodies<'a>(el: &'a El, out: &mut Vec<&'a El>) {
    for c in &el.children {
        match c.tag.as_str() {
            "body" => out.push(c),
            "frame" => bodies(c, out),
            _ => {}
        }
    }
}

/// The bodies from `el` down to the body named `tip` (last), if there is one.
pub(super) fn find<'a>(el: &'a El, tip: &str, path: &mut Vec<&'a El>) -> bool {
    let mut kids = vec![];
    bodies(el, &mut kids);
    for k in kids {
        path.push(k);
        if k.attr("name") == Some(tip) || find(k, tip, path) {
            return true;
        }
        path.pop();
    }
    false
}

/// The last body of the longest chain under `el` (length counted in joints),
/// with that length: the tip a user most likely means.
pub(super) fn deepest(el: &El) -> (usize, Option<&El>) {
    let mut kids = vec![];
    bodies(el, &mut kids);
    let mut best = (0, None);
    for k in kids {
        let (d, b) = deepest(k);
        let d = d + k.kids("joint").count();
        if best.1.is_none() || d > best.0 {
            best = (d, b.or(Some(k)));
        }
    }
    best
}

fn joint_names(el: &El, out: &mut Vec<String>) {
    for c in &el.children {
        match c.tag.as_str() {
            "joint" => out.push(c.attr("name").unwrap_or("(unnamed)").to_string()),
            "body" | "frame" => joint_names(c, out),
            _ => {}
        }
    }
}

/// How a refusal of a branching tree tells the user to pick a tip.
pub(super) fn pass_tip(candidate: &str, why: &str) -> String {
    format!("pass a tip body to end the chain (--tip {candidate}, {why}; robot.tip_link in a scenario): the branches beyond it and off the chain are then locked as a rigid payload, or left out with --branches drop")
}

impl Reader {
    fn on_path(&self, b: &El) -> bool {
        self.path.as_ref().is_some_and(|p| p.contains(&(b as *const El)))
    }

    fn is_tip(&self, b: &El) -> bool {
        self.path.as_ref().and_then(|p| p.last()).is_some_and(|t| std::ptr::eq(*t, b))
    }

    /// Adds `body`'s own inertia (at pose `x` in the current link's frame) to
    /// the current link; returns the bodies under it.
    fn take_in<'a>(&mut self, body: &'a El, name: &str, x: &Iso, class: &str) -> Result<Vec<Kid<'a>>, ModelError> {
        if self.raw.is_empty() {
            // Nothing fixed to the world moves, so its inertia enters neither M nor C qd + G:
            // not reading it spares the user a refusal (meshes, missing <inertial>) that changes nothing.
            self.notes.push(format!("MJCF body '{name}': fixed to the world (no joint between it and the world): its inertia never enters M or C qd + G, so it is not read"));
        } else {
            let i = self.inertial(body, name, class)?.to_parent(x);
            *self.target() = self.target().add(&i);
        }
        let mut kids = vec![];
        self.kids(body, class, Iso::IDENTITY, &mut kids)?;
        Ok(kids)
    }

    /// Everything in the subtree of a welded body, added to the current link.
    pub fn weld(&mut self, body: &El, x: Iso, class: &str) -> Result<(), ModelError> {
        let name = body.attr("name").unwrap_or("(unnamed)").to_string();
        for (k, p, c) in self.take_in(body, &name, &x, class)? {
            self.weld(k, x.compose(&p), &c)?;
        }
        Ok(())
    }

    /// A subtree holding joints that is off the chain or beyond the tip:
    /// locked where the file puts it (MuJoCo's qpos0) and welded on, or left
    /// out, as `branches` says.
    pub fn branch(&mut self, body: &El, x: Iso, class: &str) -> Result<(), ModelError> {
        let name = body.attr("name").unwrap_or("(unnamed)");
        let mut joints = vec![];
        joint_names(body, &mut joints);
        let what = format!("MJCF body '{name}' and the bodies below it (joint{} {})", if joints.len() == 1 { "" } else { "s" }, joints.join(", "));
        let onto = self.raw.last().map(|r| r.info.link.clone());
        match (self.branches, onto) {
            (Branches::Drop, _) => self.notes.push(format!("{what}: dropped (--branches drop): no part of the model, their mass left out")),
            (Branches::Lock, None) => self.notes.push(format!("{what}: off the chain to the tip and fixed to the world: no part of the model")),
            (Branches::Lock, Some(link)) => {
                self.weld(body, x, class)?;
                self.notes.push(format!("{what}: locked at qpos0 (each joint at its ref, 0 unless given: the bodies where the file puts them) and merged into '{link}' as a rigid payload"));
            }
        }
        Ok(())
    }

    /// A body of the chain at pose `x` in the current link's frame.
    pub fn visit(&mut self, body: &El, x: Iso, class: &str) -> Result<(), ModelError> {
        let name = body.attr("name").map_or_else(|| format!("body{}", self.raw.len() + 1), str::to_string);
        if let Some(f) = body.kids("freejoint").next() {
            return Err(f.err("a free joint makes a floating base; only fixed-base serial arms load"));
        }
        let joints: Vec<&El> = body.kids("joint").collect();
        let x = match joints.as_slice() {
            [] => x,
            [j] => self.joint(j, class, x, &name)?,
            many => return Err(body.err(format!("has {} joints; a serial arm has one per body (split the body)", many.len()))),
        };
        let kids = self.take_in(body, &name, &x, class)?;
        if self.path.is_some() {
            return self.visit_to_tip(body, x, kids);
        }
        let (moving, welded): (Vec<Kid>, Vec<Kid>) = kids.into_iter().partition(|(k, _, _)| has_joint(k));
        let tail = if moving.is_empty() && welded.len() == 1 { Some(welded[0].1) } else { None };
        for (k, p, c) in welded {
            self.weld(k, x.compose(&p), &c)?;
        }
        match moving.as_slice() {
            [] => {
                // End effector: this body's frame, down an unbranched welded tail.
                let mut ee = x;
                let (mut cur, mut next) = (body, tail);
                while let Some(p) = next {
                    ee = ee.compose(&p);
                    let mut k = vec![];
                    self.kids(cur, class, Iso::IDENTITY, &mut k)?;
                    cur = k[0].0;
                    let mut k2 = vec![];
                    self.kids(cur, class, Iso::IDENTITY, &mut k2)?;
                    next = if k2.len() == 1 { Some(k2[0].1) } else { None };
                }
                self.end_effector(cur, ee)
            }
            [(k, p, c)] => self.visit(k, x.compose(p), c),
            many => Err(body.err(format!(
                "has {} child bodies with joints ({}); only serial chains load: {}",
                many.len(),
                many.iter().map(|(k, _, _)| k.label()).collect::<Vec<_>>().join(", "),
                pass_tip(&name, "the body where the chain branches")
            ))),
        }
    }

    /// The rest of the chain down to the tip: the child on the path goes on,
    /// the others are welded (no joints) or branches.
    fn visit_to_tip(&mut self, body: &El, x: Iso, kids: Vec<Kid>) -> Result<(), ModelError> {
        let tip = self.is_tip(body);
        let mut next = None;
        for (k, p, c) in kids {
            if !tip && self.on_path(k) {
                next = Some((k, x.compose(&p), c));
            } else if has_joint(k) {
                self.branch(k, x.compose(&p), &c)?;
            } else {
                self.weld(k, x.compose(&p), &c)?;
            }
        }
        match next {
            Some((k, p, c)) => self.visit(k, p, &c),
            None => self.end_effector(body, x),
        }
    }

    /// The end effector at frame `ee` of body `last`, or at its site named `ee`
    /// (as `to_mjcf` writes it) if it has one.
    fn end_effector(&mut self, last: &El, ee: Iso) -> Result<(), ModelError> {
        self.ee = match last.kids("site").find(|s| s.attr("name") == Some("ee")) {
            Some(site) => ee.compose(&pose(site, &self.units)?),
            None => ee,
        };
        Ok(())
    }
}
