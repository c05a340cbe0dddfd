//! The threshold grid of a campaign raises, at every threshold, exactly the alarms a
//! `FaultDetector` at that threshold raises, and scores them as a campaign reads them.

use ftc_core::metrics::{GridDetector, GridStatistic, ThresholdGridRecorder, ThresholdOutcome};
use ftc_core::observer::FaultDetector;
use nalgebra::SVector;
use proptest::prelude::*;

/// One detector per threshold, run over the same samples and scored by hand: an alarm raised
/// before `scored_from` is not scored.
fn by_detectors(thresholds: &[f64], dwell: f64, onsets: [Option<f64>; 2], scored_from: f64, samples: &[(f64, [f64; 2])]) -> Vec<ThresholdOutcome> {
    let first_onset = onsets.iter().flatten().copied().fold(f64::INFINITY, f64::min);
    thresholds
        .iter()
        .map(|&theta| {
            let mut d = FaultDetector::<2>::new(SVector::repeat(theta), dwell);
            let mut o = ThresholdOutcome::default();
            for (t, r) in samples {
                d.update(*t, &SVector::from(*r));
                for j in (0..2).filter(|&j| d.raised()[j] && *t >= scored_from) {
                    if *t < first_onset {
                        o.false_alarms += 1;
                        continue;
                    }
                    if o.first_joint.is_none() {
                        o.first_joint = Some(j + 1);
                        o.first_time = Some(*t);
                    }
                    if o.detection.is_none() && onsets[j].is_some_and(|tf| *t >= tf) {
                        o.detection = Some(*t);
                    }
                }
            }
            o
        })
        .collect()
}

fn by_grid(thresholds: &[f64], dwell: f64, onsets: [Option<f64>; 2], scored_from: f64, samples: &[(f64, [f64; 2])]) -> Vec<ThresholdOutcome> {
    let mut g = ThresholdGridRecorder::<2>::new(vec![GridDetector { slot: 0, thresholds: thresholds.to_vec(), statistic: GridStatistic::Residual }], dwell, onsets, scored_from);
    for (t, r) in samples {
        g.update(0, *t, r);
    }
    g.outcomes()[0].clone()
}

/// The adaptive variant: every threshold raised by a bound that moves sample by sample, on
/// both sides (a grid of FaultDetector::update_with_margin).
fn adaptive_by_detectors(thresholds: &[f64], dwell: f64, samples: &[(f64, [f64; 2], [f64; 2])]) -> Vec<u32> {
    thresholds
        .iter()
        .map(|&theta| {
            let mut d = FaultDetector::<2>::new(SVector::repeat(theta), dwell);
            let mut raised = 0;
            for (t, r, b) in samples {
                d.update_with_margin(*t, &SVector::from(*r), &SVector::from(*b));
                raised += d.raised().iter().filter(|&&x| x).count() as u32;
            }
            raised
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]
    #[test]
    fn adaptive_grid_equals_one_detector_with_margin_per_threshold(
        raw in prop::collection::vec((-5.0f64..5.0, -5.0f64..5.0, 0.0f64..3.0, 0.0f64..3.0), 1..300),
        mut thresholds in prop::collection::vec(0.05f64..4.5, 1..12),
        dwell_samples in 0usize..6,
    ) {
        thresholds.sort_by(f64::total_cmp);
        thresholds.dedup();
        let h = 1e-3;
        let samples: Vec<(f64, [f64; 2], [f64; 2])> = raw.iter().enumerate().map(|(k, &(a, b, ba, bb))| (k as f64 * h, [a, b], [ba, bb])).collect();
        let dwell = dwell_samples as f64 * h;
        // No fault: every raise is a false alarm, counted per threshold.
        let mut g = ThresholdGridRecorder::<2>::new(vec![GridDetector { slot: 0, thresholds: thresholds.clone(), statistic: GridStatistic::ResidualOverBound }], dwell, [None, None], 0.0);
        for (t, r, b) in &samples {
            g.update_with_bound(0, *t, r, b);
        }
        let by_grid: Vec<u32> = g.outcomes()[0].iter().map(|o| o.false_alarms).collect();
        prop_assert_eq!(by_grid, adaptive_by_detectors(&thresholds, dwell, &samples));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]
    #[test]
    fn grid_equals_one_detector_per_threshold(
        raw in prop::collection::vec((0.0f64..5.0, 0.0f64..5.0, any::<bool>()), 1..400),
        mut thresholds in prop::collection::vec(0.05f64..4.5, 1..12),
        dwell_samples in 0usize..6,
        onset0 in prop::option::of(0usize..400),
        onset1 in prop::option::of(0usize..400),
        scored_from in prop::option::of(0usize..400),
    ) {
        thresholds.sort_by(f64::total_cmp);
        thresholds.dedup();
        let h = 1e-3;
        // Some samples negative or NaN: |r| and NaN must behave as in FaultDetector.
        let samples: Vec<(f64, [f64; 2])> = raw.iter().enumerate().map(|(k, &(a, b, neg))| {
            let a = if neg { -a } else { a };
            let b = if k % 97 == 13 { f64::NAN } else { b };
            (k as f64 * h, [a, b])
        }).collect();
        let onsets = [onset0.map(|k| k as f64 * h), onset1.map(|k| k as f64 * h)];
        let dwell = dwell_samples as f64 * h;
        let from = scored_from.map_or(0.0, |k| k as f64 * h);
        prop_assert_eq!(by_grid(&thresholds, dwell, onsets, from, &samples), by_detectors(&thresholds, dwell, onsets, from, &samples));
    }
}

/// A residual held above some thresholds: the lower ones alarm after the dwell, the higher
/// never; a spike shorter than the dwell raises nothing.
#[test]
fn a_held_residual_alarms_below_it_after_the_dwell() {
    let h = 1e-3;
    let mut samples: Vec<(f64, [f64; 2])> = (0..100).map(|k| (k as f64 * h, [0.0, 0.0])).collect();
    samples[10].1[0] = 10.0; // one-sample spike, dwell 20 ms: no alarm
    for s in samples.iter_mut().skip(50) {
        s.1[1] = 1.5;
    }
    let out = by_grid(&[1.0, 2.0], 0.02, [None, Some(0.04)], 0.0, &samples);
    assert_eq!(out[0], ThresholdOutcome { false_alarms: 0, detection: Some(0.07), first_joint: Some(2), first_time: Some(0.07) });
    assert_eq!(out[1], ThresholdOutcome::default());
}

/// An alarm raised in the warm-up is not scored, however long it lasts; one raised after it
/// is: a residual of 1.5 from 10 ms on alarms at 30 ms, and again after a dip at 60 ms.
#[test]
fn an_alarm_raised_before_the_warmup_ends_is_not_scored() {
    let h = 1e-3;
    let samples: Vec<(f64, [f64; 2])> = (0..100).map(|k| (k as f64 * h, [if (10..60).contains(&k) || k >= 61 { 1.5 } else { 0.0 }, 0.0])).collect();
    let count = |from: f64| by_grid(&[1.0], 0.02, [None, None], from, &samples)[0].false_alarms;
    assert_eq!((count(0.0), count(0.03), count(0.031), count(0.09)), (2, 2, 1, 0));
}
