//! The DH table as data: what a TOML or JSON file holds (serde, unknown
//! fields refused so a misspelt key is an error, not a silent default), and
//! builders for tables written in code. Checking and turning a table into a
//! model is `read.rs`'s work.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::model::{JointKind, DEFAULT_GRAVITY};
use crate::spatial::Iso;

/// Which DH convention a table's rows follow (see [`DhTable`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DhConvention {
    /// Standard (distal) DH: frame i at the far end of link i.
    #[default]
    Standard,
    /// Modified (proximal, Craig) DH: frame i at joint i; row i holds
    /// α_{i-1} and a_{i-1}.
    Modified,
}

/// Link inertia about the centre of mass: 3 values (diagonal), 6 values
/// `[Ixx Iyy Izz Ixy Iyz Ixz]` (RTB order) or a 3x3 matrix.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum InertiaSpec {
    /// 3 values (the diagonal) or 6 (`[Ixx Iyy Izz Ixy Iyz Ixz]`), kg m².
    Values(Vec<f64>),
    /// The full symmetric matrix, kg m².
    Matrix([[f64; 3]; 3]),
}

impl Default for InertiaSpec {
    fn default() -> Self {
        InertiaSpec::Values(vec![0.0; 3])
    }
}

impl InertiaSpec {
    /// Principal moments about the link frame's axes through the centre of mass (kg m²).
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
    /// Translation (m).
    #[serde(default)]
    pub xyz: [f64; 3],
    /// Roll, pitch, yaw (rad).
    #[serde(default)]
    pub rpy: [f64; 3],
}

impl Placement {
    /// The pose as a rigid transform.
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
    /// Revolute (default) or prismatic.
    #[serde(default)]
    pub joint: JointKind,
    /// Link offset along z (m); must be 0 for a prismatic joint, whose
    /// variable it is.
    #[serde(default)]
    pub d: f64,
    /// Link length along x (m); a_{i-1} in modified DH.
    #[serde(default)]
    pub a: f64,
    /// Link twist about x (rad); α_{i-1} in modified DH.
    #[serde(default)]
    pub alpha: f64,
    /// Constant joint angle of a prismatic joint (rad; ignored for revolute).
    #[serde(default)]
    pub theta: f64,
    /// Added to q before the joint moves (rad or m): the joint variable is
    /// `q + offset`.
    #[serde(default)]
    pub offset: f64,
    /// Link mass (kg).
    #[serde(default)]
    pub m: f64,
    /// Centre of mass in link frame i (m).
    #[serde(default)]
    pub r: [f64; 3],
    /// Inertia about the centre of mass in link frame i (`I` in the file).
    #[serde(default, rename = "I")]
    pub inertia: InertiaSpec,
    /// Motor rotor inertia (kg m², `Jm` in the file).
    #[serde(default, rename = "Jm")]
    pub jm: f64,
    /// Gear ratio, motor to joint (`G` in the file; default 1; the sign is
    /// kept, only G² enters the dynamics).
    #[serde(default = "one", rename = "G")]
    pub gear: f64,
    /// Joint limits `[lower, upper]` (rad or m), if any.
    #[serde(default)]
    pub qlim: Option<[f64; 2]>,
    /// Joint name (default `joint{i}`, 1-based).
    #[serde(default)]
    pub name: Option<String>,
}

impl DhLink {
    /// A massless revolute row with offset `d` (m), length `a` (m) and twist
    /// `alpha` (rad), no motor, no limits.
    pub fn revolute(d: f64, a: f64, alpha: f64) -> Self {
        DhLink { joint: JointKind::Revolute, d, a, alpha, theta: 0.0, offset: 0.0, m: 0.0, r: [0.0; 3], inertia: InertiaSpec::default(), jm: 0.0, gear: 1.0, qlim: None, name: None }
    }

    /// A massless prismatic row with fixed angle `theta` (rad), length `a`
    /// (m) and twist `alpha` (rad).
    pub fn prismatic(theta: f64, a: f64, alpha: f64) -> Self {
        DhLink { joint: JointKind::Prismatic, theta, ..Self::revolute(0.0, a, alpha) }
    }

    /// With mass `m` (kg) at `r` (m, link frame).
    pub fn mass(mut self, m: f64, r: [f64; 3]) -> Self {
        self.m = m;
        self.r = r;
        self
    }

    /// With inertia `i` about the centre of mass.
    pub fn inertia(mut self, i: InertiaSpec) -> Self {
        self.inertia = i;
        self
    }

    /// With a motor of rotor inertia `jm` (kg m²) behind gear ratio `gear`.
    pub fn motor(mut self, jm: f64, gear: f64) -> Self {
        self.jm = jm;
        self.gear = gear;
        self
    }

    /// With joint limits (rad or m).
    pub fn qlim(mut self, lower: f64, upper: f64) -> Self {
        self.qlim = Some([lower, upper]);
        self
    }

    /// With joint offset `offset` (rad or m).
    pub fn offset(mut self, offset: f64) -> Self {
        self.offset = offset;
        self
    }
}

fn default_gravity() -> [f64; 3] {
    DEFAULT_GRAVITY
}

/// A DH model: table plus gravity, base and tool transforms, as a TOML file
/// holds it (unknown keys are refused).
///
/// * Standard (distal) DH: link frame i = frame i-1 · Rz(θ_i) · Tz(d_i) ·
///   Tx(a_i) · Rx(α_i); the joint variable is θ_i = q_i + offset_i (revolute)
///   or d_i = q_i + offset_i (prismatic, then `d` must be 0 and `theta` is the
///   constant angle).
/// * Modified (proximal, Craig) DH: link frame i = frame i-1 · Rx(α_{i-1}) ·
///   Tx(a_{i-1}) · Rz(θ_i) · Tz(d_i); row i holds α_{i-1}, a_{i-1}, θ_i, d_i,
///   as RTB's `RevoluteMDH` does.
///
/// Per link (RTB names): `m` mass, `r` centre of mass in link frame i, `I`
/// inertia about the centre of mass in link frame i (3 values: diagonal; 6:
/// `[Ixx Iyy Izz Ixy Iyz Ixz]`; or a 3x3 matrix), `Jm` motor inertia and `G`
/// gear ratio (armature `Jm G²` is added to M's diagonal and `Jm G² qdd` to
/// tau, as RTB's `rne` does), `qlim`, `offset`.
///
/// Friction (RTB's `B`, `Tc`) is not modelled.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DhTable {
    /// The model's name.
    pub name: String,
    /// Standard (default) or modified DH.
    #[serde(default)]
    pub convention: DhConvention,
    /// The rows, base first.
    pub links: Vec<DhLink>,
    /// Gravity acceleration in the world frame (m/s²; default `[0, 0, -9.81]`).
    #[serde(default = "default_gravity")]
    pub gravity: [f64; 3],
    /// Pose of DH frame 0 in the world (default: the world frame).
    #[serde(default)]
    pub base: Option<Placement>,
    /// Pose of the end effector in the last link frame (default: that frame).
    #[serde(default)]
    pub tool: Option<Placement>,
}

impl DhTable {
    /// A table with default gravity and no base or tool transform.
    pub fn new(name: &str, convention: DhConvention, links: Vec<DhLink>) -> Self {
        DhTable { name: name.to_string(), convention, links, gravity: DEFAULT_GRAVITY, base: None, tool: None }
    }
}
