//! The DH table as data: what a TOML or JSON file holds (serde, unknown
//! fields refused so a misspelt key is an error, not a silent default), and
//! builders for tables written in code. Checking and turning a table into a
//! model is `read.rs`'s work.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::model::{JointKind, DEFAULT_GRAVITY};
use crate::spatial::Iso;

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

    pub(super) fn matrix(&self) -> Result<Matrix3<f64>, &'static str> {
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
