//! MJCF (MuJoCo) export: [`to_mjcf`], so the same arm can be run in MuJoCo
//! and its dynamics compared with ftc's.
//!
//! What the file holds, and how degenerate inertias are written without
//! changing the dynamics, is on [`to_mjcf`]; `inertia.rs` does the latter.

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
    /// Fourth-order Runge-Kutta.
    Rk4,
    /// Implicit in velocity, with the full derivatives.
    Implicit,
    /// Implicit in velocity, cheaper derivatives (no Coriolis terms).
    ImplicitFast,
}

impl Integrator {
    /// MuJoCo's names of the integrators, in the order of the variants.
    pub const NAMES: [&'static str; 4] = ["Euler", "RK4", "implicit", "implicitfast"];

    /// Every integrator, in the order of [`Integrator::NAMES`].
    const ALL: [Integrator; 4] = [Self::Euler, Self::Rk4, Self::Implicit, Self::ImplicitFast];

    /// The name MJCF's `integrator` attribute takes.
    pub fn mjcf_name(self) -> &'static str {
        Self::NAMES[Self::ALL.iter().position(|i| *i == self).expect("ALL holds every integrator")]
    }

    /// By MuJoCo's name, any case (`rk4`, `RK4`, ...).
    pub fn parse(s: &str) -> Option<Self> {
        Self::NAMES.iter().position(|n| n.eq_ignore_ascii_case(s)).map(|i| Self::ALL[i])
    }
}

/// What MJCF holds that the model does not (or may override).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MjcfOptions {
    /// `<option integrator>` (default: MuJoCo's Euler).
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

/// MJCF text of a model. Fails on option vectors of the wrong length or
/// sign, and on an inertia MuJoCo cannot hold.
///
/// One `<body>` per joint in its body frame with the joint offset folded into
/// the body pose (so MuJoCo's `qpos` is the model's `q`), the joint on the
/// body's z axis at its origin, the `<inertial>` at the centre of mass with
/// its principal axes (`quat`, `diaginertia`), the armature `Jm G²`, and a
/// `<motor>` per joint (gear 1: `ctrl` is the joint torque or force). No
/// geoms: the file is for dynamics (contacts off by having nothing to touch).
/// The end effector is the site `ee` in the last body. Angles are radians
/// (`<compiler angle="radian">`, MuJoCo's default is degrees).
///
/// Degenerate inertias (frame-only links, point masses, rods, plates,
/// rotor-like DH links) are written as below, so MuJoCo loads them and `M`,
/// `C qd + G` stay within 1e-9 (measured: see README).
///
/// # Degenerate inertias
///
/// MuJoCo refuses a moving body whose mass or any principal moment is below
/// `mjMINVAL` (1e-15), and any inertia breaking `A + B >= C` (checked
/// exactly on the written moments, so rounding alone can fail a plate).
/// Frame-only links, point masses, rods and plates (all of which the URDF and
/// MJCF loaders accept, like Pinocchio), the rotor-like links of DH tables and
/// RTB's non-physical PUMA link 3 would be refused, so each such body is
/// written changed in one of three ways, chosen so the joint-space dynamics
/// stay within 1e-9 (measured: 7e-13 at worst, README):
///
/// 1. **Exactly** for the first body when its joint is revolute: its axis
///    is fixed in the world and its origin is on the axis, so of its inertia
///    only the moment about the axis, `Ibar_zz`, and the first moments `h_x`,
///    `h_y` (gravity) enter `M` and `C qd + G` (its angular velocity is
///    `qd_1 z`, so `z . (w x Ibar w) = 0`, and it moves no other joint). It
///    is written with the same `h`, mass `max(m, eps_m)` and the tiny
///    isotropic inertia `eps_I 1` about its centre of mass, and the
///    difference in `Ibar_zz` goes into the joint's armature. This is what
///    the rotor-like link 1 of the PUMA tables becomes (`diag(0, 0.35, 0)`
///    is a motor, not a body).
/// 2. **Within a proven bound** otherwise: a point mass `eps_m` at the body
///    origin (if `m < eps_m`) and `eps_I 1` added about the centre of mass.
///    Adding a spatial inertia `dI` to body k changes `M` by `J_kᵀ dI J_k`,
///    so `‖ΔM‖₂ <= Σ_k (eps_m |J_v,k|² + eps_I |J_w,k|²) <= n_k n (eps_m R² +
///    eps_I)` with `R` the reach (sum of all joint-frame offsets and the
///    tool: no point of the chain is farther from an axis; prismatic strokes
///    are counted by their limits). With `eps_I = 1e-12 L / n²` and
///    `eps_m = eps_I / R²` that is `<= 2e-12 L`, where
///    `L = max_i (armature_i + S_iᵀ I_i S_i)` (the body's own part of
///    `M_ii`, independent of q) is a lower bound of `‖M(q)‖₂` at every q: the
///    change stays below 2e-12 of the matrix norm. Both values are at least
///    1e-14, ten times MuJoCo's 1e-15 floor; where that floor decides (small
///    arms: `L < 1e-2 n²` kg m²) the bound is the absolute
///    `n_k n 1e-14 (R² + 1)` instead.
///
/// 3. **Exactly**, before either, for a body `j > 1` whose inertia breaks
///    `A + B >= C` (RTB's PUMA link 3 does: moments 0.066, 0.0125 about the
///    axes across joint 3, 0.086 about it): a pure rotational inertia
///    `dI = a (1 - z zᵀ)` (z the joint axis; `a 1` for a prismatic joint)
///    is added to body j and taken from body j-1. `dI z = 0` and
///    `Rz dI Rzᵀ = dI`, so its kinetic energy `½ ω_jᵀ dI ω_j` equals
///    `½ ω_{j-1}ᵀ dI ω_{j-1}` at every state: the Lagrangian, hence M and
///    `C qd + G`, is unchanged (the regrouping of base-parameter
///    identification). `a` is found by bisection; body j-1 is then checked in
///    turn, down to the first body and rule 1. Only if no `a` works is the
///    body refused: MuJoCo cannot hold the arm.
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
        let _ = writeln!(s, "{pad}<body name=\"{}\" {}>", escape(&info.link), pose(&b.pose_at_zero()));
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
