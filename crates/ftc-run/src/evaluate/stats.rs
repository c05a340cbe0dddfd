//! Statistics reported by a fault-detector evaluation: exact confidence
//! intervals for probabilities and rates, quantiles of delays, and ROC area.
//!
//! Every function here is total: bad inputs give a documented answer (or
//! `None`), never a panic, because these run at the end of long sweeps where
//! a crash would lose the whole report. In particular `confidence` should be
//! in (0, 1); outside it is clamped to [0, 1] and NaN is read as 1 (the
//! widest interval), so a bad setting can only make a report more cautious.

use serde::Serialize;
use statrs::distribution::{Beta, ContinuousCDF, Gamma, Normal};

/// A point estimate with a two-sided confidence interval around it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Interval {
    /// The maximum-likelihood estimate (`k / n` or `k / exposure`).
    pub estimate: f64,
    /// Lower end of the interval.
    pub lower: f64,
    /// Upper end of the interval.
    pub upper: f64,
}

/// Half the miss probability, one share per tail (see the module docs).
fn half_alpha(confidence: f64) -> f64 {
    let c = if confidence.is_nan() { 1.0 } else { confidence.clamp(0.0, 1.0) };
    (1.0 - c) / 2.0
}

/// The `x` in `[lo, hi]` where the increasing `cdf` reaches `p`, by
/// bisection down to adjacent floats.
///
/// statrs's own inverse CDFs are not accurate enough: against scipy,
/// `Beta::inverse_cdf` is 3e-6 off (relative) at n = 1e5 and
/// `Gamma::inverse_cdf` 0.5% off (or NaN) at shape 1e5, while their CDFs
/// are fine. A report is computed once, so ~50-100 CDF calls do not matter.
fn invert_cdf(cdf: impl Fn(f64) -> f64, p: f64, mut lo: f64, mut hi: f64) -> f64 {
    for _ in 0..1100 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if cdf(mid) < p { lo = mid } else { hi = mid }
    }
    0.5 * (lo + hi)
}

/// Exact (Clopper–Pearson) two-sided interval for a binomial probability,
/// from `k` successes in `n` trials, with `(1 - confidence) / 2` in each tail.
///
/// Used for per-run false-alarm and detection probabilities: it never
/// undercovers, which matters when `k` is 0 or `n` is small. `k = 0` gives a
/// lower end of 0, `k = n` an upper end of 1, and `n = 0` gives estimate 0
/// with the interval [0, 1]. `k > n` is read as `k = n`. Accurate to ~1e-8
/// relative up to n = 1e7 (checked against scipy); statrs's incomplete beta
/// degrades past that, and by n = 1e9 an end can be 50% off (the ends are
/// still kept on either side of the estimate).
pub fn clopper_pearson(k: u64, n: u64, confidence: f64) -> Interval {
    if n == 0 {
        return Interval { estimate: 0.0, lower: 0.0, upper: 1.0 };
    }
    let k = k.min(n);
    let (a, kf, nf) = (half_alpha(confidence), k as f64, n as f64);
    // Shapes are positive in both calls, so Beta::new cannot fail; the
    // fallbacks (the trivial ends) only keep this total.
    let beta_quantile = |s: f64, t: f64, p: f64, fallback: f64| {
        Beta::new(s, t).map_or(fallback, |d| invert_cdf(|x| d.cdf(x), p, 0.0, 1.0))
    };
    let estimate = kf / nf;
    let lower = if k == 0 { 0.0 } else { beta_quantile(kf, nf - kf + 1.0, a, 0.0) };
    let upper = if k == n { 1.0 } else { beta_quantile(kf + 1.0, nf - kf, 1.0 - a, 1.0) };
    Interval { estimate, lower: lower.min(estimate), upper: upper.max(estimate) }
}

/// Quantile of the unit-rate Gamma distribution; `shape` must be >= 1.
fn gamma_quantile(shape: f64, p: f64) -> f64 {
    if p >= 1.0 {
        return f64::INFINITY;
    }
    if p <= 0.0 {
        return 0.0;
    }
    if shape > 1e6 {
        // statrs's Gamma CDF sums ~sqrt(shape) series terms (and never stops
        // past shape 2^53). Wilson–Hilferty's error falls as shape^-1.5 and
        // is below 1e-9 relative here for any usual confidence.
        let (z, c) = (Normal::standard().inverse_cdf(p), 1.0 / (9.0 * shape));
        return shape * (1.0 - c + z * c.sqrt()).max(0.0).powi(3);
    }
    let Ok(g) = Gamma::new(shape, 1.0) else { return f64::INFINITY };
    // Grow the bracket from the mean until it holds the quantile.
    let (mut lo, mut hi) = (0.0_f64, shape);
    while g.cdf(hi) < p && hi < 1e300 {
        (lo, hi) = (hi, 2.0 * hi);
    }
    invert_cdf(|x| g.cdf(x), p, lo, hi)
}

/// Exact (Garwood) two-sided interval for a Poisson rate: `events` seen over
/// `exposure` (e.g. healthy hours), with `(1 - confidence) / 2` in each tail.
///
/// Used for false alarms per healthy hour. The lower end is 0 when
/// `events = 0`; a confidence of 1 gives an upper end of +inf. Returns
/// `None` when `exposure` is not finite and positive: no rate can be
/// estimated from no time, and a made-up interval would read as a result.
pub fn poisson_rate(events: u64, exposure: f64, confidence: f64) -> Option<Interval> {
    if !(exposure.is_finite() && exposure > 0.0) {
        return None;
    }
    let (a, k) = (half_alpha(confidence), events as f64);
    // Gamma(k, 1) quantiles are the ChiSq(2k) quantiles halved.
    let lower = if events == 0 { 0.0 } else { gamma_quantile(k, a) / exposure };
    let upper = gamma_quantile(k + 1.0, 1.0 - a) / exposure;
    Some(Interval { estimate: k / exposure, lower, upper })
}

/// Quantile `p` of already-sorted data by linear interpolation between
/// order statistics (Hyndman–Fan type 7, the default of numpy and R).
///
/// `p` is clamped to [0, 1]; `None` when `sorted` is empty or `p` is NaN.
/// Unsorted input gives a meaningless (but non-panicking) answer.
pub fn quantile(sorted: &[f64], p: f64) -> Option<f64> {
    if sorted.is_empty() || p.is_nan() {
        return None;
    }
    let last = sorted.len() - 1;
    let h = last as f64 * p.clamp(0.0, 1.0);
    let i = (h.floor() as usize).min(last);
    let j = (i + 1).min(last);
    Some(sorted[i] + (h - i as f64) * (sorted[j] - sorted[i]))
}

/// Summary of a sample such as detection delays.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Spread {
    /// Number of values.
    pub count: usize,
    /// Median (type-7 quantile 0.5).
    pub median: f64,
    /// 90th percentile (type-7 quantile 0.9).
    pub p90: f64,
    /// Largest value.
    pub max: f64,
}

/// Sorts `values` in place (by `f64::total_cmp`) and summarises them;
/// `None` when empty. Takes a slice, so a `&mut Vec<f64>` works as well.
///
/// NaNs are not removed: total order puts positive NaNs last, where they
/// would show as the max (and maybe p90), so callers should not pass them.
pub fn spread(values: &mut [f64]) -> Option<Spread> {
    values.sort_by(f64::total_cmp);
    Some(Spread {
        count: values.len(),
        median: quantile(values, 0.5)?,
        p90: quantile(values, 0.9)?,
        max: *values.last()?,
    })
}

/// One operating point of a detector: its threshold and the resulting
/// false-alarm and detection probabilities.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RocPoint {
    /// Detector threshold that gave this point.
    pub threshold: f64,
    /// False-alarm probability (x axis), in [0, 1].
    pub false_alarm: f64,
    /// Detection probability (y axis), in [0, 1].
    pub detection: f64,
}

/// Area under the ROC curve through `points`, by the trapezoid rule.
///
/// Points are sorted by false alarm, then detection, and the end points
/// (0, 0) and (1, 1) are added, so no points gives 0.5 (chance). The curve
/// is taken as piecewise linear between the evaluated thresholds, so with a
/// coarse threshold grid this only approximates the detector's true curve.
/// Points with a non-finite coordinate are skipped and the rest clamped to
/// [0, 1], so the answer is always in [0, 1].
pub fn auc(points: &[RocPoint]) -> f64 {
    let mut xy: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p.false_alarm.is_finite() && p.detection.is_finite())
        .map(|p| (p.false_alarm.clamp(0.0, 1.0), p.detection.clamp(0.0, 1.0)))
        .chain([(0.0, 0.0), (1.0, 1.0)])
        .collect();
    xy.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    xy.windows(2).map(|w| (w[1].0 - w[0].0) * (w[0].1 + w[1].1) / 2.0).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(got: f64, want: f64) {
        assert!((got - want).abs() <= 1e-6 * want.abs(), "got {got}, want {want}");
    }

    fn check(i: Interval, [estimate, lower, upper]: [f64; 3]) {
        close(i.estimate, estimate);
        close(i.lower, lower);
        close(i.upper, upper);
    }

    // References: R 4.2 binom.test / poisson.test (95% unless said), each also
    // checked with scipy beta.ppf / chi2.ppf. Where k = 0 the upper end has a
    // closed form: 1 - 0.025^(1/n), and -ln(0.025) / exposure.
    #[test]
    fn clopper_pearson_matches_r() {
        check(clopper_pearson(0, 10, 0.95), [0.0, 0.0, 0.308_497_107_8]);
        check(clopper_pearson(0, 100, 0.95), [0.0, 0.0, 0.036_216_692_65]);
        check(clopper_pearson(0, 2000, 0.95), [0.0, 0.0, 0.001_842_739_793]);
        check(clopper_pearson(0, 100_000, 0.95), [0.0, 0.0, 3.688_811_416e-5]);
        check(clopper_pearson(5, 20, 0.95), [0.25, 0.086_571_469_10, 0.491_045_871_7]);
        check(clopper_pearson(10, 10, 0.95), [1.0, 0.691_502_892_2, 1.0]);
        check(clopper_pearson(47, 1000, 0.95), [0.047, 0.034_735_062_27, 0.062_012_630_69]);
        check(clopper_pearson(5, 20, 0.90), [0.25, 0.104_080_835_9, 0.455_582_404_0]);
        // statrs's Beta::inverse_cdf alone is 2e-6 off here.
        check(clopper_pearson(2, 100_000, 0.99), [2e-5, 1.034_950_107e-6, 9.273_454_818e-5]);
    }

    #[test]
    fn clopper_pearson_edge_inputs() {
        assert_eq!(clopper_pearson(0, 0, 0.95), Interval { estimate: 0.0, lower: 0.0, upper: 1.0 });
        assert_eq!(clopper_pearson(12, 10, 0.95), clopper_pearson(10, 10, 0.95));
        assert_eq!(clopper_pearson(3, 7, f64::NAN), clopper_pearson(3, 7, 1.0));
        for (k, n) in [(3, 7), (1, u64::MAX), (u64::MAX / 2, u64::MAX)] {
            for c in [f64::NAN, -1.0, 0.0, 0.95, 1.0, f64::INFINITY] {
                let i = clopper_pearson(k, n, c);
                let ordered = 0.0 <= i.lower && i.lower <= i.estimate;
                assert!(ordered && i.estimate <= i.upper && i.upper <= 1.0, "{c}: {i:?}");
            }
        }
    }

    #[test]
    fn poisson_matches_r() {
        check(poisson_rate(0, 1.0, 0.95).unwrap(), [0.0, 0.0, 3.688_879_454]);
        check(poisson_rate(10, 2.0, 0.95).unwrap(), [5.0, 2.397_694_348, 9.195_178_021]);
        check(poisson_rate(10, 1.0, 0.95).unwrap(), [10.0, 4.795_388_696, 18.390_356_04]);
        check(poisson_rate(3, 0.5, 0.95).unwrap(), [6.0, 1.237_344_246, 17.534_546_14]);
        // statrs's Gamma::inverse_cdf alone is 0.5% off here.
        let i = poisson_rate(100_000, 3.0, 0.9999).unwrap();
        check(i, [100_000.0 / 3.0, 32_924.798_754_7, 33_745.344_779_5]);
        // Past the Wilson–Hilferty switch (shape > 1e6).
        let i = poisson_rate(10_000_000, 1.0, 0.95).unwrap();
        check(i, [1e7, 9_993_802.996_884_27, 10_006_199.897_731_5]);
    }

    #[test]
    fn poisson_edge_inputs() {
        for t in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert_eq!(poisson_rate(3, t, 0.95), None);
        }
        let i = poisson_rate(3, 2.0, f64::NAN).unwrap();
        assert_eq!((i.lower, i.upper), (0.0, f64::INFINITY));
        // Must return (the CDF series would never end), finite and ordered.
        let i = poisson_rate(u64::MAX, 1.0, 0.95).unwrap();
        assert!(i.lower <= i.estimate && i.estimate <= i.upper && i.upper.is_finite());
    }

    #[test]
    fn quantile_matches_numpy_type_7() {
        // By hand (h = 3p, interpolate x[floor h]..x[ceil h]); numpy.quantile
        // and R quantile agree.
        let x = [1.0, 2.0, 3.0, 4.0];
        for (p, want) in [(0.0, 1.0), (0.25, 1.75), (0.5, 2.5), (0.9, 3.7), (1.0, 4.0)] {
            close(quantile(&x, p).unwrap(), want);
        }
        let y = [1.0, 3.0, 7.0, 8.0, 20.0];
        for (p, want) in [(0.1, 1.8), (0.5, 7.0), (0.9, 15.2)] {
            close(quantile(&y, p).unwrap(), want);
        }
        assert_eq!(quantile(&[5.0], 0.3), Some(5.0));
        assert_eq!(quantile(&[], 0.5), None);
        assert_eq!(quantile(&x, f64::NAN), None);
        assert_eq!(quantile(&x, 7.0), Some(4.0));
    }

    #[test]
    fn spread_sorts_first() {
        let mut v = vec![20.0, 7.0, 1.0, 8.0, 3.0];
        let s = spread(&mut v).unwrap();
        assert_eq!((s.count, s.median, s.max), (5, 7.0, 20.0));
        close(s.p90, 15.2);
        assert_eq!(v, [1.0, 3.0, 7.0, 8.0, 20.0]);
        assert_eq!(spread(&mut Vec::new()), None);
    }

    #[test]
    fn auc_known_areas() {
        let pt = |false_alarm, detection| RocPoint { threshold: 0.0, false_alarm, detection };
        assert_eq!(auc(&[pt(0.0, 1.0)]), 1.0);
        assert_eq!(auc(&[pt(0.5, 0.5), pt(0.25, 0.25)]), 0.5);
        assert_eq!(auc(&[]), 0.5);
        // (0,0)-(0.2,0.6)-(1,1): 0.2*0.6/2 + 0.8*1.6/2.
        close(auc(&[pt(0.2, 0.6)]), 0.06 + 0.64);
        // Unsorted input, with a vertical step at x = 0.2 that adds no area:
        // 0.2*0.3/2 + 0 + 0.3*1.5/2 + 0.5*1.9/2.
        close(auc(&[pt(0.5, 0.9), pt(0.2, 0.6), pt(0.2, 0.3)]), 0.03 + 0.225 + 0.475);
        assert_eq!(auc(&[pt(f64::NAN, 0.3), pt(0.0, 1.0)]), 1.0);
        assert_eq!(auc(&[pt(-1.0, 2.0)]), 1.0);
    }
}
