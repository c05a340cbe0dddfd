//! A DH table checked and turned into a [`Model`]: every value is validated
//! with a message naming the table, the 1-based link and the field, and the
//! table's frames are mapped onto the model's body frames (joint about z).

use nalgebra::{SymmetricEigen, Vector3};

use super::table::{DhConvention, DhLink, DhTable};
use crate::error::ModelError;
use crate::model::{JointInfo, JointKind, Model, RawJoint};
use crate::spatial::{Inertia, Iso};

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
    /// Builds a model from a DH table (conventions on [`DhTable`]), refusing
    /// values no arm has, with the table, 1-based link and field named.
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
