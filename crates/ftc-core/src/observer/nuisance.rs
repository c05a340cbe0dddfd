//! What a healthy joint's residual already holds (beyond the paper): the nuisance terms the
//! identification removes before it reads a fault.
//!
//! An arm the model does not describe exactly leaves a residual before any fault: friction
//! (`-(d q' + f tanh(q'/v))` in torque units), the mean of a gravity or payload error, an
//! offset. Read after an alarm as part of the fault, friction on a torque that changes sign
//! with the velocity looks like a loss of effectiveness, and the constant like an additive
//! fault. Per joint, the torque residual of the healthy window is fitted by
//!
//! ```text
//! n_i(q'_i) = c0 + c1 q'_i + c2 tanh(q'_i / v),   v = 0.01 rad/s
//! ```
//!
//! by exponentially weighted least squares (time constant `window`), and held from the joint's
//! first alarm. The fit the alarm holds ends one to two `GUARD`s before it: the samples
//! between a fault's onset and its alarm (the detection delay) are faulty and would otherwise
//! be read as nuisance. A ridge of 1e-9 of the normal matrix's trace keeps the solve defined
//! when the velocity keeps one sign over the window (then 1 and tanh are collinear and share
//! the constant, which changes nothing at the velocities of the window).

use nalgebra::{Matrix3, Vector3};

/// The dry-friction feature's velocity scale, rad/s (the scale of ftc's own plant).
pub const NUISANCE_COULOMB_VELOCITY: f64 = 0.01;

/// How long before the alarm the held fit ends, at least, s: longer than the detection delays
/// of the paper's faults (0.1-0.4 s), so that the fault's first samples are not in the fit.
pub const GUARD: f64 = 0.5;

/// Exponentially weighted normal equations of one joint's nuisance fit.
#[derive(Clone, Copy, Debug, Default)]
struct NormalEquations {
    w: f64,
    a: Matrix3<f64>,
    b: Vector3<f64>,
}

impl NormalEquations {
    fn add(&mut self, l: f64, x: &Vector3<f64>, y: f64) {
        self.w = l * self.w + 1.0;
        self.a = self.a * l + x * x.transpose();
        self.b = self.b * l + x * y;
    }

    fn solve(&self) -> Vector3<f64> {
        let ridge = 1e-9 * self.a.trace() + f64::MIN_POSITIVE;
        (self.a + Matrix3::identity() * ridge).cholesky().map(|c| c.solve(&self.b)).filter(|c| c.iter().all(|v| v.is_finite())).unwrap_or_else(Vector3::zeros)
    }
}

/// The features of the nuisance model at velocity `qd`.
#[inline]
pub fn features(qd: f64) -> Vector3<f64> {
    Vector3::new(1.0, qd, (qd / NUISANCE_COULOMB_VELOCITY).tanh())
}

/// One joint's healthy-window nuisance fit, its snapshots and the coefficients it holds.
#[derive(Clone, Copy, Debug)]
pub struct NuisanceFit {
    decay: f64,
    /// Samples per snapshot.
    guard_samples: u64,
    /// Effective samples the held fit needs, else nothing is held (too short a healthy window).
    min_weight: f64,
    samples: u64,
    current: NormalEquations,
    recent: NormalEquations,
    old: NormalEquations,
    /// The solve of `old`, renewed at each snapshot: the nuisance a healthy joint's loss
    /// statistic removes (a fit that ends one to two guards before the sample).
    lagged: Option<Vector3<f64>>,
    held: Option<Vector3<f64>>,
}

impl NuisanceFit {
    /// `window`: time constant of the healthy fit, s; `h`: sample period, s.
    pub fn new(window: f64, h: f64) -> Self {
        let samples = (window / h).max(1.0);
        Self {
            decay: (-1.0 / samples).exp(),
            guard_samples: ((GUARD / h).round() as u64).max(1),
            min_weight: (0.2 * samples).max(3.0),
            samples: 0,
            current: NormalEquations::default(),
            recent: NormalEquations::default(),
            old: NormalEquations::default(),
            lagged: None,
            held: None,
        }
    }

    /// A healthy sample: torque residual `y` at the [`features`] `x` of its velocity.
    pub fn add(&mut self, x: &Vector3<f64>, y: f64) {
        self.current.add(self.decay, x, y);
        self.samples += 1;
        if self.samples.is_multiple_of(self.guard_samples) {
            self.old = self.recent;
            self.recent = self.current;
            self.lagged = (self.old.w >= self.min_weight).then(|| self.old.solve());
        }
    }

    /// The fit that ended one to two guards ago at the features `x` (0 without one).
    pub fn lagged_at(&self, x: &Vector3<f64>) -> f64 {
        self.lagged.map_or(0.0, |c| c.dot(x))
    }

    /// The joint's first alarm: hold the fit that ended one to two guards ago.
    pub fn hold(&mut self) {
        self.held = self.lagged;
    }

    /// The held nuisance at the features `x` (0 before the alarm or without a held fit).
    pub fn at(&self, x: &Vector3<f64>) -> f64 {
        self.held.map_or(0.0, |c| c.dot(x))
    }

    /// The held coefficients `[c0, c1, c2]`, if any.
    pub fn coefficients(&self) -> Option<[f64; 3]> {
        self.held.map(|c| [c[0], c[1], c[2]])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_friction_and_an_offset_and_ignores_the_last_guard() {
        let h = 1e-3;
        let mut fit = NuisanceFit::new(5.0, h);
        let truth = |qd: f64| 0.7 - 2.0 * qd - 5.0 * (qd / NUISANCE_COULOMB_VELOCITY).tanh();
        let n = 10_000;
        for k in 0..n {
            let t = k as f64 * h;
            let qd = 1.3 * (2.0 * t).sin() + 0.2 * (0.7 * t).cos();
            // A fault in the last 0.4 s (less than one guard) must not reach the held fit.
            let fault = if k >= n - 400 { 30.0 } else { 0.0 };
            fit.add(&features(qd), truth(qd) + fault);
        }
        fit.hold();
        let c = fit.coefficients().expect("a 10 s window holds a fit");
        for (got, want) in c.iter().zip([0.7, -2.0, -5.0]) {
            assert!((got - want).abs() < 1e-6, "{c:?}");
        }
        assert!((fit.at(&features(0.5)) - truth(0.5)).abs() < 1e-6);
    }

    #[test]
    fn holds_nothing_without_a_healthy_window() {
        let mut fit = NuisanceFit::new(5.0, 1e-3);
        for _ in 0..100 {
            fit.add(&features(1.0), 3.0);
        }
        fit.hold();
        assert_eq!(fit.coefficients(), None);
        assert_eq!(fit.at(&features(1.0)), 0.0);
    }
}
