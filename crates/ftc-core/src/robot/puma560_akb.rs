//! Explicit PUMA 560 model of Armstrong, Khatib & Burdick (1986), joints 1-3, wrist locked at 0
//! (the paper's ref. [49]); angles in the AKB convention (SPEC section 1).

use nalgebra::{Matrix3, Matrix4, SVector, Vector3};
use serde::{Deserialize, Serialize};

use super::{DynamicsTerms, RobotModel};

/// The constants of AKB's tables (kg m^2 for I*, Im*; N m for g*), named as printed there.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)]
pub struct AkbConstants {
    pub I1: f64, pub I2: f64, pub I3: f64, pub I4: f64, pub I5: f64, pub I6: f64,
    pub I7: f64, pub I8: f64, pub I9: f64, pub I10: f64, pub I11: f64, pub I12: f64,
    pub I13: f64, pub I14: f64, pub I15: f64, pub I16: f64, pub I17: f64, pub I18: f64,
    pub I19: f64, pub I20: f64, pub I21: f64, pub I22: f64, pub I23: f64,
    pub Im1: f64, pub Im2: f64, pub Im3: f64, pub Im4: f64, pub Im5: f64, pub Im6: f64,
    pub g1: f64, pub g2: f64, pub g3: f64, pub g4: f64, pub g5: f64,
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

/// The 3-joint AKB PUMA 560: inertia with motor inertia, Coriolis/centrifugal vector, gravity.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Puma560Akb {
    pub constants: AkbConstants,
    /// Include motor (armature) inertia Im1..Im3 on the diagonal of M (AKB's model does).
    #[serde(default = "yes")]
    pub motor_inertia: bool,
}

fn yes() -> bool {
    true
}

impl Puma560Akb {
    pub fn new() -> Self {
        Self { constants: AkbConstants::default(), motor_inertia: true }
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
    /// AKB's closed form; sin/cos of q2+q3 and 2q2+q3 come from angle-sum identities so that
    /// one call costs two `sin_cos`.
    #[inline]
    fn dynamics(&self, q: &SVector<f64, 3>, qd: &SVector<f64, 3>) -> DynamicsTerms<3> {
        let k = &self.constants;
        let (s2, c2) = q[1].sin_cos();
        let (s3, c3) = q[2].sin_cos();
        let s23 = s2 * c3 + c2 * s3;
        let c23 = c2 * c3 - s2 * s3;
        let s223 = s2 * c23 + c2 * s23;
        let c223 = c2 * c23 - s2 * s23;
        let (im1, im2, im3) = if self.motor_inertia { (k.Im1, k.Im2, k.Im3) } else { (0.0, 0.0, 0.0) };

        let a11 = im1 + k.I1 + k.I3 * c2 * c2 + k.I7 * s23 * s23 + k.I10 * s23 * c23 + k.I11 * s2 * c2
            + k.I21 * s23 * s23
            + 2.0 * (k.I5 * c2 * s23 + k.I12 * c2 * c23 + k.I15 * s23 * s23 + k.I16 * c2 * s23 + k.I22 * s23 * c23);
        let a12 = k.I4 * s2 + k.I8 * c23 + k.I9 * c2 + k.I13 * s23 - k.I18 * c23;
        let a13 = k.I8 * c23 + k.I13 * s23 - k.I18 * c23;
        let a22 = im2 + k.I2 + k.I6 + 2.0 * (k.I5 * s3 + k.I12 * c3 + k.I15 + k.I16 * s3);
        let a23 = k.I5 * s3 + k.I6 + k.I12 * c3 + k.I16 * s3 + 2.0 * k.I15;
        let a33 = im3 + k.I6 + 2.0 * k.I15;
        let m = Matrix3::new(a11, a12, a13, a12, a22, a23, a13, a23, a33);

        let one_m2s23 = 1.0 - 2.0 * s23 * s23;
        let b112 = 2.0
            * (-k.I3 * s2 * c2 + k.I5 * c223 + k.I7 * s23 * c23 - k.I12 * s223 + 2.0 * k.I15 * s23 * c23
                + k.I16 * c223 + k.I21 * s23 * c23 + k.I22 * one_m2s23)
            + k.I10 * one_m2s23
            + k.I11 * (1.0 - 2.0 * s2 * s2);
        let b113 = 2.0
            * (k.I5 * c2 * c23 + k.I7 * s23 * c23 - k.I12 * c2 * s23 + 2.0 * k.I15 * s23 * c23
                + k.I16 * c2 * c23 + k.I21 * s23 * c23 + k.I22 * one_m2s23)
            + k.I10 * one_m2s23;
        let b123 = 2.0 * (-k.I8 * s23 + k.I13 * c23 + k.I18 * s23);
        let b223 = 2.0 * (-k.I12 * s3 + k.I5 * c3 + k.I16 * c3);
        let c12 = k.I4 * c2 - k.I8 * s23 - k.I9 * s2 + k.I13 * c23 + k.I18 * s23;
        let c13 = 0.5 * b123;
        let c21 = -0.5 * b112;
        let c23c = 0.5 * b223;
        let c31 = -0.5 * b113;
        let c32 = -c23c;
        let (w1, w2, w3) = (qd[0], qd[1], qd[2]);
        let cqd = Vector3::new(
            b112 * w1 * w2 + b113 * w1 * w3 + b123 * w2 * w3 + c12 * w2 * w2 + c13 * w3 * w3,
            b223 * w2 * w3 + c21 * w1 * w1 + c23c * w3 * w3,
            c31 * w1 * w1 + c32 * w2 * w2,
        );

        let g23 = k.g2 * s23 + k.g4 * c23 + k.g5 * s23;
        let g = Vector3::new(0.0, k.g1 * c2 + k.g3 * s2 + g23, g23);
        DynamicsTerms { m, cqd, g }
    }

    fn tool_position(&self, q: &SVector<f64, 3>) -> Vector3<f64> {
        let t = self.wrist_pose(q);
        Vector3::new(t[(0, 3)], t[(1, 3)], t[(2, 3)])
    }
}
