//! Small spatial-algebra types (Featherstone, *Rigid Body Dynamics Algorithms*,
//! ch. 2), each spatial vector kept as two `Vector3`s.
//!
//! Why not a crate: on crates.io there is no maintained spatial-algebra crate
//! with fixed-size, allocation-free motion/force/inertia types on current
//! nalgebra (the few that exist are unmaintained or wrap 6x6 matrices).
//! Why not `SMatrix<6, 6>`: a rigid-body inertia has 10 parameters and a
//! transform 12; the 6x6 forms multiply 36-entry blocks that are mostly
//! structure (zeros, skew matrices), so the split form does several times
//! fewer flops, which is where RNEA/CRBA spend their time.
//!
//! Conventions: a motion vector is (angular `w`, linear `v`), a force vector
//! (moment `n`, force `f`), both at the origin of the frame they are expressed
//! in. An [`Iso`] is the pose of a child frame in a parent frame: `rot` has the
//! child's axes as columns in parent coordinates, `trans` is the child's origin
//! in parent coordinates, so a point maps as `p_parent = rot * p_child + trans`.

use nalgebra::{Matrix3, Matrix4, Vector3};

/// Rigid transform (pose of a child frame in its parent frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Iso {
    /// The child's axes as columns, in parent coordinates.
    pub rot: Matrix3<f64>,
    /// The child's origin in parent coordinates (m).
    pub trans: Vector3<f64>,
}

impl Default for Iso {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Iso {
    /// The child frame is the parent frame.
    pub const IDENTITY: Iso = Iso {
        rot: Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        trans: Vector3::new(0.0, 0.0, 0.0),
    };

    /// From the rotation (columns: child axes in the parent) and the child's
    /// origin in the parent (m); `rot` is taken as given, not re-orthonormalised.
    pub fn new(rot: Matrix3<f64>, trans: Vector3<f64>) -> Self {
        Self { rot, trans }
    }

    /// Rotation by `a` (rad) about the x axis.
    pub fn rot_x(a: f64) -> Self {
        let (s, c) = a.sin_cos();
        Self::new(Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c), Vector3::zeros())
    }

    /// Rotation by `a` (rad) about the y axis.
    pub fn rot_y(a: f64) -> Self {
        let (s, c) = a.sin_cos();
        Self::new(Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c), Vector3::zeros())
    }

    /// Rotation by `a` (rad) about the z axis.
    pub fn rot_z(a: f64) -> Self {
        let (s, c) = a.sin_cos();
        Self::new(Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0), Vector3::zeros())
    }

    /// Translation by `(x, y, z)` (m), no rotation.
    pub fn translation(x: f64, y: f64, z: f64) -> Self {
        Self::new(Matrix3::identity(), Vector3::new(x, y, z))
    }

    /// URDF / ROS convention: `R = Rz(yaw) * Ry(pitch) * Rx(roll)`.
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        let r = Self::rot_z(rpy[2]).rot * Self::rot_y(rpy[1]).rot * Self::rot_x(rpy[0]).rot;
        Self::new(r, Vector3::from(xyz))
    }

    /// Inverse of [`Iso::from_xyz_rpy`]; yaw and roll are 0 and `atan2`-chosen at
    /// the pitch = ±π/2 singularity, which still reproduces the rotation.
    pub fn rpy(&self) -> [f64; 3] {
        let r = &self.rot;
        let pitch = (-r[(2, 0)]).atan2((r[(0, 0)].powi(2) + r[(1, 0)].powi(2)).sqrt());
        if r[(0, 0)].abs() < 1e-12 && r[(1, 0)].abs() < 1e-12 {
            [(r[(0, 1)]).atan2(r[(1, 1)]) * pitch.signum(), pitch, 0.0]
        } else {
            [r[(2, 1)].atan2(r[(2, 2)]), pitch, r[(1, 0)].atan2(r[(0, 0)])]
        }
    }

    /// `self * other`: pose of `other`'s child in `self`'s parent.
    #[inline(always)]
    pub fn compose(&self, other: &Iso) -> Iso {
        Iso { rot: self.rot * other.rot, trans: self.rot * other.trans + self.trans }
    }

    /// Pose of the parent in the child.
    pub fn inverse(&self) -> Iso {
        let rt = self.rot.transpose();
        Iso { rot: rt, trans: -(rt * self.trans) }
    }

    /// A point given in the child frame, in parent coordinates.
    #[inline(always)]
    pub fn transform_point(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rot * p + self.trans
    }

    /// The 4x4 homogeneous transform `[rot trans; 0 1]`.
    pub fn to_matrix4(&self) -> Matrix4<f64> {
        let mut m = Matrix4::identity();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rot);
        m.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.trans);
        m
    }

    /// Motion vector given in the parent frame, expressed in the child frame.
    #[inline(always)]
    pub fn motion_to_child(&self, m: &Motion) -> Motion {
        Motion { w: self.rot.tr_mul(&m.w), v: self.rot.tr_mul(&(m.v - self.trans.cross(&m.w))) }
    }

    /// Force vector given in the child frame, expressed in the parent frame.
    #[inline(always)]
    pub fn force_to_parent(&self, f: &Force) -> Force {
        let ff = self.rot * f.f;
        Force { n: self.rot * f.n + self.trans.cross(&ff), f: ff }
    }
}

/// Spatial motion vector (velocity or acceleration).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Motion {
    /// Angular part (rad/s, or rad/s² for an acceleration).
    pub w: Vector3<f64>,
    /// Linear part at the frame origin (m/s, or m/s²).
    pub v: Vector3<f64>,
}

/// Spatial force vector.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Force {
    /// Moment about the frame origin (N m).
    pub n: Vector3<f64>,
    /// Force (N).
    pub f: Vector3<f64>,
}

impl Force {
    /// No force and no moment.
    pub const ZERO: Force = Force { n: Vector3::new(0.0, 0.0, 0.0), f: Vector3::new(0.0, 0.0, 0.0) };

    /// The sum of two forces expressed in the same frame.
    #[inline(always)]
    pub fn add(&self, o: &Force) -> Force {
        Force { n: self.n + o.n, f: self.f + o.f }
    }
}

impl Motion {
    /// At rest.
    pub const ZERO: Motion = Motion { w: Vector3::new(0.0, 0.0, 0.0), v: Vector3::new(0.0, 0.0, 0.0) };

    /// Force cross product `self ×* f` (RBDA eq. 2.32).
    #[inline(always)]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force { n: self.w.cross(&f.n) + self.v.cross(&f.f), f: self.w.cross(&f.f) }
    }
}

/// Rigid-body spatial inertia about the frame origin: mass `m`, first moment
/// `h = m c` (c the centre of mass) and rotational inertia `ibar` about the
/// origin (`= I_c - m [c]x [c]x`, parallel-axis theorem).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia {
    /// Mass (kg).
    pub m: f64,
    /// First moment `m c` (kg m), `c` the centre of mass.
    pub h: Vector3<f64>,
    /// Rotational inertia about the frame origin (kg m²).
    pub ibar: Matrix3<f64>,
}

impl Default for Inertia {
    fn default() -> Self {
        Self::ZERO
    }
}

#[inline(always)]
fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

impl Inertia {
    /// No mass: a frame only.
    pub const ZERO: Inertia = Inertia { m: 0.0, h: Vector3::new(0.0, 0.0, 0.0), ibar: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0) };

    /// From mass, centre of mass and the inertia tensor about the centre of mass
    /// (all in the same frame).
    pub fn from_com(m: f64, c: Vector3<f64>, i_com: Matrix3<f64>) -> Self {
        let sc = skew(&c);
        Inertia { m, h: c * m, ibar: i_com - sc * sc * m }
    }

    /// Centre of mass (origin if massless).
    pub fn com(&self) -> Vector3<f64> {
        if self.m > 0.0 {
            self.h / self.m
        } else {
            Vector3::zeros()
        }
    }

    /// Inertia tensor about the centre of mass.
    pub fn i_com(&self) -> Matrix3<f64> {
        let c = self.com();
        let sc = skew(&c);
        self.ibar + sc * sc * self.m
    }

    /// Two bodies rigidly joined (both expressed in the same frame).
    #[inline(always)]
    pub fn add(&self, o: &Inertia) -> Inertia {
        Inertia { m: self.m + o.m, h: self.h + o.h, ibar: self.ibar + o.ibar }
    }

    /// `I * v` (momentum of a body moving with spatial velocity `v`).
    #[inline(always)]
    pub fn mul_motion(&self, v: &Motion) -> Force {
        Force { n: self.ibar * v.w + self.h.cross(&v.v), f: v.v * self.m - self.h.cross(&v.w) }
    }

    /// The same inertia expressed in the parent frame of `x` (`X^* I X^{-1}`):
    /// rotate (`h_r = R h`, `ibar_r = R ibar R^T`), then move the origin by
    /// `p = x.trans`: `ibar' = ibar_r - [p]x [h_r]x - [h']x [p]x` with
    /// `h' = h_r + m p`. Expanding `[a]x [b]x = b a^T - (a.b) 1` gives the
    /// symmetric form used here:
    /// `ibar' = ibar_r + (2 p.h_r + m p.p) 1 - (h_r p^T + p h_r^T) - m p p^T`.
    #[inline(always)]
    pub fn to_parent(&self, x: &Iso) -> Inertia {
        let r = &x.rot;
        let p = x.trans;
        let hr = r * self.h;
        let ri = r * self.ibar;
        let d = 2.0 * p.dot(&hr) + self.m * p.dot(&p);
        let mp = p * self.m;
        let mut ibar = Matrix3::zeros();
        for i in 0..3 {
            for j in i..3 {
                let rot = ri.row(i).dot(&r.row(j));
                let v = rot - hr[i] * p[j] - p[i] * hr[j] - mp[i] * p[j] + if i == j { d } else { 0.0 };
                ibar[(i, j)] = v;
                ibar[(j, i)] = v;
            }
        }
        Inertia { m: self.m, h: hr + mp, ibar }
    }
}
