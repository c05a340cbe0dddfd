//! A body's inertia from its geoms, as MuJoCo's compiler derives it when a
//! body has no `<inertial>` (or `inertiafromgeom="true"`): each primitive
//! geom is a solid of uniform density (`mass` given, or `density`, default
//! 1000 kg/m³, times its volume) with its centre of mass at the geom's
//! origin, and the body's inertia is their sum (parallel-axis theorem) in the
//! body frame. The per-shape moments are MuJoCo's (`mjCGeom::SetInertia`,
//! volume inertia): the capsule is a cylinder plus two hemispheres placed at
//! its ends. Meshes (and primitives fitted to a mesh) are refused: their
//! inertia needs the mesh file's triangles, which ftc does not read.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use super::orient::{num, numbers, orientation, vec3};
use super::reader::Reader;
use super::tree::El;
use crate::error::ModelError;
use crate::spatial::{Inertia, Iso};

const ORIENT_KEYS: [&str; 5] = ["quat", "axisangle", "euler", "xyaxes", "zaxis"];

/// A geom with its pose in the body frame (through `<frame>`s) and its class.
type Placed<'a> = (&'a El, Iso, String);

impl Reader {
    fn geoms<'a>(&self, el: &'a El, class: &str, x: Iso, out: &mut Vec<Placed<'a>>) -> Result<(), ModelError> {
        for c in &el.children {
            match c.tag.as_str() {
                "geom" => out.push((c, x, self.class(c, class)?.to_string())),
                "frame" => {
                    let cc = self.child_class(c, class)?;
                    self.geoms(c, &cc, x.compose(&super::reader::pose(c, &self.units)?), out)?;
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// Whether `body` has a geom that counts for its inertia (in the
    /// compiler's `inertiagrouprange`).
    pub(super) fn has_inertia_geom(&self, body: &El, class: &str) -> Result<bool, ModelError> {
        let mut gs = vec![];
        self.geoms(body, class, Iso::IDENTITY, &mut gs)?;
        for (g, _, c) in &gs {
            if self.in_group(g, c)? {
                return Ok(true);
            }
        }
        Ok(false)
    }

    fn in_group(&self, g: &El, class: &str) -> Result<bool, ModelError> {
        let group = num(g, "group", self.defaults.attr(g, class, "group"), 0.0)?;
        Ok(group >= self.group_range[0] && group <= self.group_range[1])
    }

    /// The inertia of `body`'s geoms in the body frame; `name` names the body in messages.
    pub(super) fn geom_inertia(&mut self, body: &El, class: &str, name: &str) -> Result<Inertia, ModelError> {
        let mut gs = vec![];
        self.geoms(body, class, Iso::IDENTITY, &mut gs)?;
        let mut sum = Inertia::ZERO;
        let mut kinds = vec![];
        for (g, x, c) in &gs {
            if !self.in_group(g, c)? {
                continue;
            }
            let i = self.one_geom(g, c, name)?;
            kinds.push(self.defaults.attr(g, c, "type").unwrap_or("sphere").to_string());
            sum = sum.add(&i.to_parent(x));
        }
        self.notes.push(format!("MJCF body '{name}': inertia from {} geom{} ({}), as MuJoCo computes it: mass {:.6} kg", kinds.len(), if kinds.len() == 1 { "" } else { "s" }, kinds.join(", "), sum.m));
        Ok(sum)
    }

    /// Mass and inertia of one primitive geom, in its parent's frame.
    fn one_geom(&self, g: &El, class: &str, body: &str) -> Result<Inertia, ModelError> {
        let get = |k: &str| self.defaults.attr(g, class, k);
        // A geom of mass 0 adds nothing, whatever its shape: not even a mesh needs reading.
        let zero = |k: &str| get(k).and_then(|v| v.trim().parse::<f64>().ok()) == Some(0.0);
        if zero("mass") || (get("mass").is_none() && zero("density")) {
            return Ok(Inertia::ZERO);
        }
        let kind = get("type").unwrap_or("sphere");
        let mesh = get("mesh");
        if kind == "mesh" || mesh.is_some() {
            let m = mesh.unwrap_or("(none)");
            let file = self.meshes.get(m).map_or_else(|| "(no <mesh> asset of that name)".to_string(), |f| format!("file '{f}'"));
            let what = if kind == "mesh" { "a mesh geom".to_string() } else { format!("a {kind} geom fitted to a mesh") };
            return Err(g.err(format!("body '{body}': its inertia would come from {what}: mesh '{m}', {file}; ftc does not read mesh files: give body '{body}' an <inertial> (e.g. MuJoCo's own values: body_mass, body_ipos, body_iquat, body_inertia of the compiled model), or put the geom in a group outside inertiagrouprange")));
        }
        if get("shellinertia") == Some("true") {
            return Err(g.err(format!("body '{body}': shellinertia=\"true\": ftc computes solid geom inertias only; give the body an <inertial>")));
        }
        let need = match kind {
            "sphere" => 1,
            "capsule" | "cylinder" => 2,
            "box" | "ellipsoid" => 3,
            other => return Err(g.err(format!("body '{body}': type=\"{other}\": inertia from geoms is computed for sphere, capsule, cylinder, box and ellipsoid; give the body an <inertial>"))),
        };
        let fromto = get("fromto").map(|v| numbers(g, "fromto", v, 6)).transpose()?;
        let size_text = get("size").unwrap_or("");
        let mut size: Vec<f64> = size_text.split_whitespace().map(str::parse::<f64>).collect::<Result<_, _>>().map_err(|_| g.err(format!("size=\"{size_text}\": expected numbers")))?;
        let (pos, rot) = match &fromto {
            Some(ft) => {
                if kind == "sphere" {
                    return Err(g.err("fromto: MuJoCo takes fromto for capsule, cylinder, box and ellipsoid, not sphere"));
                }
                let (a, b) = (Vector3::new(ft[0], ft[1], ft[2]), Vector3::new(ft[3], ft[4], ft[5]));
                let d = b - a;
                if d.norm() < 1e-12 {
                    return Err(g.err(format!("fromto=\"{}\": the two points must differ", get("fromto").unwrap_or(""))));
                }
                // The length replaces the size along the geom's z axis.
                let axis = if need == 2 { 1 } else { 2 };
                size.resize(size.len().max(axis + 1), 0.0);
                size[axis] = d.norm() / 2.0;
                let q = UnitQuaternion::rotation_between(&Vector3::z(), &d).unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI));
                ((a + b) / 2.0, *q.to_rotation_matrix().matrix())
            }
            None => {
                let own = ORIENT_KEYS.iter().any(|k| g.attr(k).is_some());
                (vec3(g, "pos", get("pos"))?, orientation(g, &self.units, |k| if own { g.attr(k) } else { get(k) })?)
            }
        };
        if size.len() < need || size[..need].iter().any(|s| !(s.is_finite() && *s > 0.0)) {
            return Err(g.err(format!("body '{body}': size=\"{size_text}\": a {kind} needs {need} finite size{} > 0 for its inertia", if need == 1 { "" } else { "s" })));
        }
        let s = &size[..need];
        let pi = std::f64::consts::PI;
        let volume = match kind {
            "sphere" => 4.0 * pi * s[0].powi(3) / 3.0,
            "capsule" => pi * s[0] * s[0] * (2.0 * s[1] + 4.0 * s[0] / 3.0),
            "cylinder" => pi * s[0] * s[0] * 2.0 * s[1],
            "ellipsoid" => 4.0 * pi * s[0] * s[1] * s[2] / 3.0,
            _ => 8.0 * s[0] * s[1] * s[2],
        };
        let m = match get("mass") {
            Some(v) => num(g, "mass", Some(v), 0.0).ok().filter(|m| *m >= 0.0).ok_or_else(|| g.err(format!("mass=\"{v}\": a geom mass must be a finite number >= 0 kg")))?,
            None => {
                let rho = num(g, "density", get("density"), 1000.0)?;
                if rho < 0.0 {
                    return Err(g.err(format!("density=\"{rho}\": a density must be >= 0 kg/m³")));
                }
                rho * volume
            }
        };
        let d = principal(kind, s, m);
        let local = rot * Matrix3::from_diagonal(&d) * rot.transpose();
        Ok(Inertia::from_com(m, pos, local))
    }
}

/// Principal moments about the centre of mass of a solid primitive of mass
/// `m` with MuJoCo's sizes `s` (radius, half-length, half-sides, semi-axes).
fn principal(kind: &str, s: &[f64], m: f64) -> Vector3<f64> {
    match kind {
        "sphere" => Vector3::repeat(2.0 * m * s[0] * s[0] / 5.0),
        "capsule" => {
            let (r, h) = (s[0], 2.0 * s[1]);
            // Both hemispheres' share of the mass (their volume over the total).
            let ms = m * 4.0 * r / (4.0 * r + 3.0 * h);
            let mc = m - ms;
            let ends = 2.0 * ms * r * r / 5.0;
            let side = mc * (3.0 * r * r + h * h) / 12.0 + ends + ms * h * (3.0 * r + 2.0 * h) / 8.0;
            Vector3::new(side, side, mc * r * r / 2.0 + ends)
        }
        "cylinder" => {
            let (r, h) = (s[0], 2.0 * s[1]);
            let side = m * (3.0 * r * r + h * h) / 12.0;
            Vector3::new(side, side, m * r * r / 2.0)
        }
        "ellipsoid" => {
            let q = [s[0] * s[0], s[1] * s[1], s[2] * s[2]];
            Vector3::new(m * (q[1] + q[2]) / 5.0, m * (q[0] + q[2]) / 5.0, m * (q[0] + q[1]) / 5.0)
        }
        _ => {
            let q = [s[0] * s[0], s[1] * s[1], s[2] * s[2]];
            Vector3::new(m * (q[1] + q[2]) / 3.0, m * (q[0] + q[2]) / 3.0, m * (q[0] + q[1]) / 3.0)
        }
    }
}
