//! Min/max decimation of a recording before it is drawn.
//!
//! A 40 s run has 40 001 samples per series, far more than the ~1100 pixel columns of a plot,
//! and pushing them all through the rasteriser would blow the time budget of `ftc paper`. Taking
//! every n-th sample, or a mean per bucket, would silently smooth chattering away; keeping the
//! minimum and the maximum of each bucket keeps it visible as a band, at the plot's resolution.
//!
//! Samples that cannot be drawn (NaN, infinities, magnitudes beyond [`LIMIT`]) are skipped, and a
//! bucket with none left splits the line: a gap in the data shows as a gap rather than being
//! bridged by a straight line.

use ftc_core::sim::Recording;

/// About one min/max pair per pixel column of the widest plot area.
pub(crate) const BUCKETS: usize = 1600;

/// Larger magnitudes are treated like NaN: they would overflow the axis span computations.
pub(crate) const LIMIT: f64 = 1e300;

/// Polyline pieces of one series, in time order; a bucket without any drawable sample ends one.
pub(crate) type Segments = Vec<Vec<(f64, f64)>>;

/// Min/max decimation of every column of `rec` against its `t` column into at most
/// `2 * buckets` points each, in time order, indexed like `rec.columns()` (no `t`: every column
/// empty). A recording of at most `2 * buckets` rows keeps every drawable sample.
///
/// All columns go in one sequential pass because the table is row-major: a strided walk per
/// column would cost a cache miss per sample.
pub(crate) fn min_max(rec: &Recording, buckets: usize) -> Vec<Segments> {
    let (n, w) = (rec.rows(), rec.width());
    let Some(jt) = rec.column_index("t") else {
        return vec![Vec::new(); w];
    };
    let b = if n <= 2 * buckets { n } else { buckets };
    let mut done: Vec<Segments> = vec![Vec::new(); w];
    let mut current: Vec<Vec<(f64, f64)>> = vec![Vec::with_capacity(2 * b); w];
    let mut min = vec![(0usize, f64::INFINITY); w];
    let mut max = vec![(0usize, f64::NEG_INFINITY); w];
    for k in 0..b {
        min.fill((0, f64::INFINITY));
        max.fill((0, f64::NEG_INFINITY));
        for i in k * n / b..(k + 1) * n / b {
            let row = rec.row(i);
            if row[jt].abs() > LIMIT || row[jt].is_nan() {
                continue;
            }
            for (j, &y) in row.iter().enumerate() {
                // The LIMIT test also rejects NaN (all comparisons with NaN are false).
                if y < min[j].1 && y.abs() <= LIMIT {
                    min[j] = (i, y);
                }
                if y > max[j].1 && y.abs() <= LIMIT {
                    max[j] = (i, y);
                }
            }
        }
        for j in 0..w {
            let (lo, hi) = (min[j], max[j]);
            if lo.1.is_finite() {
                let (first, second) = if lo.0 <= hi.0 { (lo, hi) } else { (hi, lo) };
                current[j].push((rec.row(first.0)[jt], first.1));
                if second.0 != first.0 {
                    current[j].push((rec.row(second.0)[jt], second.1));
                }
            } else if !current[j].is_empty() {
                done[j].push(std::mem::take(&mut current[j]));
            }
        }
    }
    for (d, c) in done.iter_mut().zip(current) {
        if !c.is_empty() {
            d.push(c);
        }
    }
    done
}

#[cfg(test)]
mod tests {
    use super::*;
    use ftc_core::sim::recording::ColumnSpec;

    /// A recording with a `t` column and the given series as columns `y0`, `y1`, ...
    fn recording(t: &[f64], series: &[Vec<f64>]) -> Recording {
        let mut specs = vec![ColumnSpec { name: "t".into(), unit: "s" }];
        specs.extend((0..series.len()).map(|j| ColumnSpec { name: format!("y{j}"), unit: "" }));
        let mut rec = Recording::with_capacity(specs, t.len());
        for (i, &ti) in t.iter().enumerate() {
            let row = rec.push_row();
            row[0] = ti;
            for (j, s) in series.iter().enumerate() {
                row[j + 1] = s[i];
            }
        }
        rec
    }

    /// The decimation written out plainly, one series and one bucket at a time: the drawable
    /// samples of the bucket, the first index of their minimum and of their maximum, in time
    /// order; an empty bucket ends the current piece.
    fn direct(t: &[f64], y: &[f64], buckets: usize) -> Segments {
        let n = t.len();
        let b = if n <= 2 * buckets { n } else { buckets };
        let drawable = |v: f64| v.is_finite() && v.abs() <= LIMIT;
        let (mut pieces, mut piece) = (Vec::new(), Vec::new());
        for k in 0..b {
            let idx: Vec<usize> =
                (k * n / b..(k + 1) * n / b).filter(|&i| drawable(t[i]) && drawable(y[i])).collect();
            if idx.is_empty() {
                if !piece.is_empty() {
                    pieces.push(std::mem::take(&mut piece));
                }
                continue;
            }
            let lo = idx.iter().map(|&i| y[i]).fold(f64::INFINITY, f64::min);
            let hi = idx.iter().map(|&i| y[i]).fold(f64::NEG_INFINITY, f64::max);
            let first = |v: f64| idx.iter().copied().find(|&i| y[i] == v).expect("present");
            let (a, c) = (first(lo), first(hi));
            let mut keep = vec![a.min(c), a.max(c)];
            keep.dedup();
            piece.extend(keep.into_iter().map(|i| (t[i], y[i])));
        }
        if !piece.is_empty() {
            pieces.push(piece);
        }
        pieces
    }

    /// Deterministic noise in [-1, 1).
    fn noise(n: usize, seed: u64) -> Vec<f64> {
        let mut s = seed;
        (0..n)
            .map(|_| {
                s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                (s >> 11) as f64 / (1u64 << 52) as f64 - 1.0
            })
            .collect()
    }

    fn times(n: usize) -> Vec<f64> {
        (0..n).map(|i| i as f64 * 1e-3).collect()
    }

    #[test]
    fn min_and_max_of_each_bucket_match_a_direct_computation() {
        let n = 10_007;
        let t = times(n);
        let smooth: Vec<f64> = t.iter().map(|t| (7.0 * t).sin()).collect();
        let chatter = noise(n, 1);
        let mut holes = noise(n, 2);
        for (i, v) in holes.iter_mut().enumerate() {
            match i % 97 {
                3 => *v = f64::NAN,
                5 => *v = f64::INFINITY,
                8 => *v = -2e300,
                _ => {}
            }
        }
        // Ties: the first of equal extremes is the one kept.
        let steps: Vec<f64> = (0..n).map(|i| (i / 50) as f64 % 3.0).collect();
        let series = [smooth, chatter, holes, steps];
        let rec = recording(&t, &series);
        for buckets in [1, 37, 400, 5000] {
            let got = min_max(&rec, buckets);
            assert_eq!(got[0], direct(&t, &t, buckets), "t itself, {buckets} buckets");
            for (j, y) in series.iter().enumerate() {
                assert_eq!(got[j + 1], direct(&t, y, buckets), "y{j}, {buckets} buckets");
            }
        }
    }

    #[test]
    fn a_bucket_without_a_finite_sample_splits_the_line() {
        let (n, buckets) = (1000, 10);
        let t = times(n);
        let mut y: Vec<f64> = t.iter().map(|t| t.cos()).collect();
        // All of bucket 4 (rows 400..500) is lost; one NaN in bucket 7 is only skipped.
        y[400..500].fill(f64::NAN);
        y[750] = f64::NAN;
        let got = &min_max(&recording(&t, &[y.clone()]), buckets)[1];
        assert_eq!(got.len(), 2, "two pieces around the empty bucket: {got:?}");
        assert!(got[0].iter().all(|p| p.0 < 0.4) && got[1].iter().all(|p| p.0 >= 0.5));
        assert_eq!(got.iter().map(Vec::len).sum::<usize>(), 9 * 2);
        assert_eq!(*got, direct(&t, &y, buckets));
    }

    #[test]
    fn values_beyond_the_limit_are_treated_like_nan() {
        let (n, buckets) = (1000, 10);
        let t = times(n);
        let base: Vec<f64> = t.iter().map(|t| t.cos()).collect();
        let (mut nan, mut huge) = (base.clone(), base);
        nan[400..500].fill(f64::NAN);
        nan[750] = f64::NAN;
        huge[400..500].iter_mut().enumerate().for_each(|(i, v)| *v = if i % 2 == 0 { 1e301 } else { -1e301 });
        huge[750] = -f64::MAX;
        let rec = recording(&t, &[nan, huge]);
        let got = min_max(&rec, buckets);
        assert_eq!(got[2], got[1]);
        assert_eq!(got[2].len(), 2);
        // A time beyond the limit drops its whole row.
        let mut t_bad = t.clone();
        t_bad[10] = 2e300;
        let got = min_max(&recording(&t_bad, &[t.clone()]), 500);
        assert!(got[1].iter().flatten().all(|p| p.1 != t[10]), "row 10 was kept");
    }

    #[test]
    fn a_series_no_longer_than_two_points_per_bucket_is_kept_as_is() {
        for n in [1, 2, 50, 2 * BUCKETS] {
            let t = times(n);
            let y = noise(n, 3);
            let got = &min_max(&recording(&t, &[y.clone()]), BUCKETS)[1];
            let all: Vec<(f64, f64)> = t.iter().copied().zip(y).collect();
            assert_eq!(*got, vec![all], "{n} samples");
        }
    }

    #[test]
    fn a_long_series_is_reduced_to_two_points_per_bucket() {
        let n = 40_001;
        let t = times(n);
        let got = &min_max(&recording(&t, &[noise(n, 4)]), BUCKETS)[1];
        assert_eq!(got.len(), 1);
        assert_eq!(got[0].len(), 2 * BUCKETS);
        assert!(got[0].windows(2).all(|w| w[0].0 < w[1].0), "not in time order");
    }

    #[test]
    fn without_a_time_column_nothing_is_drawn() {
        let specs = vec![ColumnSpec { name: "q1".into(), unit: "rad" }];
        let mut rec = Recording::with_capacity(specs, 3);
        for _ in 0..3 {
            rec.push_row()[0] = 1.0;
        }
        assert_eq!(min_max(&rec, BUCKETS), vec![Segments::new()]);
    }
}
