//! Any serial arm from the rigid-body engine (`ftc-dynamics`: DH tables, URDF, built-ins)
//! as a plant and nominal model of the loop.

use ftc_dynamics::{FixedModel, Model, ModelError};
use nalgebra::{SVector, Vector3};

use super::{DynamicsTerms, MismatchedModel, RobotModel};

/// A fixed-size rigid-body model; the tracked point is the origin of the last link's frame.
#[derive(Clone, Debug)]
pub struct RigidBodyArm<const N: usize> {
    model: FixedModel<N>,
    qlim: [Option<[f64; 2]>; N],
}

impl<const N: usize> RigidBodyArm<N> {
    /// The engine's fixed-size form of `model`, keeping its joint ranges; errs unless `model`
    /// has exactly N joints.
    pub fn new(model: &Model) -> Result<Self, ModelError> {
        let fixed = model.to_fixed::<N>()?;
        Ok(Self { model: fixed, qlim: std::array::from_fn(|i| model.joints()[i].qlim) })
    }

    /// The engine's model.
    pub fn model(&self) -> &FixedModel<N> {
        &self.model
    }
}

impl<const N: usize> RobotModel<N> for RigidBodyArm<N> {
    #[inline]
    fn dynamics(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> DynamicsTerms<N> {
        DynamicsTerms { m: self.model.mass_matrix(q), bias: self.model.bias(q, qd) }
    }

    fn gravity(&self, q: &SVector<f64, N>) -> SVector<f64, N> {
        self.model.gravity(q)
    }

    fn joint_limits(&self) -> [Option<[f64; 2]>; N] {
        self.qlim
    }

    fn tool_position(&self, q: &SVector<f64, N>) -> Vector3<f64> {
        let t = self.model.end_effector_pose(q);
        Vector3::new(t[(0, 3)], t[(1, 3)], t[(2, 3)])
    }
}

impl<const N: usize> MismatchedModel for RigidBodyArm<N> {
    fn mismatched(&self, armature_error: f64, payload: f64) -> Result<Self, super::MismatchError> {
        Ok(Self { model: self.model.with_armature_error(armature_error).with_payload(payload), qlim: self.qlim })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::Puma560Akb;

    /// The engine's `puma560-akb` (AKB's link table) against the explicit closed form: the
    /// same functional form, so the kinematics agree exactly; the dynamics only to the
    /// precision of AKB's printed constants (see ftc-dynamics' reference_armstrong test).
    #[test]
    fn engine_and_closed_form_agree_on_the_wrist_centre() {
        let wrist_locked = ftc_dynamics::builtin("puma560-akb").unwrap().lock(&[(3, 0.0), (4, 0.0), (5, 0.0)]).unwrap();
        let arm = RigidBodyArm::<3>::new(&wrist_locked).unwrap();
        let akb = Puma560Akb::new();
        for k in 0..50 {
            let a = k as f64 * 0.37;
            let q = SVector::<f64, 3>::new(a.sin(), 1.3 * a.cos(), -0.7 * a.sin());
            let (p, r) = (arm.tool_position(&q), akb.tool_position(&q));
            assert!((p - r).amax() < 1e-12, "{p} vs {r}");
            let d = arm.dynamics(&q, &SVector::zeros());
            let g = akb.gravity(&q);
            assert!((d.bias - g).amax() < 0.01 * g.amax().max(1.0), "gravity {} vs {g}", d.bias);
        }
    }
}
