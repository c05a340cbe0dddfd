//! MJCF (MuJoCo) export: [`to_mjcf`].
//!
//! One `<body>` per joint in its body frame with the joint offset folded into
//! the body pose (so MuJoCo's `qpos` is the model's `q`), the joint on the
//! body's z axis at its origin, the `<inertial>` at the centre of mass with
//! its principal axes (`quat`, `diaginertia`), the armature `Jm G²`, and a
//! `<motor>` per joint (gear 1: `ctrl` is the joint torque or force). No
//! geoms: the file is for dynamics (contacts off by having nothing to touch).
//! The end effector is the site `ee` in the last body. Angles are radians
//! (`<compiler angle="radian">`, MuJoCo's default is degrees).
//!
//! Degenerate inertias (frame-only links, point masses, rods, plates,
//! rotor-like DH links) are written as [`inertia`] explains, so MuJoCo
//! loads them and `M`, `C qd + G` stay within 1e-9 (measured: see README).

mod inertia;

use std::fmt::Write as _;

use crate::error::ModelError;
use crate::model::{JointKind, Model};
use crate::spatial::Iso;
use crate::xml::escape;

/// MuJoCo's `<option integrator>`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Integrator {
    /// MuJoCo's default (semi-implicit Euler).
    #[default]
    Euler,
    Rk4,
    Implicit,
    ImplicitFast,
}

impl Integrator {
    pub const NAMES: [&'static str; 4] = ["Euler", "RK4", "implicit", "implicitfast"];

    pub fn mjcf_name(self) -> &'static str {
        match self {
            Self::Euler => "Euler",
            Self::Rk4 => "RK4",
            Self::Implicit => "implicit",
            Self::ImplicitFast => "implicitfast",
        }
    }

    /// By MuJoCo's name, any case (`rk4`, `RK4`, ...).
    pub fn parse(s: &str) -> Option<Self> {
        Self::NAMES.iter().position(|n| n.eq_ignore_ascii_case(s)).map(|i| [Self::Euler, Self::Rk4, Self::Implicit, Self::ImplicitFast][i])
    }
}

/// What MJCF holds that the model does not (or may override).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MjcfOptions {
    pub integrator: Integrator,
    /// `<option timestep>`, s (None: MuJoCo's 0.002).
    pub timestep: Option<f64>,
    /// Joint damping per joint (None: the model's, 0 unless its file gave some).
    pub damping: Option<Vec<f64>>,
    /// Joint dry friction per joint (None: the model's).
    pub frictionloss: Option<Vec<f64>>,
    /// Symmetric torque (force) limit per joint: the motor's `ctrlrange`
    /// (None: unlimited).
    pub torque_limits: Option<Vec<f64>>,
}

fn per_joint(field: &'static str, v: &Option<Vec<f64>>, n: usize, default: impl Fn(usize) -> f64, min: f64) -> Result<Vec<f64>, ModelError> {
    let Some(v) = v else { return Ok((0..n).map(default).collect()) };
    let bad = |value: String, allowed: String| ModelError::MjcfOption { field, value, allowed };
    if v.len() != n {
        return Err(bad(format!("{v:?}"), format!("one value per joint ({n})")));
    }
    if let Some(x) = v.iter().find(|x| !(x.is_finite() && **x >= min)) {
        return Err(bad(x.to_string(), format!("finite and >= {min}")));
    }
    Ok(v.clone())
}

fn v3(v: &nalgebra::Vector3<f64>) -> String {
    format!("{:?} {:?} {:?}", v.x, v.y, v.z)
}

fn pose(x: &Iso) -> String {
    let q = nalgebra::UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(x.rot));
    format!("pos=\"{}\" quat=\"{:?} {:?} {:?} {:?}\"", v3(&x.trans), q.w, q.i, q.j, q.k)
}

/// MJCF text of a model (see the module docs). Fails on option vectors of
/// the wrong length or sign, and on an inertia MuJoCo cannot hold.
pub fn to_mjcf(model: &Model, opts: &MjcfOptions) -> Result<String, ModelError> {
    let n = model.dof();
    let damping = per_joint("damping", &opts.damping, n, |i| model.joints[i].damping, 0.0)?;
    let friction = per_joint("frictionloss", &opts.frictionloss, n, |i| model.joints[i].frictionloss, 0.0)?;
    let limits = opts.torque_limits.as_ref().map(|_| per_joint("torque_limits", &opts.torque_limits, n, |_| 0.0, f64::MIN_POSITIVE)).transpose()?;
    if let Some(t) = opts.timestep {
        if !(t.is_finite() && t > 0.0) {
            return Err(ModelError::MjcfOption { field: "timestep", value: t.to_string(), allowed: "finite and > 0 s".into() });
        }
    }
    let inertials = inertia::inertials(model)?;
    let mut s = String::new();
    let _ = writeln!(s, "<mujoco model=\"{}\">", escape(&model.name));
    let _ = writeln!(s, "  <!-- written by ftc (ftc_dynamics::to_mjcf): dynamics only, no geoms -->");
    let _ = writeln!(s, "  <compiler angle=\"radian\" autolimits=\"true\"/>");
    let timestep = opts.timestep.map(|t| format!(" timestep=\"{t:?}\"")).unwrap_or_default();
    let _ = writeln!(s, "  <option gravity=\"{}\" integrator=\"{}\"{timestep}/>", v3(&model.gravity), opts.integrator.mjcf_name());
    let _ = writeln!(s, "  <worldbody>");
    for (i, b) in model.bodies.iter().enumerate() {
        let info = &model.joints[i];
        let w = &inertials[i];
        let pad = "  ".repeat(i + 2);
        let offset = match b.kind {
            JointKind::Revolute => Iso::rot_z(b.offset),
            JointKind::Prismatic => Iso::translation(0.0, 0.0, b.offset),
        };
        let _ = writeln!(s, "{pad}<body name=\"{}\" {}>", escape(&info.link), pose(&b.tree.compose(&offset)));
        if let Some(c) = w.change {
            let _ = writeln!(s, "{pad}  <!-- {c} -->");
        }
        let q = w.quat;
        let _ = writeln!(s, "{pad}  <inertial pos=\"{}\" quat=\"{:?} {:?} {:?} {:?}\" mass=\"{:?}\" diaginertia=\"{:?} {:?} {:?}\"/>", v3(&w.com), q.w, q.i, q.j, q.k, w.mass, w.diag[0], w.diag[1], w.diag[2]);
        let kind = match b.kind {
            JointKind::Revolute => "hinge",
            JointKind::Prismatic => "slide",
        };
        let range = match info.qlim {
            Some([lo, hi]) if lo < hi => format!(" range=\"{lo:?} {hi:?}\""),
            _ => String::new(),
        };
        let _ = writeln!(
            s,
            "{pad}  <joint name=\"{}\" type=\"{kind}\" pos=\"0 0 0\" axis=\"0 0 1\"{range} armature=\"{:?}\" damping=\"{:?}\" frictionloss=\"{:?}\"/>",
            escape(&info.name),
            w.armature,
            damping[i],
            friction[i]
        );
    }
    let pad = "  ".repeat(n + 2);
    let _ = writeln!(s, "{pad}<site name=\"ee\" {}/>", pose(&model.ee));
    for i in (0..n).rev() {
        let _ = writeln!(s, "{}</body>", "  ".repeat(i + 2));
    }
    let _ = writeln!(s, "  </worldbody>\n  <actuator>");
    for (i, info) in model.joints.iter().enumerate() {
        let range = match &limits {
            Some(t) => format!(" ctrllimited=\"true\" ctrlrange=\"{:?} {:?}\"", -t[i], t[i]),
            None => " ctrllimited=\"false\"".to_string(),
        };
        let j = escape(&info.name);
        let _ = writeln!(s, "    <motor name=\"{j}_motor\" joint=\"{j}\" gear=\"1\"{range}/>");
    }
    let _ = writeln!(s, "  </actuator>\n</mujoco>");
    Ok(s)
}
