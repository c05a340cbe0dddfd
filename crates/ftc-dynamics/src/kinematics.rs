//! Forward kinematics and the geometric Jacobian: where the tool is, and the
//! independent route (Σ Jᵀ I J) the tests check the mass matrix against.
//!
//! Poses compose outward from the world (base) frame:
//! `T_i = T_{i-1} * tree_i * J(q_i + offset_i)`. The Jacobian of a point `p`
//! fixed on link `k` has, for each joint `j <= k` with world axis `z_j` through
//! `o_j`, the column `[z_j x (p - o_j); z_j]` (revolute) or `[z_j; 0]`
//! (prismatic): linear part first, world frame, zero columns for `j > k`.
//!
//! Link indices are 0-based joint indices: link `k` is the link moved by joint
//! `k`, and points on it are given in its link frame (DH frame k+1 in the
//! 1-based DH numbering, or the URDF child link of joint k).

use nalgebra::{DMatrix, DVector, Matrix4, SMatrix, SVector, Vector3};

use crate::data::Data;
use crate::model::{Body, FixedModel, JointKind, Model};
use crate::spatial::Iso;

/// World pose of every body frame.
#[inline(always)]
fn world_poses(bodies: &[Body], q: &[f64], poses: &mut [Iso]) {
    let mut t = Iso::IDENTITY;
    for ((p, b), &qi) in poses.iter_mut().zip(bodies).zip(q) {
        t = t.compose(&b.joint_transform(qi));
        *p = t;
    }
}

#[inline(always)]
fn pose_of_body(bodies: &[Body], q: &[f64], k: usize) -> Iso {
    let mut t = Iso::IDENTITY;
    for (b, &qi) in bodies[..=k].iter().zip(q) {
        t = t.compose(&b.joint_transform(qi));
    }
    t
}

/// Fills `jac` (6 x n, column-major slice) for a world point on body `link`.
#[inline(always)]
fn jacobian_core(bodies: &[Body], poses: &[Iso], link: usize, p: &Vector3<f64>, jac: &mut [f64]) {
    jac.iter_mut().for_each(|x| *x = 0.0);
    for j in 0..=link {
        let z = poses[j].rot.column(2).into_owned();
        let col = &mut jac[6 * j..6 * j + 6];
        match bodies[j].kind {
            JointKind::Revolute => {
                let lin = z.cross(&(p - poses[j].trans));
                col[..3].copy_from_slice(lin.as_slice());
                col[3..].copy_from_slice(z.as_slice());
            }
            JointKind::Prismatic => col[..3].copy_from_slice(z.as_slice()),
        }
    }
}

fn check_link(link: usize, n: usize) {
    assert!(link < n, "link index {link} out of range: the model has {n} moving links (0-based)");
}

impl<const N: usize> FixedModel<N> {
    /// Pose of the end-effector frame (DH frame N plus tool) in the world frame.
    pub fn end_effector_pose(&self, q: &SVector<f64, N>) -> Matrix4<f64> {
        pose_of_body(&self.bodies, q.as_slice(), N - 1).compose(&self.ee).to_matrix4()
    }

    /// Pose of link `link`'s frame (0-based) in the world frame.
    pub fn link_pose(&self, q: &SVector<f64, N>, link: usize) -> Matrix4<f64> {
        check_link(link, N);
        pose_of_body(&self.bodies, q.as_slice(), link).compose(&self.to_link[link]).to_matrix4()
    }

    /// World position of `point` (given in link `link`'s frame).
    pub fn point_position(&self, q: &SVector<f64, N>, link: usize, point: &Vector3<f64>) -> Vector3<f64> {
        check_link(link, N);
        pose_of_body(&self.bodies, q.as_slice(), link).compose(&self.to_link[link]).transform_point(point)
    }

    /// Geometric Jacobian (6 x N, linear rows first, world frame) of `point`
    /// fixed on link `link`.
    pub fn jacobian(&self, q: &SVector<f64, N>, link: usize, point: &Vector3<f64>) -> SMatrix<f64, 6, N> {
        check_link(link, N);
        let mut poses = [Iso::IDENTITY; N];
        world_poses(&self.bodies, q.as_slice(), &mut poses);
        let p = poses[link].compose(&self.to_link[link]).transform_point(point);
        let mut jac = SMatrix::<f64, 6, N>::zeros();
        jacobian_core(&self.bodies, &poses, link, &p, jac.as_mut_slice());
        jac
    }
}

impl Model {
    /// See [`FixedModel::end_effector_pose`].
    pub fn end_effector_pose(&self, q: &DVector<f64>) -> Matrix4<f64> {
        self.check_len("q", q);
        pose_of_body(&self.bodies, q.as_slice(), self.dof() - 1).compose(&self.ee).to_matrix4()
    }

    /// See [`FixedModel::link_pose`].
    pub fn link_pose(&self, q: &DVector<f64>, link: usize) -> Matrix4<f64> {
        self.check_len("q", q);
        check_link(link, self.dof());
        pose_of_body(&self.bodies, q.as_slice(), link).compose(&self.to_link[link]).to_matrix4()
    }

    /// See [`FixedModel::point_position`].
    pub fn point_position(&self, q: &DVector<f64>, link: usize, point: &Vector3<f64>) -> Vector3<f64> {
        self.check_len("q", q);
        check_link(link, self.dof());
        pose_of_body(&self.bodies, q.as_slice(), link).compose(&self.to_link[link]).transform_point(point)
    }

    /// Geometric Jacobian into `data` (6 x n; see [`FixedModel::jacobian`]).
    pub fn jacobian<'d>(&self, data: &'d mut Data, q: &DVector<f64>, link: usize, point: &Vector3<f64>) -> &'d DMatrix<f64> {
        self.check_len("q", q);
        check_link(link, self.dof());
        data.check(self);
        world_poses(&self.bodies, q.as_slice(), &mut data.xs);
        let p = data.xs[link].compose(&self.to_link[link]).transform_point(point);
        jacobian_core(&self.bodies, &data.xs, link, &p, data.jac.as_mut_slice());
        &data.jac
    }
}
