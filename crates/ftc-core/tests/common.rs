//! Shared helpers for the integration tests.
#![allow(dead_code)]

pub use ftc_test_support::reference::{load as load_json, numbers as vec_of, rows as mat_of};

/// Largest |a - b| / max(1, |b|) — the metric the reference README uses.
pub fn max_rel_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| (x - y).abs() / y.abs().max(1.0)).fold(0.0, f64::max)
}
