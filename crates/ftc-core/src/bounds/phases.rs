//! The bound of each phase of the closed loop from its gains alone (SPEC section 6).
//!
//! Each function bounds the phase's comparison system; the premises that depend on the
//! scenario (how large Omega and its rate are, where the state goes) are added by
//! [`super::scenario`].

use std::f64::consts::E;

use super::lemma::{self, lemma1_exact, lemma1_value};
use super::{non_negative, open_range, positive, secs, Bound, Condition, GainError};
use crate::control::GfxtsmcParams;
use crate::observer::{FxtsmoParams, FxtsosmoParams};

/// T_s, sliding phase (46) `e' = -k1 [e]^alpha - k2 [e]^gam` on the corrected surface (45):
/// Lemma 1 with `a = k2, p = gam, b = k1, r = alpha`, so
/// `T_s <= 1/(k1 (alpha - 1)) + 1/(k2 (1 - gam))` (paper (43), right as printed under
/// alpha > 1, gam < 1; SPEC section 6: 1.778 s by default, exact worst case 1.481 s).
pub fn sliding_phase(g: &GfxtsmcParams) -> Result<Bound, GainError> {
    let n = |f: &str| format!("controllers.gfxtsmc.{f}");
    lemma::check(&n("k2"), g.k2, &n("gam"), g.gam, &n("k1"), g.k1, &n("alpha"), g.alpha)?;
    let surface = Condition::new(
        "on s = 0 the error obeys (46) exactly",
        true,
        format!("corrected surface (45) s = e + k2^(-1/gam) [T]^(1/gam): e' = -{} [e]^{} - {} [e]^{}", g.k1, g.alpha, g.k2, g.gam),
    );
    Ok(Bound::new(lemma1_value(g.k2, g.gam, g.k1, g.alpha), Some(lemma1_exact(g.k2, g.gam, g.k1, g.alpha)), vec![surface]))
}

/// T_o of the FxTSMO from its error (15) `e' = Omega - (k + eps) sign(e) - kappa1 [e]^g1 -
/// kappa2 [e]^g2`: while `k + eps >= |Omega|` the sign term only helps, and Lemma 1 on e itself
/// gives `T_o <= 1/(kappa1 (1 - g1)) + 1/(kappa2 (g2 - 1))` (the SPEC's form; the paper's (18),
/// via V = e^2/2, comes out negative with its exponents swapped). 0.300 s by default, exact
/// worst case 0.242 s. The premise `k + eps >= |Omega|` is the scenario layer's to check.
pub fn fxtsmo_observer(o: &FxtsmoParams) -> Result<Bound, GainError> {
    let n = |f: &str| format!("observers.fxtsmo.{f}");
    lemma::check(&n("kappa1"), o.kappa1, &n("g1"), o.g1, &n("kappa2"), o.kappa2, &n("g2"), o.g2)?;
    let c = Condition::new("0 < g1 < 1 < g2 (Lemma 1 on e)", true, format!("e' = -{} [e]^{} - {} [e]^{} once the sign term dominates Omega", o.kappa1, o.g1, o.kappa2, o.g2));
    Ok(Bound::new(lemma1_value(o.kappa1, o.g1, o.kappa2, o.g2), Some(lemma1_exact(o.kappa1, o.g1, o.kappa2, o.g2)), vec![c]))
}

/// The coefficients of the reaching phase's comparison system `V' <= -A V^p - B V^q`,
/// `V = s's/2`: Lemma 2 (m1 < 1) gives `sum |s_i|^(1+m1) >= (2V)^((1+m1)/2)`, Lemma 3 applied to
/// `s_i^2` with exponent `(1+m2)/2 > 1` gives `sum |s_i|^(1+m2) >= n^((1-m2)/2) (2V)^((1+m2)/2)`.
fn reaching_coefficients(g: &GfxtsmcParams, n: usize) -> (f64, f64, f64, f64) {
    let (p, q) = ((1.0 + g.m1) / 2.0, (1.0 + g.m2) / 2.0);
    let a = g.lam1 * 2f64.powf(p);
    let b = g.lam2 * (n as f64).powf((1.0 - g.m2) / 2.0) * 2f64.powf(q);
    (a, p, b, q)
}

/// T_r, reaching phase (40) as corrected (SPEC section 6), n joints, for
/// `s_i' = -lam1 [s_i]^m1 - lam2 [s_i]^m2` (ideal sign, `|eps| <= Gamma`, g = 1):
/// `T_r <= 2/(lam1 2^((1+m1)/2) (1 - m1)) + 2/(lam2 n^((1-m2)/2) 2^((1+m2)/2) (m2 - 1))`
/// = 0.918 s by default (the paper's (38)-(41) put n on the wrong term). The exact worst case
/// given is that of the comparison system in V (0.721 s by default); the vector system's own
/// worst case is the scalar one, Lemma 1's exact value for (lam1, m1, lam2, m2), smaller still
/// (0.628 s by default).
/// With the nonsingular surface the reaching dynamics are `s' = g (...)`, so this holds only
/// where every g_i >= 1 ([`reaching_g_threshold`]); the scenario layer adds that premise.
pub fn reaching_phase(g: &GfxtsmcParams, n: usize) -> Result<Bound, GainError> {
    let f = |x: &str| format!("controllers.gfxtsmc.{x}");
    positive(&f("lam1"), g.lam1)?;
    positive(&f("lam2"), g.lam2)?;
    open_range(&f("m1"), g.m1, 0.0, 1.0)?;
    open_range(&f("m2"), g.m2, 1.0, f64::INFINITY)?;
    if n == 0 {
        return Err(GainError { parameter: "n (joints)".into(), value: 0.0, allowed: "an integer >= 1".into() });
    }
    let (a, p, b, q) = reaching_coefficients(g, n);
    let c = Condition::new("V' <= -A V^((1+m1)/2) - B V^((1+m2)/2) (Lemmas 2 and 3)", true, format!("V = s's/2, n = {n}: A = {a:.4}, B = {b:.4}"));
    Ok(Bound::new(lemma1_value(a, p, b, q), Some(lemma1_exact(a, p, b, q)), vec![c]))
}

/// `|T_i|` above which `g_i = (1/gam) k2^(-1/gam) |T_i|^(1/gam - 1) >= 1`:
/// `(gam k2^(1/gam))^(gam/(1-gam))`, rad/s (34.2 by default). Gains unchecked.
pub fn reaching_g_threshold(g: &GfxtsmcParams) -> f64 {
    (g.gam * g.k2.powf(1.0 / g.gam)).powf(g.gam / (1.0 - g.gam))
}

/// `h(lam1) = 1/lam1 + (2 e / lam1)^(1/2)` of (23).
fn h_of(lam1: f64) -> f64 {
    1.0 / lam1 + (2.0 * E / lam1).sqrt()
}

/// The right-hand side of (23) corrected (SPEC section 6), s, with `lam1 = kappa1 + mu1`,
/// `M = k + L`, `m = k - L`, at the minimising `c = (lam1/kappa2)^(1/(g2 - 1/2))`:
/// `(1/(kappa2 (g2-1) c^(g2-1)) + 2 c^(1/2)/lam1) (1 + 1/(m (1/M - h(lam1)/lam1)))`.
/// Meaningful only where [`fxtsosmo_observer`]'s conditions hold. Gains unchecked.
pub fn fxtsosmo_value(o: &FxtsosmoParams, k: f64, l: f64) -> f64 {
    let lam1 = o.kappa1 + o.mu1;
    let c = (lam1 / o.kappa2).powf(1.0 / (o.g2 - 0.5));
    let first = 1.0 / (o.kappa2 * (o.g2 - 1.0) * c.powf(o.g2 - 1.0)) + 2.0 * c.sqrt() / lam1;
    first * (1.0 + 1.0 / ((k - l) * (1.0 / (k + l) - h_of(lam1) / lam1)))
}

/// The constant gain k minimising (23) for a rate bound L: with `q = h(lam1)/lam1`,
/// `(k - L)(1/(k + L) - q)` is largest at `k + L = (2L/q)^(1/2)`. None when no k satisfies
/// both conditions (`L >= lam1 / (2 h(lam1))`). For L = 0 the minimiser is k -> 0+.
pub fn fxtsosmo_best_k(o: &FxtsosmoParams, l: f64) -> Option<f64> {
    let lam1 = o.kappa1 + o.mu1;
    let q = h_of(lam1) / lam1;
    (2.0 * l < 1.0 / q).then(|| (2.0 * l / q).sqrt() - l)
}

/// The largest L for which some k meets both conditions of (23): `lam1 / (2 h(lam1))`
/// (17.5 rad/s^3 by default). Gains unchecked.
pub fn fxtsosmo_rate_limit(o: &FxtsosmoParams) -> f64 {
    let lam1 = o.kappa1 + o.mu1;
    lam1 / (2.0 * h_of(lam1))
}

/// T_o of the FxTSOSMO (23) for a constant gain k and a bound L on |dOmega/dt|, with its
/// conditions `k > L` and `lam1/h(lam1) > M = k + L` (SPEC section 6: with the defaults,
/// lam1/h = 35.0, so L < 17.5 is needed; L = 11.2, k = 16.8 gives 3.46 s). No closed-form
/// worst case. It also assumes the disturbance estimation error starts near 0.
pub fn fxtsosmo_observer(o: &FxtsosmoParams, k: f64, l: f64) -> Result<Bound, GainError> {
    let n = |f: &str| format!("observers.fxtsosmo.{f}");
    positive(&n("kappa1"), o.kappa1)?;
    positive(&n("mu1"), o.mu1)?;
    positive(&n("kappa2"), o.kappa2)?;
    open_range(&n("g2"), o.g2, 2.0, f64::INFINITY)?;
    positive("k (sliding gain)", k)?;
    non_negative("L (bound on |dOmega/dt|)", l)?;
    let lam1 = o.kappa1 + o.mu1;
    let ratio = lam1 / h_of(lam1);
    let conditions = vec![
        Condition::new("k > L", k > l, format!("k = {k:.3} vs L = {l:.3} rad/s^3")),
        Condition::new("lam1/h(lam1) > M = k + L", ratio > k + l, format!("lam1 = {lam1}: lam1/h = {ratio:.3} vs M = {:.3}", k + l)),
    ];
    Ok(Bound::new(fxtsosmo_value(o, k, l), None, conditions))
}

/// T_max = T_o + T_r + T_s ((44), (54) without its unspecified margin): a number only when
/// all three are. Its exact worst case is the sum of the phases' where all have one (the
/// phases run back to back in the proof).
pub fn total(t_o: &Bound, t_r: &Bound, t_s: &Bound) -> Bound {
    let parts = [("T_o", t_o), ("T_r", t_r), ("T_s", t_s)];
    let conditions = parts
        .iter()
        .map(|(name, b)| {
            let detail = match b.value {
                Some(v) => secs(v),
                None => {
                    let failed: Vec<&str> = b.conditions.iter().filter(|c| !c.holds).map(|c| c.name.as_str()).collect();
                    format!("not applicable: {}", failed.join("; "))
                }
            };
            Condition::new(format!("{name} applicable"), b.applicable, detail)
        })
        .collect();
    let value: f64 = parts.iter().filter_map(|(_, b)| b.value).sum();
    let exact = parts.iter().map(|(_, b)| b.exact_worst_case).sum::<Option<f64>>();
    Bound::new(value, exact, conditions)
}
