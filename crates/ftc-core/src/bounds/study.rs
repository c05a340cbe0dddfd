//! Pieces of the closed-loop settling study that need no I/O: seeded initial errors and the
//! "enter and stay" settling time of a sampled error signal.

use crate::scenario::PAPER_JOINTS;

/// SplitMix64 (Steele, Lea, Flood 2014): tiny, fast, and good enough to scatter initial
/// errors; each case seeds its own stream, so results do not depend on the thread count.
#[derive(Clone, Debug)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// The stream of `seed`.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1) with 53 random bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Standard normal (Box-Muller; the second value is dropped for simplicity).
    pub fn normal(&mut self) -> f64 {
        let u = 1.0 - self.next_f64();
        let v = self.next_f64();
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

/// Case i of `cases`: its largest joint error `|e0|_inf` is log-stratified over [lo, hi]
/// (one random point in each of `cases` equal log-slices, so every decade gets its share),
/// its direction uniform on the sphere. Deterministic in (seed, i).
pub fn initial_error(seed: u64, i: usize, cases: usize, lo: f64, hi: f64) -> [f64; PAPER_JOINTS] {
    let mut rng = SplitMix64::new(seed ^ (i as u64).wrapping_mul(0xD1B5_4A32_D192_ED03));
    let u = (i as f64 + rng.next_f64()) / cases.max(1) as f64;
    let magnitude = lo * (hi / lo).powf(u);
    let dir: [f64; PAPER_JOINTS] = std::array::from_fn(|_| rng.normal());
    let largest = dir.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(f64::MIN_POSITIVE);
    dir.map(|d| magnitude * d / largest)
}

/// Time (since `t[from]`) of the sample after which `|e| < eps` holds at every sample of
/// `from..to`; None if the last sample of the window is outside, or the window is empty.
pub fn enter_and_stay(t: &[f64], e: &[f64], eps: f64, from: usize, to: usize) -> Option<f64> {
    let to = to.min(e.len()).min(t.len());
    if from >= to {
        return None;
    }
    let last_out = (from..to).rev().find(|&k| e[k].is_nan() || e[k].abs() >= eps);
    match last_out {
        None => Some(0.0),
        Some(k) if k + 1 < to => Some(t[k + 1] - t[from]),
        Some(_) => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn enter_and_stay_takes_the_last_entry() {
        let t: Vec<f64> = (0..10).map(|k| k as f64).collect();
        let e = [1.0, 0.1, 1.0, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1];
        assert_eq!(enter_and_stay(&t, &e, 0.5, 0, 10), Some(3.0));
        assert_eq!(enter_and_stay(&t, &e, 0.5, 3, 10), Some(0.0));
        assert_eq!(enter_and_stay(&t, &e, 0.05, 0, 10), None);
        assert_eq!(enter_and_stay(&t, &e, 0.5, 0, 3), None);
    }

    #[test]
    fn initial_errors_are_deterministic_and_cover_the_range() {
        let a: Vec<_> = (0..40).map(|i| initial_error(7, i, 40, 1e-3, 1.0)).collect();
        let b: Vec<_> = (0..40).rev().map(|i| initial_error(7, i, 40, 1e-3, 1.0)).collect();
        assert!(a.iter().zip(b.iter().rev()).all(|(x, y)| x == y));
        let m: Vec<f64> = a.iter().map(|e| e.iter().fold(0.0f64, |m, v| m.max(v.abs()))).collect();
        assert!(m.iter().all(|&x| (1e-3..=1.0).contains(&x)));
        assert!(m[0] < 2e-3 && m[39] > 0.5);
    }
}
