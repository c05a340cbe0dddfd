//! What the walk down an MJCF body tree reads first and keeps: compiler
//! settings, mesh assets, default classes, and the bodies under each body
//! (through `<frame>`s). The walk itself is in `chain.rs`; what a single
//! body holds (`<inertial>`, `<joint>`, geoms) in `body.rs` and `geom.rs`.

use std::collections::HashMap;

use nalgebra::Vector3;

use super::defaults::Defaults;
use super::orient::{numbers, orientation, vec3, Units};
use super::tree::El;
use crate::branches::Branches;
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
    /// `<compiler inertiagrouprange>`: geoms of other groups carry no mass.
    pub(super) group_range: [f64; 2],
    /// Mesh asset name -> its file, for the refusal of mesh inertias.
    pub(super) meshes: HashMap<String, String>,
    /// The bodies from the world to the tip (identity, not names: names may repeat), if a tip was given.
    pub(super) path: Option<Vec<*const El>>,
    pub(super) branches: Branches,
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
    pub fn new(root: &El, checks: InertiaChecks, branches: Branches) -> Result<(Self, Vector3<f64>), ModelError> {
        let mut r = Reader { defaults: Defaults::of(root)?, units: Units::default(), autolimits: true, from_geom: FromGeom::Auto, checks, group_range: [0.0, 5.0], meshes: HashMap::new(), path: None, branches, notes: vec![], raw: vec![], world: Inertia::ZERO, ee: Iso::IDENTITY };
        let mut meshdir = String::new();
        for c in root.kids("compiler") {
            for (k, v) in &c.attrs {
                match (k.as_str(), v.as_str()) {
                    ("inertiagrouprange", g) => {
                        let x = numbers(c, k, g, 2)?;
                        r.group_range = [x[0], x[1]];
                    }
                    ("meshdir" | "assetdir", d) => meshdir = format!("{}/", d.trim_end_matches('/')),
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
        for m in root.kids("asset").flat_map(|a| a.kids("mesh")) {
            if let Some(f) = m.attr("file") {
                // MuJoCo names an unnamed mesh after its file, without folder and extension.
                let stem = std::path::Path::new(f).file_stem().map_or_else(|| f.to_string(), |s| s.to_string_lossy().into_owned());
                r.meshes.insert(m.attr("name").map_or(stem, str::to_string), format!("{meshdir}{f}"));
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

    /// The class `el`'s children take: its `childclass`, else `inherited`.
    pub(super) fn child_class(&self, el: &El, inherited: &str) -> Result<String, ModelError> {
        match el.attr("childclass") {
            Some(cc) => {
                self.defaults.check(el, cc)?;
                Ok(cc.to_string())
            }
            None => Ok(inherited.to_string()),
        }
    }

    /// The bodies under `el` (through `<frame>`s), poses in `el`'s frame.
    pub fn kids<'a>(&self, el: &'a El, class: &str, x: Iso, out: &mut Vec<Kid<'a>>) -> Result<(), ModelError> {
        for c in &el.children {
            match c.tag.as_str() {
                "body" | "frame" => {
                    let cc = self.child_class(c, class)?;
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
}
