//! Adaptive Dormand-Prince 5(4) integration of the comparison systems, with located events.
//!
//! Why adaptive: for z0 = 1e8, `z' = -b z^r` has a time scale `1/(b r z^(r-1))` of about 1e-7 s,
//! while near the end the scale is seconds; a fixed step is either wrong at the start or
//! millions of steps long. Relative error control makes the step track `|z| / |z'|`.
//!
//! Why located events: the observers' error systems contain `sign(.)`. Integrating across a
//! sign change with one smooth formula is wrong to first order, so each step freezes the signs
//! (the mode) and a step that changes a sign is cut back, by bisection on its length, to just
//! past the switch. Entries into and exits from the tolerance set are located the same way, so
//! the measured settling time is accurate to the bisection width, not to a step.

/// A right-hand side that is smooth within each mode.
pub(crate) trait System<const D: usize> {
    /// y' for the frozen mode.
    fn rhs(&self, y: &[f64; D], mode: &[f64; D]) -> [f64; D];

    /// The signs the right-hand side depends on at y (all zero for a smooth system).
    fn mode(&self, y: &[f64; D]) -> [f64; D] {
        let _ = y;
        [0.0; D]
    }
}

pub(crate) struct Options {
    pub rtol: f64,
    pub atol: f64,
    pub h_max: f64,
    pub t_end: f64,
}

/// What one integration found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Outcome {
    /// Last entry into the tolerance set after which the state stayed inside, s.
    pub settle: Option<f64>,
    /// Where the integration stopped, s.
    pub t_stop: f64,
    /// The stop criterion was met (not the time or step limit).
    pub done: bool,
    pub steps: usize,
}

const MAX_STEPS: usize = 5_000_000;

/// Integrates from y0 until `done(y)` or `t_end`; records when y last entered `inside`.
pub(crate) fn settle<S: System<D>, const D: usize>(sys: &S, y0: [f64; D], opt: &Options, inside: &dyn Fn(&[f64; D]) -> bool, done: &dyn Fn(&[f64; D]) -> bool) -> Outcome {
    let (mut t, mut y) = (0.0, y0);
    let mut mode = sys.mode(&y);
    let mut entered = inside(&y).then_some(0.0);
    let f0 = sys.rhs(&y, &mode);
    let scale = (0..D).map(|i| (opt.atol + opt.rtol * y[i].abs()) / f0[i].abs().max(1e-300)).fold(f64::INFINITY, f64::min);
    let mut h = (1e-2 * scale).clamp(1e-15, opt.h_max);
    let mut steps = 0;
    while steps < MAX_STEPS {
        if done(&y) {
            return Outcome { settle: entered, t_stop: t, done: true, steps };
        }
        if t >= opt.t_end {
            break;
        }
        steps += 1;
        h = h.min(opt.h_max).min(opt.t_end - t);
        let (y1, err) = dp_step(sys, &y, &mode, h, opt);
        if err.is_nan() || err > 1.0 {
            h *= if err.is_finite() { (0.9 * err.powf(-0.2)).max(0.1) } else { 0.1 };
            continue;
        }
        let switched = |z: &[f64; D]| (0..D).any(|i| mode[i] != 0.0 && z[i] * mode[i] < 0.0);
        let was_inside = inside(&y);
        let crossed = |z: &[f64; D]| inside(z) != was_inside;
        // The earliest event inside the step decides how far the step goes.
        let (mut h_acc, mut y_acc) = (h, y1);
        if switched(&y1) {
            h_acc = first_event(sys, &y, &mode, h, opt, &switched);
            y_acc = dp_step(sys, &y, &mode, h_acc, opt).0;
        }
        if crossed(&y_acc) {
            let hc = first_event(sys, &y, &mode, h_acc, opt, &crossed);
            if hc < h_acc {
                h_acc = hc;
                y_acc = dp_step(sys, &y, &mode, h_acc, opt).0;
            }
        }
        t += h_acc;
        if inside(&y_acc) != was_inside {
            entered = if was_inside { None } else { Some(t) };
        }
        y = y_acc;
        mode = sys.mode(&y);
        if h_acc == h {
            h *= (0.9 * err.max(1e-10).powf(-0.2)).min(5.0);
        }
    }
    Outcome { settle: entered, t_stop: t, done: false, steps }
}

/// Smallest step length in (0, h] after which `event` holds (it holds at h), to ~1e-15 h.
fn first_event<S: System<D>, const D: usize>(sys: &S, y: &[f64; D], mode: &[f64; D], h: f64, opt: &Options, event: &dyn Fn(&[f64; D]) -> bool) -> f64 {
    let (mut lo, mut hi) = (0.0, h);
    for _ in 0..55 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if event(&dp_step(sys, y, mode, mid, opt).0) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}

/// One Dormand-Prince 5(4) step; returns the 5th-order solution and the scaled error norm.
fn dp_step<S: System<D>, const D: usize>(sys: &S, y: &[f64; D], mode: &[f64; D], h: f64, opt: &Options) -> ([f64; D], f64) {
    const A: [[f64; 6]; 6] = [
        [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
        [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
        [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
        [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
        [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
    ];
    const B4: [f64; 7] = [5179.0 / 57600.0, 0.0, 7571.0 / 16695.0, 393.0 / 640.0, -92097.0 / 339200.0, 187.0 / 2100.0, 1.0 / 40.0];
    let mut k = [[0.0; D]; 7];
    k[0] = sys.rhs(y, mode);
    for s in 0..6 {
        let mut ys = *y;
        for (i, v) in ys.iter_mut().enumerate() {
            *v += h * (0..=s).map(|j| A[s][j] * k[j][i]).sum::<f64>();
        }
        k[s + 1] = sys.rhs(&ys, mode);
    }
    // The last stage row is the 5th-order solution (FSAL).
    let mut y5 = *y;
    let mut err: f64 = 0.0;
    for i in 0..D {
        y5[i] += h * (0..6).map(|j| A[5][j] * k[j][i]).sum::<f64>();
        let y4 = y[i] + h * (0..7).map(|j| B4[j] * k[j][i]).sum::<f64>();
        let sc = opt.atol + opt.rtol * y[i].abs().max(y5[i].abs());
        err = err.max((y5[i] - y4).abs() / sc);
    }
    if y5.iter().any(|v| !v.is_finite()) {
        err = f64::INFINITY;
    }
    (y5, err)
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Decay;
    impl System<1> for Decay {
        fn rhs(&self, y: &[f64; 1], _: &[f64; 1]) -> [f64; 1] {
            [-y[0]]
        }
    }

    #[test]
    fn exponential_decay_entry_time_is_located() {
        let opt = Options { rtol: 1e-10, atol: 1e-14, h_max: 0.5, t_end: 100.0 };
        let tol = 1e-6;
        let out = settle(&Decay, [1.0], &opt, &|y| y[0].abs() < tol, &|y| y[0].abs() < tol);
        let want = (1.0f64 / tol).ln();
        assert!((out.settle.unwrap() - want).abs() < 1e-8, "{:?} vs {want}", out);
    }
}
