//! MJCF (MuJoCo XML) import of serial arms: [`Model::load_mjcf_file`]. A
//! file must mean the same arm here as in MuJoCo, so it is read as MuJoCo's
//! compiler resolves it, and what would need MuJoCo's own computations
//! (inertia from geoms, rewritten inertias) is refused rather than guessed.
//!
//! What is read, and how, is on [`Model::load_mjcf_file`].

mod body;
mod defaults;
mod orient;
mod reader;
mod tree;

use std::path::Path;

use crate::error::ModelError;
use crate::inertia_check::InertiaChecks;
use crate::loaded_model::LoadedModel;
use crate::model::Model;
use crate::spatial::Iso;
use reader::{has_joint, Kid, Reader};
use tree::El;

fn build(root: &El, checks: InertiaChecks) -> Result<LoadedModel, ModelError> {
    let (mut r, gravity) = Reader::new(root, checks)?;
    let worlds: Vec<&El> = root.kids("worldbody").collect();
    if worlds.is_empty() {
        return Err(root.err("has no <worldbody>"));
    }
    let mut kids = vec![];
    for w in &worlds {
        r.kids(w, "main", Iso::IDENTITY, &mut kids)?;
    }
    let (moving, welded): (Vec<Kid>, Vec<Kid>) = kids.into_iter().partition(|(k, _, _)| has_joint(k));
    for (k, p, c) in welded {
        r.weld(k, p, &c)?;
    }
    match moving.as_slice() {
        [(k, p, c)] => r.visit(k, *p, c)?,
        [] => return Err(root.err("has no body with a hinge or slide joint")),
        many => return Err(worlds[0].err(format!("has {} bodies with joints ({}); one serial arm loads", many.len(), many.iter().map(|(k, _, _)| k.label()).collect::<Vec<_>>().join(", ")))),
    }
    for c in &root.children {
        let why = match c.tag.as_str() {
            "actuator" => "actuators are not part of the arm's M and C qd + G",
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
    /// merged into it like URDF fixed joints, and welded to the world they drop
    /// out. The chain must not branch: at most one child subtree may hold
    /// joints. The end effector is the last moving body's frame, moved down an
    /// unbranched tail of welded bodies, and to its site named `ee` if it has one.
    ///
    /// Inertia comes only from `<inertial>` (`pos`, orientation, `mass`,
    /// `diaginertia` or `fullinertia`), checked like URDF links
    /// ([`crate::InertiaChecks`]). A body without `<inertial>` is massless if
    /// it has no geoms; **with geoms it is refused**, naming the body: MuJoCo
    /// would compute its inertia from the geoms' shapes and densities, which
    /// this loader does not (with `inertiafromgeom="true"` every body with geoms
    /// is refused; with `"false"` geoms never count, as in MuJoCo). Compiler
    /// settings that rewrite inertias (`settotalmass`, `balanceinertia`,
    /// `boundmass`, `boundinertia`) are refused rather than imitated.
    ///
    /// Top-level `<actuator>`, `<equality>`, `<tendon>`, `<sensor>`, ... are
    /// ignored with a note (tendons and equality constraints would couple joints,
    /// which a serial-chain model does not). `damping` and `frictionloss` are
    /// kept on the joints ([`crate::JointInfo`]); the rigid-body algorithms do
    /// not use them. MuJoCo's `qpos` is the model's `q` (a joint's `ref` becomes
    /// the offset `-ref`).
    pub fn load_mjcf_file(path: &Path, checks: InertiaChecks) -> Result<LoadedModel, ModelError> {
        build(&tree::read_file(path)?, checks)
    }

    /// Model from MJCF text (no `<include>`); `label` names it in messages.
    pub fn load_mjcf_str(text: &str, label: &str, checks: InertiaChecks) -> Result<LoadedModel, ModelError> {
        build(&tree::read_str(text, label)?, checks)
    }
}
