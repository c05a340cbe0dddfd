//! The same arm, physically changed: heavier motors, a payload at the tool.
//! A plant built from these differs from the controllers' model the way a real arm does.

use nalgebra::Matrix3;

use crate::model::{Body, FixedModel, Model};
use crate::spatial::{Inertia, Iso};

fn scale_armature(bodies: &mut [Body], factor: f64) {
    bodies.iter_mut().for_each(|b| b.armature *= factor);
}

/// A point mass at the end-effector origin belongs to the last body; `ee` is that origin's pose
/// in the last body frame, so the mass adds `from_com(m, ee.trans, 0)` there.
fn add_tool_mass(bodies: &mut [Body], ee: &Iso, mass: f64) {
    if let Some(last) = bodies.last_mut() {
        last.inertia = last
            .inertia
            .add(&Inertia::from_com(mass, ee.trans, Matrix3::zeros()));
    }
}

impl Model {
    /// Every armature (reflected motor inertia) times `1 + error`.
    pub fn with_armature_error(mut self, error: f64) -> Model {
        scale_armature(&mut self.bodies, 1.0 + error);
        self
    }

    /// A point mass (kg) rigidly held at the origin of the end-effector frame.
    pub fn with_payload(mut self, mass: f64) -> Model {
        add_tool_mass(&mut self.bodies, &self.ee, mass);
        self
    }
}

impl<const N: usize> FixedModel<N> {
    /// See [`Model::with_armature_error`].
    pub fn with_armature_error(mut self, error: f64) -> Self {
        scale_armature(&mut self.bodies, 1.0 + error);
        self
    }

    /// See [`Model::with_payload`].
    pub fn with_payload(mut self, mass: f64) -> Self {
        add_tool_mass(&mut self.bodies, &self.ee, mass);
        self
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{SVector, Vector3};

    use super::*;

    fn arm() -> Model {
        crate::builtin("puma560")
            .unwrap()
            .lock(&[(3, 0.0), (4, 0.0), (5, 0.0)])
            .unwrap()
    }

    fn q() -> SVector<f64, 3> {
        SVector::<f64, 3>::new(0.3, -0.7, 1.1)
    }

    /// A point mass m at the tool adds m J_v^T J_v to M and m J_v^T g' to the gravity torque:
    /// checked against finite differences of the tool position (an independent route).
    #[test]
    fn payload_adds_the_point_mass_terms() {
        let base = arm().to_fixed::<3>().unwrap();
        let loaded = base.with_payload(2.0);
        let q = q();
        let p = |q: &SVector<f64, 3>| {
            let t = base.end_effector_pose(q);
            Vector3::new(t[(0, 3)], t[(1, 3)], t[(2, 3)])
        };
        let h = 1e-6;
        let mut jv = nalgebra::Matrix3::zeros();
        for k in 0..3 {
            let mut a = q;
            let mut b = q;
            a[k] += h;
            b[k] -= h;
            jv.set_column(k, &((p(&a) - p(&b)) / (2.0 * h)));
        }
        let dm = loaded.mass_matrix(&q) - base.mass_matrix(&q);
        let expect = jv.transpose() * jv * 2.0;
        assert!((dm - expect).amax() < 1e-7, "{dm} vs {expect}");
        let dg = loaded.gravity(&q) - base.gravity(&q);
        let expect_g = -(jv.transpose() * base.gravity_vector()) * 2.0;
        assert!((dg - expect_g).amax() < 1e-7, "{dg} vs {expect_g}");
    }

    #[test]
    fn armature_error_scales_only_the_diagonal_motor_part() {
        let m = arm();
        let scaled = m.clone().with_armature_error(0.2).to_fixed::<3>().unwrap();
        let d = scaled.mass_matrix(&q()) - m.to_fixed::<3>().unwrap().mass_matrix(&q());
        let arm = m.armature();
        for i in 0..3 {
            for j in 0..3 {
                let want = if i == j { 0.2 * arm[i] } else { 0.0 };
                assert!(
                    (d[(i, j)] - want).abs() < 1e-12,
                    "M[{i}{j}] changed by {} (want {want})",
                    d[(i, j)]
                );
            }
        }
        assert!(
            arm.iter().all(|a| *a > 0.0),
            "the test needs motor inertia: {arm:?}"
        );
    }
}
