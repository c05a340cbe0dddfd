//! sin q_i and cos q_i, and their update by angle addition for the small steps between the
//! RK4 stages of one sample: the plant evaluates the model 40 times per sample at angles
//! within a few mrad of each other, and `sin_cos` was a fifth of a sweep's time.

use nalgebra::SVector;

use crate::math::sin_cos_shifted;

/// sin and cos of each joint coordinate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointTrig<const N: usize> {
    pub sin: SVector<f64, N>,
    pub cos: SVector<f64, N>,
}

impl<const N: usize> JointTrig<N> {
    /// Directly, one `sin_cos` per joint of `used`; NaN for the others.
    #[inline]
    pub fn of(q: &SVector<f64, N>, used: &[bool; N]) -> Self {
        let mut t = Self { sin: SVector::repeat(f64::NAN), cos: SVector::repeat(f64::NAN) };
        for i in (0..N).filter(|&i| used[i]) {
            (t.sin[i], t.cos[i]) = q[i].sin_cos();
        }
        t
    }

    /// sin and cos of `q` from these of `anchor` (`self`'s angles) by [`sin_cos_shifted`],
    /// directly for a joint that moved further; joints not `used` stay NaN. Equal to `self`
    /// where q = anchor.
    #[inline]
    pub fn shifted(&self, anchor: &SVector<f64, N>, q: &SVector<f64, N>, used: &[bool; N]) -> Self {
        let mut t = *self;
        for i in (0..N).filter(|&i| used[i]) {
            (t.sin[i], t.cos[i]) = sin_cos_shifted(self.sin[i], self.cos[i], q[i] - anchor[i]).unwrap_or_else(|| q[i].sin_cos());
        }
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::SMALL_ANGLE_STEP;
    use nalgebra::Vector3;

    const ALL: [bool; 3] = [true; 3];

    fn ulps(a: f64, b: f64) -> f64 {
        (a - b).abs() / f64::EPSILON
    }

    #[test]
    fn shifted_agrees_with_sin_cos_within_two_ulp() {
        let mut worst: f64 = 0.0;
        for k in 0..20_000 {
            let x = k as f64;
            let a = Vector3::new(7.0 * (0.37 * x).sin(), 3.1 * (0.11 * x).cos(), 0.01 * (x - 10_000.0));
            let d = Vector3::new(SMALL_ANGLE_STEP * (0.93 * x).sin(), 1e-3 * (1.7 * x).cos(), 1e-9 * (x % 7.0 - 3.0));
            let q = a + d;
            let near = JointTrig::of(&a, &ALL).shifted(&a, &q, &ALL);
            let direct = JointTrig::of(&q, &ALL);
            for i in 0..3 {
                worst = worst.max(ulps(near.sin[i], direct.sin[i])).max(ulps(near.cos[i], direct.cos[i]));
            }
        }
        assert!(worst <= 2.0, "worst difference {worst} ulp (of 1.0)");
    }

    #[test]
    fn zero_step_is_exact_and_large_steps_fall_back() {
        let a = Vector3::new(0.3, -2.0, 1.0);
        let t = JointTrig::of(&a, &ALL);
        assert_eq!(t.shifted(&a, &a, &ALL), t);
        let q = Vector3::new(0.3 + 0.5, -2.0 - 3.0, 1.0 + 1e-3);
        let s = t.shifted(&a, &q, &ALL);
        let direct = JointTrig::of(&q, &ALL);
        assert_eq!((s.sin[0], s.cos[0], s.sin[1], s.cos[1]), (direct.sin[0], direct.cos[0], direct.sin[1], direct.cos[1]));
        assert!(ulps(s.sin[2], direct.sin[2]) <= 2.0);
        let only = JointTrig::of(&a, &[false, true, false]).shifted(&a, &q, &[false, true, false]);
        assert!(only.sin[0].is_nan() && only.cos[2].is_nan() && only.sin[1] == direct.sin[1]);
    }
}
