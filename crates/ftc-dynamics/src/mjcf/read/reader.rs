//! The walk down an MJCF body tree: compiler settings, the bodies under each
//! body (through `<frame>`s and default classes), welded subtrees merged into
//! the link they ride on, and the one chain of moving bodies. What a single
//! body holds (`<inertial>`, `<joint>`) is read in `body.rs`.

use nalgebra::Vector3;

use super::defaults::Defaults;
use super::orient::{orientation, vec3, Units};
use super::tree::El;
use crate::error::ModelError;
use crate::inertia_check::InertiaChecks;
use crate::model::{welded_to, RawJoint, DEFAULT_GRAVITY};
use crate::spatial::{Inertia, Iso};

#[derive(Clone, Copy, PartialEq)]
pub(super) enum FromGeom {
    Auto,
    Always,
    Never,
}

/// What the walk has read so far: settings, notes, the moving joints and
/// the inertia welded to the world.
pub(super) struct Reader {
    pub(super) defaults: Defaults,
    pub(super) units: Units,
    pub(super) autolimits: bool,
    pub(super) from_geom: FromGeom,
    pub(super) checks: InertiaChecks,
    pub(super) notes: Vec<String>,
    pub(super) raw: Vec<RawJoint>,
    pub(super) world: Inertia,
    /// End-effector frame in the last moving body's child frame.
    pub(super) ee: Iso,
}

/// A child body with its pose in the parent body frame and inherited class
/// (`<frame>` wrappers flattened).
pub(super) type Kid<'a> = (&'a El, Iso, String);

pub(super) fn has_joint(body: &El) -> bool {
    body.children.iter().any(|c| matches!(c.tag.as_str(), "joint" | "freejoint") || ((c.tag == "body" || c.tag == "frame") && has_joint(c)))
}

pub(super) fn has_geom(el: &El) -> bool {
    el.children.iter().any(|c| c.tag == "geom" || (c.tag == "frame" && has_geom(c)))
}

pub(super) fn pose(el: &El, units: &Units) -> Result<Iso, ModelError> {
    Ok(Iso::new(orientation(el, units, |k| el.attr(k))?, vec3(el, "pos", el.attr("pos"))?))
}

impl Reader {
    pub fn new(root: &El, checks: InertiaChecks) -> Result<(Self, Vector3<f64>), ModelError> {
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

    pub(super) fn target(&mut self) -> &mut Inertia {
        welded_to(&mut self.raw, &mut self.world)
    }

    pub(super) fn class<'a>(&self, el: &'a El, inherited: &'a str) -> Result<&'a str, ModelError> {
        let c = el.attr("class").unwrap_or(inherited);
        self.defaults.check(el, c)?;
        Ok(c)
    }

    /// The bodies under `el` (through `<frame>`s), poses in `el`'s frame.
    pub fn kids<'a>(&self, el: &'a El, class: &str, x: Iso, out: &mut Vec<Kid<'a>>) -> Result<(), ModelError> {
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

    /// Adds `body`'s own inertia (at pose `x` in the current link's frame) to
    /// the current link; returns the bodies under it.
    fn take_in<'a>(&mut self, body: &'a El, name: &str, x: &Iso, class: &str) -> Result<Vec<Kid<'a>>, ModelError> {
        let i = self.inertial(body, name)?.to_parent(x);
        *self.target() = self.target().add(&i);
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
