//! MJCF (MuJoCo XML) import of serial arms: [`Model::load_mjcf_file`]. A
//! file must mean the same arm here as in MuJoCo, so it is read as MuJoCo's
//! compiler resolves it (inertia from primitive geoms included), and what
//! would need more of MuJoCo's computations (mesh inertias, rewritten
//! inertias) is refused rather than guessed.
//!
//! What is read, and how, is on [`Model::load_mjcf_file`].

mod body;
mod chain;
mod defaults;
mod geom;
mod orient;
mod reader;
mod tree;

use std::path::Path;

use crate::branches::Branches;
use crate::error::ModelError;
use crate::inertia_check::InertiaChecks;
use crate::loaded_model::LoadedModel;
use crate::model::Model;
use crate::spatial::Iso;
use reader::{has_joint, Kid, Reader};
use tree::El;

/// How [`Model::load_mjcf_file_with`] reads a file: where the chain ends,
/// what becomes of the branches, how inertias are checked.
#[derive(Clone, Debug, Default)]
pub struct MjcfReadOptions {
    /// The body ending the chain (default: follow the only branch with joints).
    pub tip: Option<String>,
    /// Branches with joints beyond the tip or off the chain: locked (default) or dropped.
    pub branches: Branches,
    /// Which masses and inertias load ([`InertiaChecks`]).
    pub checks: InertiaChecks,
}

fn build(root: &El, opts: &MjcfReadOptions) -> Result<LoadedModel, ModelError> {
    let (mut r, gravity) = Reader::new(root, opts.checks, opts.branches)?;
    let worlds: Vec<&El> = root.kids("worldbody").collect();
    if worlds.is_empty() {
        return Err(root.err("has no <worldbody>"));
    }
    if let Some(tip) = &opts.tip {
        let mut path = vec![];
        if !worlds.iter().any(|w| chain::find(w, tip, &mut path)) {
            let mut names = vec![];
            for w in &worlds {
                body_names(w, &mut names);
            }
            return Err(worlds[0].err(format!("tip \"{tip}\" is not the name of a body; bodies: {}", names.join(", "))));
        }
        r.path = Some(path.iter().map(|b| *b as *const El).collect());
    }
    let mut kids = vec![];
    for w in &worlds {
        r.kids(w, "main", Iso::IDENTITY, &mut kids)?;
    }
    if let Some(first) = r.path.as_ref().map(|p| p[0]) {
        let (on, off): (Vec<Kid>, Vec<Kid>) = kids.into_iter().partition(|(k, _, _)| std::ptr::eq(*k, first));
        for (k, p, c) in off {
            if has_joint(k) {
                r.branch(k, p, &c)?;
            } else {
                r.weld(k, p, &c)?;
            }
        }
        let Some((k, p, c)) = on.first() else {
            return Err(worlds[0].err(format!("tip \"{}\" is not under <worldbody>", opts.tip.as_deref().unwrap_or(""))));
        };
        r.visit(k, *p, c)?;
        if r.raw.is_empty() {
            return Err(worlds[0].err(format!("tip \"{}\": no hinge or slide joint between the world and this body", opts.tip.as_deref().unwrap_or(""))));
        }
    } else {
        let (moving, welded): (Vec<Kid>, Vec<Kid>) = kids.into_iter().partition(|(k, _, _)| has_joint(k));
        for (k, p, c) in welded {
            r.weld(k, p, &c)?;
        }
        match moving.as_slice() {
            [(k, p, c)] => r.visit(k, *p, c)?,
            [] => return Err(root.err("has no body with a hinge or slide joint")),
            many => {
                let candidate = worlds.iter().map(|w| chain::deepest(w)).max_by_key(|d| d.0).and_then(|d| d.1).and_then(|b| b.attr("name")).unwrap_or("BODY");
                return Err(worlds[0].err(format!("has {} bodies with joints ({}); one serial arm loads: {}", many.len(), many.iter().map(|(k, _, _)| k.label()).collect::<Vec<_>>().join(", "), chain::pass_tip(candidate, "the last body of the longest chain"))));
            }
        }
    }
    for c in &root.children {
        let why = match c.tag.as_str() {
            "actuator" => "actuators are not part of the arm's M and C qd + G",
            "equality" | "tendon" if r.path.is_some() => "constraints and tendons coupling joints are not modelled: the chain's joints move independently here, and the joints of locked or dropped branches do not move at all",
            "equality" | "tendon" => "constraints and tendons coupling joints are not modelled: the joints move independently here",
            "contact" | "sensor" | "keyframe" | "asset" | "visual" | "statistic" | "extension" | "custom" | "deformable" => "plays no part in the rigid-body dynamics",
            _ => continue,
        };
        r.notes.push(format!("MJCF: {} ignored: {why}", c.label()));
    }
    let name = root.attr("model").unwrap_or("mjcf").to_string();
    let ee = r.ee;
    Ok(LoadedModel { model: Model::assemble(name, r.raw, ee, gravity), notes: r.notes })
}

fn body_names(el: &El, out: &mut Vec<String>) {
    for c in &el.children {
        if c.tag == "body" {
            out.extend(c.attr("name").map(str::to_string));
        }
        if c.tag == "body" || c.tag == "frame" {
            body_names(c, out);
        }
    }
}

impl Model {
    /// Model from an MJCF file (includes resolved relative to its folder),
    /// with notes on what loaded leniently or was ignored.
    ///
    /// As MuJoCo resolves it: `<include file>` spliced in first, `<default>`
    /// classes (nested, `class` / `childclass`), `<compiler angle eulerseq
    /// autolimits inertiafromgeom>` (angles are **degrees** unless
    /// `angle="radian"`), `<option gravity>`. Bodies give `pos` and an
    /// orientation (`quat`, `euler`, `axisangle`, `xyaxes`, `zaxis`); `<frame>`
    /// wrappers compose into their children. Each moving body has one `hinge`
    /// or `slide` joint (`pos`, `axis`, `range`, `ref`, `armature`, `damping`,
    /// `frictionloss`); bodies without a joint are welded to their parent and
    /// merged into it like URDF fixed joints. Bodies fixed to the world (no
    /// joint between them and the world) never move, so their inertia is not
    /// read at all (a note says so): a base with mesh geoms loads. Without a
    /// tip the chain must not branch: at most one child subtree may hold
    /// joints, and a tree that branches is refused naming the body to pass as
    /// the tip. The end effector is the last moving body's frame, moved down an
    /// unbranched tail of welded bodies, and to its site named `ee` if it has one.
    ///
    /// With a tip body ([`MjcfReadOptions::tip`]) the chain is the path from
    /// the world to it, ending at the tip's frame (or its site `ee`); the
    /// subtrees holding joints off that path or beyond the tip (a gripper's
    /// fingers) are locked at MuJoCo's `qpos0` (each joint at its `ref`, 0
    /// unless given: the bodies where the file puts them) and merged into the
    /// moving body that carries them, or dropped ([`crate::Branches`]), each
    /// with a note.
    ///
    /// Inertia comes from `<inertial>` (`pos`, orientation, `mass`,
    /// `diaginertia` or `fullinertia`), checked like URDF links
    /// ([`crate::InertiaChecks`]), or, as MuJoCo's `inertiafromgeom` says
    /// (`auto`, the default: when a body has no `<inertial>`; `true`: always;
    /// `false`: never), from the body's geoms: solid spheres, capsules,
    /// cylinders, boxes and ellipsoids of their `mass` or `density` (default
    /// 1000), placed by `pos` and orientation or `fromto`, classes applied, in
    /// `inertiagrouprange`, computed with MuJoCo's formulas. A body whose
    /// inertia would come from a mesh is refused naming the mesh and its file
    /// (give it an `<inertial>`), as are `shellinertia` and planes or height
    /// fields. A body without either is massless. Compiler settings that
    /// rewrite inertias (`settotalmass`, `balanceinertia`, `boundmass`,
    /// `boundinertia`) are refused rather than imitated.
    ///
    /// Top-level `<actuator>`, `<equality>`, `<tendon>`, `<sensor>`, ... are
    /// ignored with a note (tendons and equality constraints would couple joints,
    /// which a serial-chain model does not). `damping` and `frictionloss` are
    /// kept on the joints ([`crate::JointInfo`]); the rigid-body algorithms do
    /// not use them. MuJoCo's `qpos` is the model's `q` (a joint's `ref` becomes
    /// the offset `-ref`).
    pub fn load_mjcf_file(path: &Path, checks: InertiaChecks) -> Result<LoadedModel, ModelError> {
        Self::load_mjcf_file_with(path, &MjcfReadOptions { checks, ..Default::default() })
    }

    /// [`Model::load_mjcf_file`] with a tip body and the branches' fate.
    pub fn load_mjcf_file_with(path: &Path, opts: &MjcfReadOptions) -> Result<LoadedModel, ModelError> {
        build(&tree::read_file(path)?, opts)
    }

    /// Model from MJCF text (no `<include>`); `label` names it in messages.
    pub fn load_mjcf_str(text: &str, label: &str, checks: InertiaChecks) -> Result<LoadedModel, ModelError> {
        Self::load_mjcf_str_with(text, label, &MjcfReadOptions { checks, ..Default::default() })
    }

    /// [`Model::load_mjcf_str`] with a tip body and the branches' fate.
    pub fn load_mjcf_str_with(text: &str, label: &str, opts: &MjcfReadOptions) -> Result<LoadedModel, ModelError> {
        build(&tree::read_str(text, label)?, opts)
    }
}
