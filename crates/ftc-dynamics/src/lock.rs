//! Locking joints: a model with fewer degrees of freedom, the locked links
//! merged into the ones they ride on. Kept apart from the model itself so the
//! model stays a leaf below every algorithm (a locked joint's pose is the
//! body's own joint transform, nothing from kinematics).

use crate::error::ModelError;
use crate::model::Model;
use crate::spatial::Iso;

impl Model {
    /// Fixes the given joints (0-based index, joint value) and merges each
    /// locked link into its parent (mass, first moment and inertia summed in
    /// the parent's frame: the parallel-axis theorem). Links locked before any
    /// moving joint become part of the fixed base and drop out. The motors of
    /// locked joints drop out too, and the end-effector frame is kept.
    pub fn lock(&self, locked: &[(usize, f64)]) -> Result<Model, ModelError> {
        let n = self.dof();
        let mut value = vec![None; n];
        for &(index, v) in locked {
            if index >= n {
                return Err(ModelError::LockIndex { index, dof: n });
            }
            if !v.is_finite() {
                return Err(ModelError::LockValue { index, value: v });
            }
            if value[index].replace(v).is_some() {
                return Err(ModelError::LockDuplicate { index });
            }
        }
        if value.iter().all(Option::is_some) {
            return Err(ModelError::LockAll { dof: n });
        }
        let mut out = Model { name: self.name.clone(), bodies: vec![], to_link: vec![], ee: self.ee, gravity: self.gravity, joints: vec![] };
        // Pose of the current (possibly locked) body frame in the last kept body frame.
        let mut acc = Iso::IDENTITY;
        for (i, b) in self.bodies.iter().enumerate() {
            match value[i] {
                Some(v) => {
                    acc = acc.compose(&b.joint_transform(v));
                    if let Some(parent) = out.bodies.last_mut() {
                        parent.inertia = parent.inertia.add(&b.inertia.to_parent(&acc));
                    }
                }
                None => {
                    let mut nb = *b;
                    nb.tree = acc.compose(&b.tree);
                    out.bodies.push(nb);
                    out.to_link.push(self.to_link[i]);
                    out.joints.push(self.joints[i].clone());
                    acc = Iso::IDENTITY;
                }
            }
        }
        out.ee = acc.compose(&self.ee);
        Ok(out)
    }
}
