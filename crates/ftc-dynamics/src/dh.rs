//! Denavit–Hartenberg tables with link inertial parameters, in the Robotics
//! Toolbox's conventions.
//!
//! * Standard (distal) DH: link frame i = frame i-1 · Rz(θ_i) · Tz(d_i) ·
//!   Tx(a_i) · Rx(α_i); the joint variable is θ_i = q_i + offset_i (revolute)
//!   or d_i = q_i + offset_i (prismatic, then `d` must be 0 and `theta` is the
//!   constant angle).
//! * Modified (proximal, Craig) DH: link frame i = frame i-1 · Rx(α_{i-1}) ·
//!   Tx(a_{i-1}) · Rz(θ_i) · Tz(d_i); row i holds α_{i-1}, a_{i-1}, θ_i, d_i,
//!   as RTB's `RevoluteMDH` does.
//!
//! Per link (RTB names): `m` mass, `r` centre of mass in link frame i, `I`
//! inertia about the centre of mass in link frame i (3 values: diagonal; 6:
//! `[Ixx Iyy Izz Ixy Iyz Ixz]`; or a 3x3 matrix), `Jm` motor inertia and `G`
//! gear ratio (armature `Jm G²` is added to M's diagonal and `Jm G² qdd` to
//! tau, as RTB's `rne` does), `qlim`, `offset`.
//!
//! Friction (RTB's `B`, `Tc`) is not modelled.

use nalgebra::{Matrix3, SymmetricEigen, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::ModelError;
use crate::model::{JointInfo, JointKind, Model, RawJoint, DEFAULT_GRAVITY};
use crate::spatial::{Inertia, Iso};

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DhConvention {
    #[default]
    Standard,
    Modified,
}

/// Link inertia about the centre of mass: 3 values (diagonal), 6 values
/// `[Ixx Iyy Izz Ixy Iyz Ixz]` (RTB order) or a 3x3 matrix.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum InertiaSpec {
    Values(Vec<f64>),
    Matrix([[f64; 3]; 3]),
}

impl Default for InertiaSpec {
    fn default() -> Self {
        InertiaSpec::Values(vec![0.0; 3])
    }
}

impl InertiaSpec {
    pub fn diagonal(ixx: f64, iyy: f64, izz: f64) -> Self {
        InertiaSpec::Values(vec![ixx, iyy, izz])
    }

    fn matrix(&self) -> Result<Matrix3<f64>, &'static str> {
        match self {
            InertiaSpec::Values(v) if v.len() == 3 => Ok(Matrix3::from_diagonal(&Vector3::new(v[0], v[1], v[2]))),
            InertiaSpec::Values(v) if v.len() == 6 => {
                let (xx, yy, zz, xy, yz, xz) = (v[0], v[1], v[2], v[3], v[4], v[5]);
                Ok(Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz))
            }
            InertiaSpec::Values(_) => Err("give 3 values (diagonal), 6 values [Ixx Iyy Izz Ixy Iyz Ixz] or a 3x3 matrix"),
            InertiaSpec::Matrix(m) => Ok(Matrix3::from_fn(|i, j| m[i][j])),
        }
    }
}

/// Pose given as translation and roll-pitch-yaw (`Rz(y) Ry(p) Rx(r)`, as URDF).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Placement {
    #[serde(default)]
    pub xyz: [f64; 3],
    #[serde(default)]
    pub rpy: [f64; 3],
}

impl Placement {
    pub fn iso(&self) -> Iso {
        Iso::from_xyz_rpy(self.xyz, self.rpy)
    }
}

fn one() -> f64 {
    1.0
}

/// One row of a DH table with its link's inertial parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DhLink {
    #[serde(default)]
    pub joint: JointKind,
    #[serde(default)]
    pub d: f64,
    #[serde(default)]
    pub a: f64,
    #[serde(default)]
    pub alpha: f64,
    /// Constant joint angle of a prismatic joint (ignored for revolute).
    #[serde(default)]
    pub theta: f64,
    #[serde(default)]
    pub offset: f64,
    #[serde(default)]
    pub m: f64,
    #[serde(default)]
    pub r: [f64; 3],
    #[serde(default, rename = "I")]
    pub inertia: InertiaSpec,
    #[serde(default, rename = "Jm")]
    pub jm: f64,
    #[serde(default = "one", rename = "G")]
    pub gear: f64,
    #[serde(default)]
    pub qlim: Option<[f64; 2]>,
    #[serde(default)]
    pub name: Option<String>,
}

impl DhLink {
    pub fn revolute(d: f64, a: f64, alpha: f64) -> Self {
        DhLink { joint: JointKind::Revolute, d, a, alpha, theta: 0.0, offset: 0.0, m: 0.0, r: [0.0; 3], inertia: InertiaSpec::default(), jm: 0.0, gear: 1.0, qlim: None, name: None }
    }

    pub fn prismatic(theta: f64, a: f64, alpha: f64) -> Self {
        DhLink { joint: JointKind::Prismatic, theta, ..Self::revolute(0.0, a, alpha) }
    }

    pub fn mass(mut self, m: f64, r: [f64; 3]) -> Self {
        self.m = m;
        self.r = r;
        self
    }

    pub fn inertia(mut self, i: InertiaSpec) -> Self {
        self.inertia = i;
        self
    }

    pub fn motor(mut self, jm: f64, gear: f64) -> Self {
        self.jm = jm;
        self.gear = gear;
        self
    }

    pub fn qlim(mut self, lower: f64, upper: f64) -> Self {
        self.qlim = Some([lower, upper]);
        self
    }

    pub fn offset(mut self, offset: f64) -> Self {
        self.offset = offset;
        self
    }
}

fn default_gravity() -> [f64; 3] {
    DEFAULT_GRAVITY
}

/// A DH model: table plus gravity, base and tool transforms.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DhTable {
    pub name: String,
    #[serde(default)]
    pub convention: DhConvention,
    pub links: Vec<DhLink>,
    #[serde(default = "default_gravity")]
    pub gravity: [f64; 3],
    #[serde(default)]
    pub base: Option<Placement>,
    #[serde(default)]
    pub tool: Option<Placement>,
}

impl DhTable {
    pub fn new(name: &str, convention: DhConvention, links: Vec<DhLink>) -> Self {
        DhTable { name: name.to_string(), convention, links, gravity: DEFAULT_GRAVITY, base: None, tool: None }
    }
}

struct Check<'a> {
    table: &'a str,
    link: usize,
}

impl Check<'_> {
    fn err(&self, field: &'static str, value: impl std::fmt::Debug, allowed: &'static str) -> ModelError {
        ModelError::Dh { table: self.table.to_string(), link: self.link, field, value: format!("{value:?}"), allowed }
    }

    fn finite(&self, field: &'static str, v: f64) -> Result<f64, ModelError> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.err(field, v, "must be finite"))
        }
    }
}

/// Validates and converts the inertial parameters of a link (frame = link frame).
fn link_inertia(c: &Check, l: &DhLink) -> Result<Inertia, ModelError> {
    if !(l.m.is_finite() && l.m >= 0.0) {
        return Err(c.err("m", l.m, "a mass must be finite and >= 0 kg"));
    }
    if l.r.iter().any(|x| !x.is_finite()) {
        return Err(c.err("r", l.r, "the centre of mass must be finite"));
    }
    let i = l.inertia.matrix().map_err(|allowed| c.err("I", &l.inertia, allowed))?;
    if i.iter().any(|x| !x.is_finite()) {
        return Err(c.err("I", &l.inertia, "inertia entries must be finite"));
    }
    if (i - i.transpose()).abs().max() > 1e-12 * (1.0 + i.abs().max()) {
        return Err(c.err("I", &l.inertia, "the inertia matrix must be symmetric"));
    }
    // Positive semidefinite only: RTB tables use rotor-like links (e.g. PUMA
    // link 1: m = 0, I = diag(0, 0.35, 0)) that no physical body could have.
    let min = SymmetricEigen::new(i).eigenvalues.min();
    if min < -1e-12 * (1.0 + i.abs().max()) {
        return Err(c.err("I", &l.inertia, "the inertia matrix must be positive semidefinite"));
    }
    Ok(Inertia::from_com(l.m, Vector3::from(l.r), i))
}

impl Model {
    /// Builds a model from a DH table (see the module docs for conventions).
    pub fn from_dh(table: &DhTable) -> Result<Model, ModelError> {
        if table.links.is_empty() {
            return Err(ModelError::NoLinks(table.name.clone()));
        }
        let mut raw = Vec::with_capacity(table.links.len());
        // Standard DH: the part of link i-1's transform after its joint.
        let mut after_prev = table.base.map(|b| b.iso()).unwrap_or(Iso::IDENTITY);
        for (k, l) in table.links.iter().enumerate() {
            let c = Check { table: &table.name, link: k + 1 };
            for (field, v) in [("d", l.d), ("a", l.a), ("alpha", l.alpha), ("theta", l.theta), ("offset", l.offset), ("Jm", l.jm), ("G", l.gear)] {
                c.finite(field, v)?;
            }
            if l.jm < 0.0 {
                return Err(c.err("Jm", l.jm, "a motor inertia must be >= 0"));
            }
            if let Some([lo, hi]) = l.qlim {
                if lo.is_nan() || hi.is_nan() || lo > hi {
                    return Err(c.err("qlim", [lo, hi], "need lower <= upper"));
                }
            }
            if l.joint == JointKind::Prismatic && l.d != 0.0 {
                return Err(c.err("d", l.d, "d is the joint variable of a prismatic joint: leave it 0 and use offset"));
            }
            let inertia_link = link_inertia(&c, l)?;
            let (tree, to_link) = match (table.convention, l.joint) {
                (DhConvention::Standard, JointKind::Revolute) => {
                    (after_prev, Iso::translation(0.0, 0.0, l.d).compose(&Iso::translation(l.a, 0.0, 0.0)).compose(&Iso::rot_x(l.alpha)))
                }
                (DhConvention::Standard, JointKind::Prismatic) => {
                    (after_prev, Iso::rot_z(l.theta).compose(&Iso::translation(l.a, 0.0, 0.0)).compose(&Iso::rot_x(l.alpha)))
                }
                (DhConvention::Modified, JointKind::Revolute) => {
                    let t = Iso::rot_x(l.alpha).compose(&Iso::translation(l.a, 0.0, 0.0)).compose(&Iso::translation(0.0, 0.0, l.d));
                    (after_prev.compose(&t), Iso::IDENTITY)
                }
                (DhConvention::Modified, JointKind::Prismatic) => {
                    let t = Iso::rot_x(l.alpha).compose(&Iso::translation(l.a, 0.0, 0.0)).compose(&Iso::rot_z(l.theta));
                    (after_prev.compose(&t), Iso::IDENTITY)
                }
            };
            after_prev = match table.convention {
                DhConvention::Standard => to_link,
                DhConvention::Modified => Iso::IDENTITY,
            };
            raw.push(RawJoint {
                tree,
                axis: Vector3::z(),
                kind: l.joint,
                offset: l.offset,
                inertia: inertia_link.to_parent(&to_link),
                armature: l.jm * l.gear * l.gear,
                to_link,
                info: JointInfo {
                    name: l.name.clone().unwrap_or_else(|| format!("joint{}", k + 1)),
                    link: format!("link{}", k + 1),
                    kind: l.joint,
                    qlim: l.qlim,
                    damping: 0.0,
                    frictionloss: 0.0,
                },
            });
        }
        let tool = table.tool.map(|t| t.iso()).unwrap_or(Iso::IDENTITY);
        // The last link's frame is its to_link; the end effector follows it.
        let ee = after_prev.compose(&tool);
        if table.gravity.iter().any(|g| !g.is_finite()) {
            return Err(ModelError::Dh { table: table.name.clone(), link: 0, field: "gravity", value: format!("{:?}", table.gravity), allowed: "must be finite" });
        }
        Ok(Model::assemble(table.name.clone(), raw, ee, Vector3::from(table.gravity)))
    }
}
