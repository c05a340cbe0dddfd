//! Lemma 1 (Polyakov 2012; the paper's (10)-(11)) for `z' = -a [z]^p - b [z]^r`,
//! `0 < p < 1 < r`, `a, b > 0`.
//!
//! The settling time from z0 is exactly `T(z0) = integral_0^|z0| dz / (a z^p + b z^r)`
//! (the right-hand side does not change sign, so z is monotone and the time is the integral
//! of dz / |z'|). Splitting the integral at z = 1 and dropping one term in each half gives
//! the bound `1/(a(1-p)) + 1/(b(r-1))`; its supremum over z0 has the closed form
//! `pi a^(-(r-1)/(r-p)) b^(-(1-p)/(r-p)) / ((r-p) sin(pi (1-p)/(r-p)))`
//! (substitute `w = (b/a) z^(r-p)`: a Beta integral).

use std::f64::consts::PI;

use super::{open_range, positive, Bound, Condition, GainError};

/// Lemma 1's bound `1/(a(1-p)) + 1/(b(r-1))`, s (paper (11); SPEC section 6). Gains unchecked.
pub fn lemma1_value(a: f64, p: f64, b: f64, r: f64) -> f64 {
    1.0 / (a * (1.0 - p)) + 1.0 / (b * (r - 1.0))
}

/// The exact worst case `sup_z0 T(z0)` =
/// `pi a^(-(r-1)/(r-p)) b^(-(1-p)/(r-p)) / ((r-p) sin(pi (1-p)/(r-p)))`, s (SPEC section 6).
/// Gains unchecked.
pub fn lemma1_exact(a: f64, p: f64, b: f64, r: f64) -> f64 {
    let d = r - p;
    PI * a.powf(-(r - 1.0) / d) * b.powf(-(1.0 - p) / d) / (d * (PI * (1.0 - p) / d).sin())
}

/// Lemma 1 with its premises checked: an error names the first gain out of range.
pub fn lemma1(a: f64, p: f64, b: f64, r: f64) -> Result<Bound, GainError> {
    check("a", a, "p", p, "b", b, "r", r)?;
    let exponents = Condition::new("0 < p < 1 < r, a > 0, b > 0", true, format!("a = {a}, p = {p}, b = {b}, r = {r}"));
    Ok(Bound::new(lemma1_value(a, p, b, r), Some(lemma1_exact(a, p, b, r)), vec![exponents]))
}

/// Range checks of Lemma 1 under the caller's parameter names.
#[allow(clippy::too_many_arguments)]
pub(crate) fn check(an: &str, a: f64, pn: &str, p: f64, bn: &str, b: f64, rn: &str, r: f64) -> Result<(), GainError> {
    positive(an, a)?;
    open_range(pn, p, 0.0, 1.0)?;
    positive(bn, b)?;
    open_range(rn, r, 1.0, f64::INFINITY)
}

/// Settling time from `z0` down to `z1` (0 <= z1 <= z0, z0 may be +inf) by quadrature of
/// `integral_z1^z0 dz / (a z^p + b z^r)`, s. Gains unchecked.
///
/// With `z = e^u` the integrand `e^((1-p)u) / (a + b e^((r-p)u))` is smooth and decays
/// exponentially at both ends, so 5-point Gauss-Legendre panels are accurate to rounding; the
/// tails beyond 45 e-folds of the decay rates are added in closed form (two terms of their
/// expansions) instead of being integrated.
pub fn lemma1_time(a: f64, p: f64, b: f64, r: f64, z1: f64, z0: f64) -> f64 {
    if z0.is_nan() || z1.is_nan() || z0 <= z1 {
        return 0.0;
    }
    let g = |u: f64| ((1.0 - p) * u).exp() / (a + b * ((r - p) * u).exp());
    // Where the two terms of the denominator are equal.
    let uc = (a / b).ln() / (r - p);
    let lo_cut = uc.min(z0.ln()) - 45.0 / (1.0 - p);
    let hi_cut = uc.max(z1.max(f64::MIN_POSITIVE).ln()) + 45.0 / (r - 1.0);
    let (lo, lower_tail) = if z1 > 0.0 && z1.ln() > lo_cut {
        (z1.ln(), 0.0)
    } else {
        // integral_-inf^lo e^((1-p)u) / a (1 - (b/a) e^((r-p)u) + ...) du
        let tail = ((1.0 - p) * lo_cut).exp() / (a * (1.0 - p)) - b / (a * a) * ((1.0 + r - 2.0 * p) * lo_cut).exp() / (1.0 + r - 2.0 * p);
        (lo_cut, tail)
    };
    let (hi, upper_tail) = if z0.is_finite() && z0.ln() < hi_cut {
        (z0.ln(), 0.0)
    } else {
        // integral_hi^inf e^((1-r)u) / b (1 - (a/b) e^(-(r-p)u) + ...) du
        let tail = ((1.0 - r) * hi_cut).exp() / (b * (r - 1.0)) - a / (b * b) * ((1.0 + p - 2.0 * r) * hi_cut).exp() / (2.0 * r - p - 1.0);
        (hi_cut, tail)
    };
    if hi <= lo {
        // Both ends deep in one tail: the interval itself is short, integrate it directly.
        return gauss_legendre(&g, z1.max(f64::MIN_POSITIVE).ln(), z0.ln(), 2000);
    }
    // Panels a tenth of the shortest scale on which the integrand changes.
    let scale = (1.0 - p).min(r - 1.0).min(1.0).min(1.0 / (r - p));
    let panels = (((hi - lo) / (0.1 * scale)).ceil() as usize).clamp(16, 1_000_000);
    lower_tail + gauss_legendre(&g, lo, hi, panels) + upper_tail
}

/// Composite 5-point Gauss-Legendre rule on [lo, hi] with `panels` equal panels.
pub(crate) fn gauss_legendre(f: &dyn Fn(f64) -> f64, lo: f64, hi: f64, panels: usize) -> f64 {
    const X: [f64; 5] = [0.0, 0.538_469_310_105_683_1, -0.538_469_310_105_683_1, 0.906_179_845_938_664, -0.906_179_845_938_664];
    const W: [f64; 5] = [0.568_888_888_888_888_9, 0.478_628_670_499_366_5, 0.478_628_670_499_366_5, 0.236_926_885_056_189_1, 0.236_926_885_056_189_1];
    let w = (hi - lo) / panels as f64;
    let mut sum = 0.0;
    for k in 0..panels {
        let mid = lo + (k as f64 + 0.5) * w;
        let panel: f64 = X.iter().zip(&W).map(|(x, wt)| wt * f(mid + 0.5 * w * x)).sum();
        sum += 0.5 * w * panel;
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn beta_integral_closed_form_matches_quadrature_for_symmetric_case() {
        // p = 1/2, r = 3/2, a = b = 1: T(inf) = integral_0^inf dz / (sqrt(z) (1 + z)) = pi.
        let t = lemma1_time(1.0, 0.5, 1.0, 1.5, 0.0, f64::INFINITY);
        assert!((t - PI).abs() < 1e-12, "{t}");
        assert!((lemma1_exact(1.0, 0.5, 1.0, 1.5) - PI).abs() < 1e-14);
    }

    #[test]
    fn partial_integrals_add_up() {
        let (a, p, b, r) = (3.0, 0.75, 3.0, 1.75);
        let whole = lemma1_time(a, p, b, r, 0.0, 10.0);
        let parts = lemma1_time(a, p, b, r, 0.0, 0.01) + lemma1_time(a, p, b, r, 0.01, 10.0);
        assert!((whole - parts).abs() < 1e-13, "{whole} vs {parts}");
        // Near 0 only the a-term matters: T(z) ~ z^(1-p) / (a (1-p)).
        let small = lemma1_time(a, p, b, r, 0.0, 1e-12);
        assert!((small / (1e-12f64.powf(0.25) / 0.75) - 1.0).abs() < 1e-6, "{small}");
    }
}
