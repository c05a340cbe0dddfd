//! Explicit PUMA 560 model of Armstrong, Khatib & Burdick (1986), joints 1-3, wrist locked at 0
//! (the paper's ref. \[49\]); angles in the AKB convention (SPEC section 1).

use nalgebra::{Matrix3, Matrix4, SVector, Vector3};
use serde::{Deserialize, Serialize};

use super::{DynamicsTerms, RobotModel};
use crate::lanes::{F64x4, Real};

/// The constants of AKB's tables (kg m^2 for I*, Im*; N m for g*), named as printed there.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)]
pub struct AkbConstants {
    /// Inertial constant I1, kg m^2; enters M11.
    pub I1: f64,
    /// Inertial constant I2, kg m^2; enters M22.
    pub I2: f64,
    /// Inertial constant I3, kg m^2; enters M11 and C q'.
    pub I3: f64,
    /// Inertial constant I4, kg m^2; enters M12 and C q'.
    pub I4: f64,
    /// Inertial constant I5, kg m^2; enters M11, M22, M23 and C q' (with I16).
    pub I5: f64,
    /// Inertial constant I6, kg m^2; enters M22, M23, M33.
    pub I6: f64,
    /// Inertial constant I7, kg m^2; enters M11 and C q' (with I15, I21).
    pub I7: f64,
    /// Inertial constant I8, kg m^2; enters M12, M13 and C q' (with I18).
    pub I8: f64,
    /// Inertial constant I9, kg m^2; enters M12 and C q'.
    pub I9: f64,
    /// Inertial constant I10, kg m^2; enters M11 and C q' (with I22).
    pub I10: f64,
    /// Inertial constant I11, kg m^2; enters M11 and C q'.
    pub I11: f64,
    /// Inertial constant I12, kg m^2; enters M11, M22, M23 and C q'.
    pub I12: f64,
    /// Inertial constant I13, kg m^2; enters M12, M13 and C q'.
    pub I13: f64,
    /// Inertial constant I14, kg m^2; not used by the 3-joint model (wrist locked).
    pub I14: f64,
    /// Inertial constant I15, kg m^2; enters M11, M22, M23, M33 and C q'.
    pub I15: f64,
    /// Inertial constant I16, kg m^2; enters M11, M22, M23 and C q' (with I5).
    pub I16: f64,
    /// Inertial constant I17, kg m^2; not used by the 3-joint model (wrist locked).
    pub I17: f64,
    /// Inertial constant I18, kg m^2; enters M12, M13 and C q' (with I8).
    pub I18: f64,
    /// Inertial constant I19, kg m^2; not used by the 3-joint model (wrist locked).
    pub I19: f64,
    /// Inertial constant I20, kg m^2; not used by the 3-joint model (wrist locked).
    pub I20: f64,
    /// Inertial constant I21, kg m^2; enters M11 and C q' (with I7, I15).
    pub I21: f64,
    /// Inertial constant I22, kg m^2; enters M11 and C q' (with I10).
    pub I22: f64,
    /// Inertial constant I23, kg m^2; not used by the 3-joint model (wrist locked).
    pub I23: f64,
    /// Motor (armature) inertia of joint 1 reflected to the joint, kg m^2; added to M11.
    pub Im1: f64,
    /// Motor (armature) inertia of joint 2 reflected to the joint, kg m^2; added to M22.
    pub Im2: f64,
    /// Motor (armature) inertia of joint 3 reflected to the joint, kg m^2; added to M33.
    pub Im3: f64,
    /// Motor (armature) inertia of joint 4, kg m^2; not used by the 3-joint model (wrist locked).
    pub Im4: f64,
    /// Motor (armature) inertia of joint 5, kg m^2; not used by the 3-joint model (wrist locked).
    pub Im5: f64,
    /// Motor (armature) inertia of joint 6, kg m^2; not used by the 3-joint model (wrist locked).
    pub Im6: f64,
    /// Gravitational constant g1, N m; enters G2 (times cos q2).
    pub g1: f64,
    /// Gravitational constant g2, N m; enters G2 and G3 (times sin(q2 + q3), with g5).
    pub g2: f64,
    /// Gravitational constant g3, N m; enters G2 (times sin q2).
    pub g3: f64,
    /// Gravitational constant g4, N m; enters G2 and G3 (times cos(q2 + q3)).
    pub g4: f64,
    /// Gravitational constant g5, N m; enters G2 and G3 (times sin(q2 + q3), with g2).
    pub g5: f64,
}

impl Default for AkbConstants {
    fn default() -> Self {
        Self {
            I1: 1.43, I2: 1.75, I3: 1.38, I4: 0.69, I5: 0.372, I6: 0.333, I7: 0.298,
            I8: -0.134, I9: 0.0238, I10: -0.0213, I11: -0.0142, I12: -0.011, I13: -0.00379,
            I14: 0.00164, I15: 0.00125, I16: 0.00124, I17: 0.000642, I18: 0.000431,
            I19: 0.0003, I20: -0.000202, I21: -0.0001, I22: -5.8e-05, I23: 4e-05,
            Im1: 1.14, Im2: 4.71, Im3: 0.827, Im4: 0.2, Im5: 0.179, Im6: 0.193,
            g1: -37.2, g2: -8.44, g3: 1.02, g4: 0.249, g5: -0.0282,
        }
    }
}

/// Modified-DH link geometry of `mdl_puma560akb` (m), used for the wrist-centre kinematics.
const D2: f64 = 0.2435;
const D3: f64 = -0.0934;
const A2: f64 = 0.4318;
const A3: f64 = -0.0203;
const D4: f64 = 0.4331;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// The PUMA 560's standard joint ranges in AKB angles. Source: the Robotics Toolbox `Puma560`
/// qlim (deg: J1 +-160, J2 -45..225, J3 -225..45; `shared/reference/README.md`, the engine's
/// `puma560` built-in), moved by `q_akb = q_rtb + (0, pi, pi)` (SPEC section 1); joint 2's
/// range is then taken 2 pi lower, [-225, 45] deg, the copy that holds AKB's home pose q = 0
/// (a 270 deg range has one copy of each pose, and an encoder zeroed there reads near 0).
pub const PUMA560_QLIM_AKB: [[f64; 2]; 3] = [[-160.0 * DEG, 160.0 * DEG], [-225.0 * DEG, 45.0 * DEG], [-45.0 * DEG, 225.0 * DEG]];

/// The 3-joint AKB PUMA 560: inertia with motor inertia, Coriolis/centrifugal vector, gravity.
#[derive(Clone, Debug, PartialEq)]
pub struct Puma560Akb {
    constants: AkbConstants,
    motor_inertia: bool,
    k: Coefficients,
}

impl Default for Puma560Akb {
    fn default() -> Self {
        Self::new()
    }
}

/// AKB's expressions regrouped per trigonometric basis function, summed once at construction
/// (the simulation evaluates the model about 1.6 million times per 40 s run).
#[derive(Clone, Debug, PartialEq)]
struct Coefficients {
    a11_0: f64, a11_c2c2: f64, a11_s23s23: f64, a11_s23c23: f64, a11_s2c2: f64, a11_c2s23: f64, a11_c2c23: f64,
    a12_s2: f64, a12_c23: f64, a12_c2: f64, a12_s23: f64,
    a22_0: f64, a22_s3: f64, a22_c3: f64,
    a23_0: f64, a23_s3: f64, a23_c3: f64,
    a33: f64,
    b_s2c2: f64, b_c223: f64, b_s223: f64, b_s23c23: f64, b_cos2: f64, b_c2c23: f64, b_c2s23: f64, i11: f64,
    b123_s23: f64, b123_c23: f64, b223_s3: f64, b223_c3: f64, c12_c2: f64, c12_s2: f64,
    g1: f64, g3: f64, g_s23: f64, g4: f64,
}

impl Coefficients {
    fn new(k: &AkbConstants, motor_inertia: bool) -> Self {
        let (im1, im2, im3) = if motor_inertia { (k.Im1, k.Im2, k.Im3) } else { (0.0, 0.0, 0.0) };
        Self {
            a11_0: im1 + k.I1,
            a11_c2c2: k.I3,
            a11_s23s23: k.I7 + k.I21 + 2.0 * k.I15,
            a11_s23c23: k.I10 + 2.0 * k.I22,
            a11_s2c2: k.I11,
            a11_c2s23: 2.0 * (k.I5 + k.I16),
            a11_c2c23: 2.0 * k.I12,
            a12_s2: k.I4,
            a12_c23: k.I8 - k.I18,
            a12_c2: k.I9,
            a12_s23: k.I13,
            a22_0: im2 + k.I2 + k.I6 + 2.0 * k.I15,
            a22_s3: 2.0 * (k.I5 + k.I16),
            a22_c3: 2.0 * k.I12,
            a23_0: k.I6 + 2.0 * k.I15,
            a23_s3: k.I5 + k.I16,
            a23_c3: k.I12,
            a33: im3 + k.I6 + 2.0 * k.I15,
            b_s2c2: -2.0 * k.I3,
            b_c223: 2.0 * (k.I5 + k.I16),
            b_s223: -2.0 * k.I12,
            b_s23c23: 2.0 * (k.I7 + 2.0 * k.I15 + k.I21),
            b_cos2: 2.0 * k.I22 + k.I10,
            b_c2c23: 2.0 * (k.I5 + k.I16),
            b_c2s23: -2.0 * k.I12,
            i11: k.I11,
            b123_s23: 2.0 * (k.I18 - k.I8),
            b123_c23: 2.0 * k.I13,
            b223_s3: -2.0 * k.I12,
            b223_c3: 2.0 * (k.I5 + k.I16),
            c12_c2: k.I4,
            c12_s2: -k.I9,
            g1: k.g1,
            g3: k.g3,
            g_s23: k.g2 + k.g5,
            g4: k.g4,
        }
    }
}

impl Puma560Akb {
    /// AKB's printed constants with motor inertia: the paper's model (SPEC section 1).
    pub fn new() -> Self {
        Self::with_constants(AkbConstants::default(), true)
    }

    /// AKB's model with other constants; `motor_inertia` adds Im1..Im3 to the diagonal of M.
    pub fn with_constants(constants: AkbConstants, motor_inertia: bool) -> Self {
        let k = Coefficients::new(&constants, motor_inertia);
        Self { constants, motor_inertia, k }
    }

    /// The constants the model was built from.
    pub fn constants(&self) -> &AkbConstants {
        &self.constants
    }

    /// Whether Im1..Im3 are on the diagonal of M.
    pub fn has_motor_inertia(&self) -> bool {
        self.motor_inertia
    }

    /// AKB's closed form (the reference README lists the expressions): M, C q' and G. sin/cos
    /// of q2+q3 and 2q2+q3 come from angle-sum identities so that one call costs two `sin_cos`.
    #[inline]
    pub fn terms(&self, q: &SVector<f64, 3>, qd: &SVector<f64, 3>) -> (Matrix3<f64>, Vector3<f64>, Vector3<f64>) {
        let (m, cqd, g) = self.terms_in([q[0], q[1], q[2]], [qd[0], qd[1], qd[2]]);
        (Matrix3::from_fn(|i, j| m[i][j]), Vector3::from(cqd), Vector3::from(g))
    }

    /// [`Puma560Akb::terms`] in any [`Real`]: f64, or four states in lanes (M row-major).
    #[inline(always)]
    #[allow(clippy::type_complexity)]
    fn terms_in<T: Real>(&self, q: [T; 3], qd: [T; 3]) -> ([[T; 3]; 3], [T; 3], [T; 3]) {
        let k = &self.k;
        let c = T::splat;
        let (s2, c2) = q[1].sin_cos();
        let (s3, c3) = q[2].sin_cos();
        let s23 = s2 * c3 + c2 * s3;
        let c23 = c2 * c3 - s2 * s3;
        let s223 = s2 * c23 + c2 * s23;
        let c223 = c2 * c23 - s2 * s23;
        let (s2c2, s23c23, c2s23, c2c23) = (s2 * c2, s23 * c23, c2 * s23, c2 * c23);
        let cos2_23 = c(1.0) - c(2.0) * s23 * s23;

        let a11 = c(k.a11_0) + c(k.a11_c2c2) * c2 * c2 + c(k.a11_s23s23) * s23 * s23 + c(k.a11_s23c23) * s23c23 + c(k.a11_s2c2) * s2c2
            + c(k.a11_c2s23) * c2s23 + c(k.a11_c2c23) * c2c23;
        let a13 = c(k.a12_c23) * c23 + c(k.a12_s23) * s23;
        let a12 = a13 + c(k.a12_s2) * s2 + c(k.a12_c2) * c2;
        let a22 = c(k.a22_0) + c(k.a22_s3) * s3 + c(k.a22_c3) * c3;
        let a23 = c(k.a23_0) + c(k.a23_s3) * s3 + c(k.a23_c3) * c3;
        let m = [[a11, a12, a13], [a12, a22, a23], [a13, a23, c(k.a33)]];

        let common = c(k.b_s23c23) * s23c23 + c(k.b_cos2) * cos2_23;
        let b112 = common + c(k.b_s2c2) * s2c2 + c(k.b_c223) * c223 + c(k.b_s223) * s223 + c(k.i11) * (c(1.0) - c(2.0) * s2 * s2);
        let b113 = common + c(k.b_c2c23) * c2c23 + c(k.b_c2s23) * c2s23;
        let b123 = c(k.b123_s23) * s23 + c(k.b123_c23) * c23;
        let b223 = c(k.b223_s3) * s3 + c(k.b223_c3) * c3;
        let c12 = c(k.c12_c2) * c2 + c(k.c12_s2) * s2 + c(0.5) * b123;
        let (w1, w2, w3) = (qd[0], qd[1], qd[2]);
        // c13 = b123/2, c21 = -b112/2, c23 = b223/2, c31 = -b113/2, c32 = -c23.
        let cqd = [
            b112 * w1 * w2 + b113 * w1 * w3 + b123 * w2 * w3 + c12 * w2 * w2 + c(0.5) * b123 * w3 * w3,
            b223 * w2 * w3 - c(0.5) * b112 * w1 * w1 + c(0.5) * b223 * w3 * w3,
            c(-0.5) * b113 * w1 * w1 - c(0.5) * b223 * w2 * w2,
        ];

        let g23 = c(k.g_s23) * s23 + c(k.g4) * c23;
        let g = [c(0.0), c(k.g1) * c2 + c(k.g3) * s2 + g23, g23];
        (m, cqd, g)
    }

    /// Pose of MDH frame 6 (the wrist centre, wrist joints at 0) in the shoulder base frame.
    pub fn wrist_pose(&self, q: &SVector<f64, 3>) -> Matrix4<f64> {
        let link = |alpha: f64, a: f64, theta: f64, d: f64| {
            let (sa, ca) = alpha.sin_cos();
            let (st, ct) = theta.sin_cos();
            Matrix4::new(
                ct, -st, 0.0, a,
                st * ca, ct * ca, -sa, -sa * d,
                st * sa, ct * sa, ca, ca * d,
                0.0, 0.0, 0.0, 1.0,
            )
        };
        use std::f64::consts::FRAC_PI_2;
        link(0.0, 0.0, q[0], 0.0)
            * link(-FRAC_PI_2, 0.0, q[1], D2)
            * link(0.0, A2, q[2], D3)
            * link(FRAC_PI_2, A3, 0.0, D4)
            * link(-FRAC_PI_2, 0.0, 0.0, 0.0)
            * link(FRAC_PI_2, 0.0, 0.0, 0.0)
    }
}

impl RobotModel<3> for Puma560Akb {
    #[inline]
    fn dynamics(&self, q: &SVector<f64, 3>, qd: &SVector<f64, 3>) -> DynamicsTerms<3> {
        let (m, cqd, g) = self.terms(q, qd);
        DynamicsTerms { m, bias: cqd + g }
    }

    fn gravity(&self, q: &SVector<f64, 3>) -> SVector<f64, 3> {
        self.terms(q, &SVector::zeros()).2
    }

    fn lanes_alike(models: &[&Self]) -> bool {
        models.iter().all(|m| *m == models[0])
    }

    #[inline]
    fn dynamics_lanes(&self, q: &[F64x4; 3], qd: &[F64x4; 3]) -> ([[F64x4; 3]; 3], [F64x4; 3]) {
        let (m, cqd, g) = self.terms_in(*q, *qd);
        (m, std::array::from_fn(|i| cqd[i] + g[i]))
    }

    fn coriolis(&self, q: &SVector<f64, 3>, qd: &SVector<f64, 3>) -> SVector<f64, 3> {
        self.terms(q, qd).1
    }

    /// [`PUMA560_QLIM_AKB`] on every joint.
    fn joint_limits(&self) -> [Option<[f64; 2]>; 3] {
        PUMA560_QLIM_AKB.map(Some)
    }

    /// Origin of MDH frame 4 (= frames 5, 6 with the wrist at 0), composed by hand from the
    /// chain of [`Puma560Akb::wrist_pose`]; the test checks the two agree.
    fn tool_position(&self, q: &SVector<f64, 3>) -> Vector3<f64> {
        let (s1, c1) = q[0].sin_cos();
        let (s2, c2) = q[1].sin_cos();
        let (s3, c3) = q[2].sin_cos();
        // In frame 2: frame 3 at (A2, 0, D3), then (A3, -D4, 0) rotated by q3.
        let (px, py, pz) = (A2 + c3 * A3 + s3 * D4, s3 * A3 - c3 * D4, D3);
        // Frame 2 in frame 1: Rx(-pi/2) Rz(q2), offset D2 along y1.
        let (x1, y1, z1) = (c2 * px - s2 * py, pz + D2, -(s2 * px + c2 * py));
        Vector3::new(c1 * x1 - s1 * y1, s1 * x1 + c1 * y1, z1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_form_wrist_centre_matches_the_dh_chain() {
        let r = Puma560Akb::new();
        for k in 0..200 {
            let a = k as f64 * 0.731;
            let q = Vector3::new(3.0 * a.sin(), 2.0 * (1.3 * a).cos(), 2.5 * (0.7 * a).sin());
            let t = r.wrist_pose(&q);
            let p = r.tool_position(&q);
            for i in 0..3 {
                assert!((p[i] - t[(i, 3)]).abs() < 1e-14, "q {q}: {p} vs {t}");
            }
        }
    }
}

impl super::MismatchedModel for Puma560Akb {
    /// Motor inertia scales exactly (Im1..Im3 enter only M's diagonal); a payload has no place
    /// in AKB's closed-form constants.
    fn mismatched(&self, armature_error: f64, payload: f64) -> Result<Self, super::MismatchError> {
        if payload != 0.0 {
            return Err(super::MismatchError {
                field: "plant.payload",
                value: payload,
                allowed: "the closed-form puma560-akb cannot carry a payload (its constants are AKB's fit); use robot.builtin = \"puma560-akb-links\" with the wrist locked, the same arm from AKB's link table".into(),
            });
        }
        if armature_error != 0.0 && !self.motor_inertia {
            return Err(super::MismatchError { field: "plant.armature_error", value: armature_error, allowed: "this puma560-akb has no motor inertia to scale".into() });
        }
        let mut k = self.constants.clone();
        let f = 1.0 + armature_error;
        (k.Im1, k.Im2, k.Im3) = (k.Im1 * f, k.Im2 * f, k.Im3 * f);
        Ok(Self::with_constants(k, self.motor_inertia))
    }
}
