//! MJCF (MuJoCo XML) import of serial arms: [`Model::load_mjcf_file`].
//!
//! Read as MuJoCo resolves it: `<include file>` spliced in first, `<default>`
//! classes (nested, `class` / `childclass`), `<compiler angle eulerseq
//! autolimits inertiafromgeom>` (angles are **degrees** unless
//! `angle="radian"`), `<option gravity>`. Bodies give `pos` and an
//! orientation (`quat`, `euler`, `axisangle`, `xyaxes`, `zaxis`); `<frame>`
//! wrappers compose into their children. Each moving body has one `hinge`
//! or `slide` joint (`pos`, `axis`, `range`, `ref`, `armature`, `damping`,
//! `frictionloss`); bodies without a joint are welded to their parent and
//! merged into it like URDF fixed joints, and welded to the world they drop
//! out. The chain must not branch: at most one child subtree may hold
//! joints. The end effector is the last moving body's frame, moved down an
//! unbranched tail of welded bodies, and to its site named `ee` if it has one.
//!
//! Inertia comes only from `<inertial>` (`pos`, orientation, `mass`,
//! `diaginertia` or `fullinertia`), checked like URDF links
//! ([`crate::InertiaChecks`]). A body without `<inertial>` is massless if
//! it has no geoms; **with geoms it is refused**, naming the body: MuJoCo
//! would compute its inertia from the geoms' shapes and densities, which
//! this loader does not (with `inertiafromgeom="true"` every body with geoms
//! is refused; with `"false"` geoms never count, as in MuJoCo). Compiler
//! settings that rewrite inertias (`settotalmass`, `balanceinertia`,
//! `boundmass`, `boundinertia`) are refused rather than imitated.
//!
//! Top-level `<actuator>`, `<equality>`, `<tendon>`, `<sensor>`, ... are
//! ignored with a note (tendons and equality constraints would couple joints,
//! which a serial-chain model does not). `damping` and `frictionloss` are
//! kept on the joints ([`crate::JointInfo`]); the rigid-body algorithms do
//! not use them. MuJoCo's `qpos` is the model's `q` (a joint's `ref` becomes
//! the offset `-ref`).

mod defaults;
mod orient;
mod tree;

use std::path::Path;

use nalgebra::{Matrix3, Vector3};

use crate::error::ModelError;
use crate::inertia_check::{check, InertiaChecks, Refusal};
use crate::loaded_model::LoadedModel;
use crate::model::{JointInfo, JointKind, Model, RawJoint, DEFAULT_GRAVITY};
use crate::spatial::{Inertia, Iso};
use defaults::Defaults;
use orient::{numbers, orientation, vec3, Units};
use tree::El;

#[derive(Clone, Copy, PartialEq)]
enum FromGeom {
    Auto,
    Always,
    Never,
}

struct Reader {
    defaults: Defaults,
    units: Units,
    autolimits: bool,
    from_geom: FromGeom,
    checks: InertiaChecks,
    notes: Vec<String>,
    raw: Vec<RawJoint>,
    world: Inertia,
    /// End-effector frame in the last moving body's child frame.
    ee: Iso,
}

/// A child body with its pose in the parent body frame and inherited class
/// (`<frame>` wrappers flattened).
type Kid<'a> = (&'a El, Iso, String);

fn num(el: &El, key: &str, v: Option<&str>, default: f64) -> Result<f64, ModelError> {
    v.map_or(Ok(default), |v| numbers(el, key, v, 1).map(|x| x[0]))
}

fn has_joint(body: &El) -> bool {
    body.children.iter().any(|c| matches!(c.tag.as_str(), "joint" | "freejoint") || ((c.tag == "body" || c.tag == "frame") && has_joint(c)))
}

fn has_geom(el: &El) -> bool {
    el.children.iter().any(|c| c.tag == "geom" || (c.tag == "frame" && has_geom(c)))
}

fn pose(el: &El, units: &Units) -> Result<Iso, ModelError> {
    Ok(Iso::new(orientation(el, units, |k| el.attr(k))?, vec3(el, "pos", el.attr("pos"))?))
}

impl Reader {
    fn new(root: &El, checks: InertiaChecks) -> Result<(Self, Vector3<f64>), ModelError> {
        let mut r = Reader { defaults: Defaults::of(root)?, units: Units::default(), autolimits: true, from_geom: FromGeom::Auto, checks, notes: vec![], raw: vec![], world: Inertia::ZERO, ee: Iso::IDENTITY };
        for c in root.kids("compiler") {
            for (k, v) in &c.attrs {
                match (k.as_str(), v.as_str()) {
                    ("angle", "degree") => r.units.degree = true,
                    ("angle", "radian") => r.units.degree = false,
                    ("eulerseq", s) => r.units.set_eulerseq(c, s)?,
                    ("autolimits", b) => r.autolimits = b == "true",
                    ("inertiafromgeom", "auto") => r.from_geom = FromGeom::Auto,
                    ("inertiafromgeom", "true") => r.from_geom = FromGeom::Always,
                    ("inertiafromgeom", "false") => r.from_geom = FromGeom::Never,
                    ("balanceinertia", "false") | ("coordinate", "local") => {}
                    ("angle" | "inertiafromgeom" | "coordinate", _) => return Err(c.err(format!("{k}=\"{v}\" is not a value MuJoCo takes here (angle: degree|radian; inertiafromgeom: auto|true|false; coordinate: local)"))),
                    ("settotalmass" | "balanceinertia" | "boundmass" | "boundinertia", _) if v.trim() != "0" && v.trim() != "-1" => {
                        return Err(c.err(format!("{k}=\"{v}\" makes MuJoCo rewrite the inertias; ftc does not imitate that: remove it and give the intended <inertial> values")))
                    }
                    _ => {}
                }
            }
        }
        let mut gravity = Vector3::from(DEFAULT_GRAVITY);
        for o in root.kids("option") {
            if let Some(g) = o.attr("gravity") {
                gravity = vec3(o, "gravity", Some(g))?;
            }
        }
        Ok((r, gravity))
    }

    fn target(&mut self) -> &mut Inertia {
        match self.raw.last_mut() {
            Some(r) => &mut r.inertia,
            None => &mut self.world,
        }
    }

    fn class<'a>(&self, el: &'a El, inherited: &'a str) -> Result<&'a str, ModelError> {
        let c = el.attr("class").unwrap_or(inherited);
        self.defaults.check(el, c)?;
        Ok(c)
    }

    /// The bodies under `el` (through `<frame>`s), poses in `el`'s frame.
    fn kids<'a>(&self, el: &'a El, class: &str, x: Iso, out: &mut Vec<Kid<'a>>) -> Result<(), ModelError> {
        for c in &el.children {
            match c.tag.as_str() {
                "body" | "frame" => {
                    let cc = match c.attr("childclass") {
                        Some(cc) => {
                            self.defaults.check(c, cc)?;
                            cc.to_string()
                        }
                        None => class.to_string(),
                    };
                    let p = x.compose(&pose(c, &self.units)?);
                    if c.tag == "body" {
                        out.push((c, p, cc));
                    } else {
                        self.kids(c, &cc, p, out)?;
                    }
                }
                "replicate" | "attach" => return Err(c.err("is not supported; expand it into plain bodies")),
                _ => {}
            }
        }
        Ok(())
    }

    /// The body's inertia in its own frame (see the module docs).
    fn inertial(&mut self, body: &El, name: &str) -> Result<Inertia, ModelError> {
        let mut it = body.kids("inertial");
        let (inl, more) = (it.next(), it.next());
        if more.is_some() {
            return Err(body.err("has two <inertial> elements; MuJoCo takes one"));
        }
        let geoms = has_geom(body);
        if geoms && (self.from_geom == FromGeom::Always || (self.from_geom == FromGeom::Auto && inl.is_none())) {
            let why = if inl.is_some() { "inertiafromgeom=\"true\" makes MuJoCo replace its <inertial> by the inertia of its geoms" } else { "it has geoms and no <inertial>, so MuJoCo would compute its inertia from the geoms" };
            return Err(body.err(format!("{why}; ftc does not compute geom inertias: give the body an <inertial> (or inertiafromgeom=\"false\" if the geoms are massless)")));
        }
        let Some(inl) = inl else {
            self.notes.push(format!("MJCF body '{name}': no <inertial>{}: massless (a frame only)", if geoms { " (geoms ignored: inertiafromgeom=\"false\")" } else { " and no geoms" }));
            return Ok(Inertia::ZERO);
        };
        let m = num(inl, "mass", inl.attr("mass"), f64::NAN).map_err(|_| inl.err(format!("mass=\"{}\": a mass must be a finite number >= 0 kg", inl.attr("mass").unwrap_or("(missing)"))))?;
        let (key, value, local) = match (inl.attr("diaginertia"), inl.attr("fullinertia")) {
            (Some(d), None) => {
                let x = numbers(inl, "diaginertia", d, 3)?;
                ("diaginertia", d, Matrix3::from_diagonal(&Vector3::new(x[0], x[1], x[2])))
            }
            (None, Some(f)) => {
                if ["quat", "axisangle", "euler", "xyaxes", "zaxis"].iter().any(|k| inl.attr(k).is_some()) {
                    return Err(inl.err("fullinertia is given in the body frame; MuJoCo takes no orientation with it"));
                }
                let x = numbers(inl, "fullinertia", f, 6)?;
                ("fullinertia", f, Matrix3::new(x[0], x[3], x[4], x[3], x[1], x[5], x[4], x[5], x[2]))
            }
            (None, None) => return Err(inl.err("needs diaginertia or fullinertia")),
            (Some(_), Some(_)) => return Err(inl.err("gives both diaginertia and fullinertia; MuJoCo takes one")),
        };
        match check(m, &local, self.checks) {
            Ok(note) => self.notes.extend(note.map(|n| format!("MJCF body '{name}': {n}"))),
            Err(Refusal::Mass(v)) => return Err(inl.err(format!("body '{name}': mass=\"{v}\": a mass must be finite and >= 0 kg{}", if self.checks == InertiaChecks::Strict { " (--strict: zero only with zero inertia)" } else { "" }))),
            Err(Refusal::Inertia(p)) => return Err(inl.err(format!("body '{name}': {key}=\"{value}\" {p}"))),
        }
        Ok(Inertia::from_com(m, Vector3::zeros(), local).to_parent(&pose(inl, &self.units)?))
    }

    /// Everything in the subtree of a welded body, added to the current link.
    fn weld(&mut self, body: &El, x: Iso, class: &str) -> Result<(), ModelError> {
        let name = body.attr("name").unwrap_or("(unnamed)").to_string();
        let i = self.inertial(body, &name)?.to_parent(&x);
        *self.target() = self.target().add(&i);
        let mut kids = vec![];
        self.kids(body, class, Iso::IDENTITY, &mut kids)?;
        for (k, p, c) in kids {
            self.weld(k, x.compose(&p), &c)?;
        }
        Ok(())
    }

    fn joint(&mut self, j: &El, class: &str, x: Iso, name: &str) -> Result<Iso, ModelError> {
        let class = self.class(j, class)?;
        let d = &self.defaults;
        let get = |k: &str| d.attr(j, class, k);
        let kind = match get("type").unwrap_or("hinge") {
            "hinge" => JointKind::Revolute,
            "slide" => JointKind::Prismatic,
            other => return Err(j.err(format!("type=\"{other}\": only hinge and slide joints make a serial arm"))),
        };
        let angle = |v: f64| if kind == JointKind::Revolute { self.units.angle(v) } else { v };
        let pos = vec3(j, "pos", get("pos"))?;
        let axis = vec3(j, "axis", Some(get("axis").unwrap_or("0 0 1")))?;
        if axis.norm() < 1e-12 {
            return Err(j.err(format!("axis=\"{}\": the axis must be a nonzero vector", get("axis").unwrap_or(""))));
        }
        let reference = angle(num(j, "ref", get("ref"), 0.0)?);
        let range = get("range").map(|v| numbers(j, "range", v, 2)).transpose()?;
        let limited = match get("limited") {
            Some("true") => true,
            Some("false") => false,
            _ => self.autolimits && range.is_some(),
        };
        let qlim = match range {
            Some(r) if limited => {
                if r[0] >= r[1] {
                    return Err(j.err(format!("range=\"{} {}\": need lower < upper", r[0], r[1])));
                }
                Some([angle(r[0]), angle(r[1])])
            }
            _ => None,
        };
        let nonneg = |key: &str| -> Result<f64, ModelError> {
            let v = num(j, key, get(key), 0.0)?;
            if v < 0.0 {
                return Err(j.err(format!("{key}=\"{v}\": must be >= 0")));
            }
            Ok(v)
        };
        let (armature, damping, frictionloss, stiffness) = (nonneg("armature")?, nonneg("damping")?, nonneg("frictionloss")?, nonneg("stiffness")?);
        let jname = j.attr("name").map_or_else(|| format!("{name}_joint"), str::to_string);
        if stiffness != 0.0 {
            self.notes.push(format!("MJCF joint '{jname}': stiffness {stiffness} (a spring) is not modelled; MuJoCo applies it as a passive force"));
        }
        if damping != 0.0 || frictionloss != 0.0 {
            self.notes.push(format!("MJCF joint '{jname}': damping {damping}, frictionloss {frictionloss} kept on the joint; the rigid-body dynamics (M, C qd + G) do not include them"));
        }
        self.raw.push(RawJoint {
            tree: x.compose(&Iso::translation(pos.x, pos.y, pos.z)),
            axis: axis.normalize(),
            kind,
            offset: -reference,
            inertia: Inertia::ZERO,
            armature,
            to_link: Iso::translation(-pos.x, -pos.y, -pos.z),
            info: JointInfo { name: jname, link: name.to_string(), kind, qlim, damping, frictionloss },
        });
        Ok(Iso::translation(-pos.x, -pos.y, -pos.z))
    }

    /// A body of the chain at pose `x` in the current link's frame.
    fn visit(&mut self, body: &El, x: Iso, class: &str) -> Result<(), ModelError> {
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
        let i = self.inertial(body, &name)?.to_parent(&x);
        *self.target() = self.target().add(&i);
        let mut kids = vec![];
        self.kids(body, class, Iso::IDENTITY, &mut kids)?;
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
                // A site named "ee" (as to_mjcf writes) marks the end effector.
                if let Some(site) = cur.kids("site").find(|s| s.attr("name") == Some("ee")) {
                    ee = ee.compose(&pose(site, &self.units)?);
                }
                self.ee = ee;
                Ok(())
            }
            [(k, p, c)] => self.visit(k, x.compose(p), c),
            many => Err(body.err(format!(
                "has {} child bodies with joints ({}); only serial chains load",
                many.len(),
                many.iter().map(|(k, _, _)| k.label()).collect::<Vec<_>>().join(", ")
            ))),
        }
    }
}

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
    /// with notes on what loaded leniently; see the module docs.
    pub fn load_mjcf_file(path: &Path, checks: InertiaChecks) -> Result<LoadedModel, ModelError> {
        build(&tree::read_file(path)?, checks)
    }

    /// Model from MJCF text (no `<include>`); `label` names it in messages.
    pub fn load_mjcf_str(text: &str, label: &str, checks: InertiaChecks) -> Result<LoadedModel, ModelError> {
        build(&tree::read_str(text, label)?, checks)
    }
}
