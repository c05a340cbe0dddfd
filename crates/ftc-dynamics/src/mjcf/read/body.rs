//! What one MJCF body holds for the dynamics: its `<inertial>` (checked
//! like a URDF link, or derived from its geoms in `geom.rs`) and its
//! `<joint>` (defaults applied, angles in the compiler's unit). Split from
//! the tree walk in `chain.rs`, which calls these for each body it meets.

use nalgebra::{Matrix3, Vector3};

use super::orient::{num, numbers, vec3};
use super::reader::{has_geom, pose, FromGeom, Reader};
use super::tree::El;
use crate::error::ModelError;
use crate::inertia_check::{check, InertiaChecks, Refusal};
use crate::model::{JointInfo, JointKind, RawJoint};
use crate::spatial::{Inertia, Iso};

impl Reader {
    /// The body's inertia in its own frame (the rules are on `Model::load_mjcf_file`).
    pub(super) fn inertial(&mut self, body: &El, name: &str, class: &str) -> Result<Inertia, ModelError> {
        let mut it = body.kids("inertial");
        let (inl, more) = (it.next(), it.next());
        if more.is_some() {
            return Err(body.err("has two <inertial> elements; MuJoCo takes one"));
        }
        let geoms = has_geom(body);
        let from_geoms = self.from_geom == FromGeom::Always || (self.from_geom == FromGeom::Auto && inl.is_none());
        if from_geoms && self.has_inertia_geom(body, class)? {
            if inl.is_some() {
                self.notes.push(format!("MJCF body '{name}': <inertial> replaced by the inertia of its geoms (inertiafromgeom=\"true\"), as in MuJoCo"));
            }
            return self.geom_inertia(body, class, name);
        }
        let Some(inl) = inl else {
            let why = match (geoms, self.from_geom) {
                (false, _) => " and no geoms",
                (true, FromGeom::Never) => " (geoms ignored: inertiafromgeom=\"false\")",
                (true, _) => " and no geoms in inertiagrouprange",
            };
            self.notes.push(format!("MJCF body '{name}': no <inertial>{why}: massless (a frame only)"));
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

    /// The body's joint: a moving joint of the chain, pushed onto the
    /// reader's joints; returns the pose of the body frame in the joint's
    /// child frame.
    pub(super) fn joint(&mut self, j: &El, class: &str, x: Iso, name: &str) -> Result<Iso, ModelError> {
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
}
