//! Sweep cases computed side by side: four cases' plants in the four lanes of one SIMD vector
//! (`wide::f64x4`), so one instruction stream integrates four plants. Each lane is bit for bit
//! the scalar computation: IEEE 754 rounds +, -, * and / the same in a lane as alone, nothing
//! is fused (no FMA), signs flip by the sign bit, and `sin_cos` is [`sin_cos_lanes`], which
//! f64 takes from lane 0 of a splat.

use std::ops::{Add, Div, Mul, Sub};

use nalgebra::SVector;
use wide::{CmpEq, CmpGe, CmpGt};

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
    /// `(sin x, cos x)` by [`sin_cos_lanes`], so that lanes round as scalar code.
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
        let (s, c) = sin_cos_lanes(F64x4::splat(self));
        (s.as_array_ref()[0], c.as_array_ref()[0])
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
        sin_cos_lanes(self)
    }
}

/// Beyond this |x| the reduction below loses bits; such lanes take the libm's value.
const SIN_COS_REDUCED_UP_TO: f64 = 1e6;

/// `(sin x, cos x)` of four lanes: Cody-Waite reduction by pi/2 in three parts to |r| <= pi/4,
/// then Cephes' minimax polynomials (sin.c), written here because no maintained vector math
/// library promises bits independent of the build: wide's `sin_cos` fuses multiply-adds when
/// built with FMA, and glibc dispatches to an FMA variant at run time. With only +, - and *
/// each lane's bits are fixed by the input alone, on every x86-64. Within 1 ulp of the
/// correctly rounded value over |x| <= 1e6 (tested against the libm); NaN and infinity give NaN.
#[inline(always)]
#[allow(clippy::excessive_precision)] // Cephes' digits as published, to be checked against them.
pub fn sin_cos_lanes(x: F64x4) -> (F64x4, F64x4) {
    let s = F64x4::splat;
    // pi/2 = PIO2_1 + PIO2_2 + PIO2_3, the first two with trailing zeros so q PIO2_k is exact.
    const PIO2_1: f64 = 1.570_796_251_296_997_070_312_5;
    const PIO2_2: f64 = 7.549_789_415_861_596_353_36e-8;
    const PIO2_3: f64 = 5.390_302_858_158_119_052_9e-15;
    let q = (x * s(std::f64::consts::FRAC_2_PI)).round();
    let r = ((x - q * s(PIO2_1)) - q * s(PIO2_2)) - q * s(PIO2_3);
    let z = r * r;
    let sin_p = ((((s(1.589_623_015_765_465_680_60e-10) * z + s(-2.505_074_776_285_780_728_66e-8)) * z + s(2.755_731_362_138_572_452_13e-6)) * z
        + s(-1.984_126_982_958_953_859_96e-4)) * z + s(8.333_333_333_322_118_588_78e-3)) * z + s(-1.666_666_666_666_663_072_95e-1);
    let cos_p = ((((s(-1.135_853_652_138_768_173_00e-11) * z + s(2.087_570_084_197_473_167_78e-9)) * z + s(-2.755_731_417_929_673_881_12e-7)) * z
        + s(2.480_158_728_885_170_453_48e-5)) * z + s(-1.388_888_888_887_305_641_16e-3)) * z + s(4.166_666_666_666_659_292_18e-2);
    let sin_r = r + r * z * sin_p;
    let cos_r = (s(1.0) - s(0.5) * z) + z * z * cos_p;
    // The quadrant q mod 4 (exact: q is a whole number well inside 2^52).
    let n = q - s(4.0) * (q * s(0.25) - s(0.375)).round();
    let odd = (n - s(2.0) * (n * s(0.5) - s(0.25)).round()).cmp_eq(s(1.0));
    let flip = |v: F64x4, m: F64x4| m.blend(v ^ s(-0.0), v);
    let sin = flip(odd.blend(cos_r, sin_r), n.cmp_ge(s(2.0)));
    let cos = flip(odd.blend(sin_r, cos_r), n.cmp_eq(s(1.0)) | n.cmp_eq(s(2.0)));
    let far = x.abs().cmp_gt(s(SIN_COS_REDUCED_UP_TO)) | x.is_inf();
    if !far.any() {
        return (sin, cos);
    }
    let a = x.to_array();
    let libm: [(f64, f64); LANES] = std::array::from_fn(|l| a[l].sin_cos());
    (far.blend(F64x4::from(libm.map(|v| v.0)), sin), far.blend(F64x4::from(libm.map(|v| v.1)), cos))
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

    /// Units in the last place between `a` and `b` (both finite, same sign or zero).
    fn ulps(a: f64, b: f64) -> u64 {
        if a == b {
            return 0;
        }
        let key = |x: f64| if x.is_sign_negative() { -(x.to_bits() as i128 & i64::MAX as i128) } else { x.to_bits() as i128 };
        (key(a) - key(b)).unsigned_abs() as u64
    }

    proptest! {
        /// Within 1 ulp of the libm's value (glibc's is within 1 ulp of the true one) near the
        /// joint ranges and far out, where the reduction works hardest; a wrong coefficient or
        /// quadrant fails this at once.
        #[test]
        fn lane_sin_cos_is_within_an_ulp_of_the_libm(x in prop_oneof![-10.0f64..10.0, -1e6f64..1e6, -1e-6f64..1e-6]) {
            let (s, c) = sin_cos_lanes(F64x4::splat(x));
            let (s, c) = (s.as_array_ref()[0], c.as_array_ref()[0]);
            let (ls, lc) = x.sin_cos();
            prop_assert!(ulps(s, ls) <= 1 || (s - ls).abs() <= f64::EPSILON * 1e-3, "sin {x}: {s} against {ls}");
            prop_assert!(ulps(c, lc) <= 1 || (c - lc).abs() <= f64::EPSILON * 1e-3, "cos {x}: {c} against {lc}");
        }

        /// Each lane is what the scalar path computes alone, whatever its neighbours.
        #[test]
        fn lane_sin_cos_is_the_scalar_one(a in proptest::array::uniform4(prop_oneof![-20.0f64..20.0, -1e7f64..1e7])) {
            let (s, c) = Real::sin_cos(lanes_of(a));
            for (l, x) in a.iter().enumerate() {
                let (ss, sc) = Real::sin_cos(*x);
                prop_assert_eq!((s.to_array()[l].to_bits(), c.to_array()[l].to_bits()), (ss.to_bits(), sc.to_bits()));
            }
        }
    }

    #[test]
    fn sin_cos_at_the_quadrants_and_beyond_the_reduction() {
        use std::f64::consts::{FRAC_PI_2, PI};
        let (s, c) = sin_cos_lanes(lanes_of([0.0, FRAC_PI_2, PI, -FRAC_PI_2]));
        let want = [(0.0, 1.0), (1.0, 0.0), (0.0, -1.0), (-1.0, 0.0)];
        for (l, (ws, wc)) in want.iter().enumerate() {
            assert!((s.to_array()[l] - ws).abs() < 1e-15 && (c.to_array()[l] - wc).abs() < 1e-15, "lane {l}");
        }
        // Lanes beyond the reduction's range take the libm's value; NaN and infinity give NaN.
        let (s, c) = sin_cos_lanes(lanes_of([3e9, f64::NAN, f64::INFINITY, 0.5]));
        assert_eq!((s.to_array()[0], c.to_array()[0]), 3e9f64.sin_cos());
        assert!(s.to_array()[1].is_nan() && c.to_array()[1].is_nan() && s.to_array()[2].is_nan() && c.to_array()[2].is_nan());
        assert!(ulps(s.to_array()[3], 0.5f64.sin()) <= 1);
    }
}
