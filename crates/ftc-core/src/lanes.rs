//! Sweep cases computed side by side: four cases' plants in the four lanes of one SIMD vector
//! (`wide::f64x4`), so one instruction stream integrates four plants. Each lane is bit for bit
//! the scalar computation: IEEE 754 rounds +, -, * and / the same in a lane as alone, nothing
//! is fused (no FMA), signs flip by the sign bit, and `sin_cos` is the scalar libm's, lane by
//! lane.

use std::ops::{Add, Div, Mul, Sub};

use nalgebra::SVector;

/// Cases per lockstep group.
pub const LANES: usize = 4;

/// Four f64 lanes.
pub type F64x4 = wide::f64x4;

/// What the plant's arithmetic needs of a number: f64 itself, or four of them in lanes.
pub trait Real: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> {
    /// `x` in every lane.
    fn splat(x: f64) -> Self;
    /// `-x`, the sign bit flipped (so -0 stays distinct from 0, as in scalar code).
    fn neg(self) -> Self;
    /// `(sin x, cos x)`, lane by lane by the scalar libm, so that lanes round as scalar code.
    fn sin_cos(self) -> (Self, Self);
}

impl Real for f64 {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn neg(self) -> Self {
        -self
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        f64::sin_cos(self)
    }
}

impl Real for F64x4 {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        F64x4::splat(x)
    }
    #[inline(always)]
    fn neg(self) -> Self {
        // wide's Neg is 0 - x, which turns -0 into +0.
        self ^ F64x4::splat(-0.0)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let a = self.to_array();
        let r: [(f64, f64); LANES] = std::array::from_fn(|l| a[l].sin_cos());
        (F64x4::from(r.map(|x| x.0)), F64x4::from(r.map(|x| x.1)))
    }
}

/// Lane `l` of each element.
#[inline(always)]
pub fn lane<const N: usize>(v: &[F64x4; N], l: usize) -> SVector<f64, N> {
    SVector::from_fn(|i, _| v[i].as_array_ref()[l])
}

/// Packs one vector per lane.
#[inline(always)]
pub fn pack<const N: usize>(f: impl Fn(usize) -> SVector<f64, N>) -> [F64x4; N] {
    let v: [SVector<f64, N>; LANES] = std::array::from_fn(f);
    std::array::from_fn(|i| F64x4::from(std::array::from_fn::<f64, LANES, _>(|l| v[l][i])))
}

/// `M^-1 b` for a 3x3 M as nalgebra's `try_inverse` then `inv * b` compute it (cofactors over
/// the determinant, then the product column by column), so each lane equals
/// [`crate::robot::DynamicsTerms::solve_mass`] bit for bit; `m` is row-major. Also returns the
/// determinant: where a lane's is zero nalgebra gives None, and that lane here is meaningless.
#[inline(always)]
pub fn inverse_times_3<T: Real>(m: &[[T; 3]; 3], b: &[T; 3]) -> ([T; 3], T) {
    let [[m11, m12, m13], [m21, m22, m23], [m31, m32, m33]] = *m;
    let minor_m12_m23 = m22 * m33 - m32 * m23;
    let minor_m11_m23 = m21 * m33 - m31 * m23;
    let minor_m11_m22 = m21 * m32 - m31 * m22;
    let det = m11 * minor_m12_m23 - m12 * minor_m11_m23 + m13 * minor_m11_m22;
    let inv = [
        [minor_m12_m23 / det, (m13 * m32 - m33 * m12) / det, (m12 * m23 - m22 * m13) / det],
        [minor_m11_m23.neg() / det, (m11 * m33 - m31 * m13) / det, (m13 * m21 - m23 * m11) / det],
        [minor_m11_m22 / det, (m12 * m31 - m32 * m11) / det, (m11 * m22 - m21 * m12) / det],
    ];
    // nalgebra's gemv: y = col0 b0, then y = col_j b_j + y.
    let x = std::array::from_fn(|i| inv[i][2] * b[2] + (inv[i][1] * b[1] + inv[i][0] * b[0]));
    (x, det)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::DynamicsTerms;
    use nalgebra::{Matrix3, Vector3};
    use proptest::prelude::*;

    fn lanes_of(v: [f64; LANES]) -> F64x4 {
        F64x4::from(v)
    }

    proptest! {
        /// Every lane of the lane solve is nalgebra's solve bit for bit, over well and badly
        /// conditioned matrices (a broken operation order fails this on the first few cases).
        #[test]
        fn lane_solve_is_nalgebras_bit_for_bit(e in proptest::collection::vec(-10.0f64..10.0, 12 * LANES)) {
            let m: [Matrix3<f64>; LANES] = std::array::from_fn(|l| Matrix3::from_fn(|i, j| e[12 * l + 3 * i + j]));
            let b: [Vector3<f64>; LANES] = std::array::from_fn(|l| Vector3::from_fn(|i, _| e[12 * l + 9 + i]));
            let ml: [[F64x4; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| lanes_of(std::array::from_fn(|l| m[l][(i, j)]))));
            let (x, det) = inverse_times_3(&ml, &pack(|l| b[l]));
            for l in 0..LANES {
                let scalar = DynamicsTerms { m: m[l], bias: Vector3::zeros() }.solve_mass(&b[l]);
                match scalar {
                    Some(s) => prop_assert_eq!(lane(&x, l).map(f64::to_bits), s.map(f64::to_bits)),
                    None => prop_assert_eq!(det.as_array_ref()[l], 0.0),
                }
            }
        }
    }

    #[test]
    fn negation_keeps_the_sign_of_zero() {
        let n = Real::neg(lanes_of([0.0, -0.0, 1.5, f64::INFINITY])).to_array();
        assert_eq!(n.map(f64::to_bits), [-0.0f64, 0.0, -1.5, f64::NEG_INFINITY].map(f64::to_bits));
    }

    #[test]
    fn lane_sin_cos_is_libms() {
        let a = [0.3, -2.0, 1e3, 7.5];
        let (s, c) = Real::sin_cos(lanes_of(a));
        for (l, x) in a.iter().enumerate() {
            assert_eq!((s.to_array()[l].to_bits(), c.to_array()[l].to_bits()), (x.sin().to_bits(), x.cos().to_bits()));
        }
    }
}
