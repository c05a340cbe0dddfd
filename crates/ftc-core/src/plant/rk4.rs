//! The plant's one classical RK4 (SPEC section 3), on a lone state or on states in lanes.

use crate::state::JointState;
use crate::lanes::F64x4;

/// A state RK4 can step: its derivative has the same shape.
pub(crate) trait Rk4State: Copy {
    /// `self + k a`.
    fn shifted(&self, k: &Self, a: f64) -> Self;
    /// `self + (k1 + (k2 + k3) 2 + k4) w`.
    fn advanced(&self, k1: &Self, k2: &Self, k3: &Self, k4: &Self, w: f64) -> Self;
}

impl<const N: usize> Rk4State for JointState<N> {
    #[inline(always)]
    fn shifted(&self, k: &Self, a: f64) -> Self {
        JointState { q: self.q + k.q * a, qd: self.qd + k.qd * a }
    }

    #[inline(always)]
    fn advanced(&self, k1: &Self, k2: &Self, k3: &Self, k4: &Self, w: f64) -> Self {
        JointState { q: self.q + (k1.q + (k2.q + k3.q) * 2.0 + k4.q) * w, qd: self.qd + (k1.qd + (k2.qd + k3.qd) * 2.0 + k4.qd) * w }
    }
}

/// Four plants' states, one per lane.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LaneState<const N: usize> {
    pub q: [F64x4; N],
    pub qd: [F64x4; N],
}

impl<const N: usize> Rk4State for LaneState<N> {
    // The same operations, in the same order, as nalgebra's on one JointState.
    #[inline(always)]
    fn shifted(&self, k: &Self, a: f64) -> Self {
        let a = F64x4::splat(a);
        LaneState { q: std::array::from_fn(|i| self.q[i] + k.q[i] * a), qd: std::array::from_fn(|i| self.qd[i] + k.qd[i] * a) }
    }

    #[inline(always)]
    fn advanced(&self, k1: &Self, k2: &Self, k3: &Self, k4: &Self, w: f64) -> Self {
        let (two, w) = (F64x4::splat(2.0), F64x4::splat(w));
        let step = |x: &[F64x4; N], d: fn(&Self) -> &[F64x4; N]| -> [F64x4; N] { std::array::from_fn(|i| x[i] + (d(k1)[i] + (d(k2)[i] + d(k3)[i]) * two + d(k4)[i]) * w) };
        LaneState { q: step(&self.q, |k| &k.q), qd: step(&self.qd, |k| &k.qd) }
    }
}

/// What RK4 integrates over one sample: the inputs at each stage time and the derivative.
/// (A trait, not closures: its methods can be forced inline, and the stage calls must be.)
pub(crate) trait Rk4System {
    type State: Rk4State;
    type Inputs;
    /// The time-dependent inputs at t + j dt/2.
    fn inputs(&self, j: usize) -> Self::Inputs;
    fn derivative(&self, u: &Self::Inputs, x: &Self::State) -> Self::State;
}

/// One sample of `substeps` RK4 steps of length dt from x, the inputs evaluated once per
/// distinct stage time (2 substeps + 1, not 4 substeps). Returns the new state and the first
/// stage's derivative (None without substeps).
#[inline(always)]
pub(crate) fn rk4_sample<S: Rk4System>(sys: &S, x: S::State, dt: f64, substeps: usize) -> (S::State, Option<S::State>) {
    let half = 0.5 * dt;
    let mut u0 = sys.inputs(0);
    let mut x = x;
    let mut first = None;
    for m in 0..substeps {
        let (um, u1) = (sys.inputs(2 * m + 1), sys.inputs(2 * m + 2));
        let k1 = sys.derivative(&u0, &x);
        if m == 0 {
            first = Some(k1);
        }
        let k2 = sys.derivative(&um, &x.shifted(&k1, half));
        let k3 = sys.derivative(&um, &x.shifted(&k2, half));
        let k4 = sys.derivative(&u1, &x.shifted(&k3, dt));
        let w = dt / 6.0;
        x = x.advanced(&k1, &k2, &k3, &k4, w);
        u0 = u1;
    }
    (x, first)
}
