//! Mechanical energy, for checks and energy-based controllers:
//! kinetic `½ qdᵀ M(q) qd` (motor rotors included through the armature) and
//! potential `V(q) = −Σ m_i g·c_i` (c_i the world centre of mass of link i),
//! so that the gravity torque is `G = ∂V/∂q`.

use nalgebra::{DVector, SVector, Vector3};

use crate::data::Data;
use crate::model::{Body, FixedModel, Model};
use crate::spatial::Iso;

#[inline(always)]
fn potential(bodies: &[Body], g: &Vector3<f64>, q: &[f64]) -> f64 {
    let mut t = Iso::IDENTITY;
    let mut v = 0.0;
    for (b, &qi) in bodies.iter().zip(q) {
        t = t.compose(&b.joint_transform(qi));
        // m c_world = R h + m p
        v -= g.dot(&(t.rot * b.inertia.h + t.trans * b.inertia.m));
    }
    v
}

/// `xᵀ M x` for column-major `m`, without a temporary vector.
fn quadratic(m: &[f64], x: &[f64]) -> f64 {
    let n = x.len();
    (0..n).map(|j| x[j] * (0..n).map(|i| m[j * n + i] * x[i]).sum::<f64>()).sum()
}

impl<const N: usize> FixedModel<N> {
    /// Potential energy `V(q)` in gravity (J), zero with every centre of
    /// mass at the world origin's height.
    pub fn potential_energy(&self, q: &SVector<f64, N>) -> f64 {
        potential(&self.bodies, &self.gravity, q.as_slice())
    }

    /// Kinetic energy `½ qdᵀ M(q) qd` (J), motor rotors included.
    pub fn kinetic_energy(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> f64 {
        0.5 * quadratic(self.mass_matrix(q).as_slice(), qd.as_slice())
    }
}

impl Model {
    /// See [`FixedModel::potential_energy`].
    pub fn potential_energy(&self, q: &DVector<f64>) -> f64 {
        self.check_len("q", q);
        potential(&self.bodies, &self.gravity, q.as_slice())
    }

    /// See [`FixedModel::kinetic_energy`]; `data` holds M afterwards.
    pub fn kinetic_energy(&self, data: &mut Data, q: &DVector<f64>, qd: &DVector<f64>) -> f64 {
        self.check_len("qd", qd);
        0.5 * quadratic(self.mass_matrix(data, q).as_slice(), qd.as_slice())
    }
}
