#![allow(dead_code)]
//! Shared helpers: the fixtures, the reference JSON files, error measures and
//! pseudo-random numbers.

use std::path::PathBuf;

use nalgebra::{DMatrix, DVector};
use serde_json::Value;

/// A file under `tests/fixtures`.
pub fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures").join(name)
}

/// The text of a file under `tests/fixtures`; panics naming the file.
pub fn fixture_text(name: &str) -> String {
    let path = fixture(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("fixture {} cannot be read: {e}", path.display()))
}

/// Parsed reference file (see `ftc_test_support::reference`).
pub fn load(name: &str) -> Value {
    ftc_test_support::reference::load(name)
}

/// A JSON array of numbers as a vector; panics showing the value otherwise.
pub fn vector(v: &Value) -> DVector<f64> {
    DVector::from_vec(ftc_test_support::reference::numbers(v))
}

/// A JSON array of rows as a matrix; panics showing the value otherwise.
pub fn matrix(v: &Value) -> DMatrix<f64> {
    let rows = ftc_test_support::reference::rows(v);
    DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
}

/// A vector as a one-column matrix.
pub fn col(v: &DVector<f64>) -> DMatrix<f64> {
    DMatrix::from_column_slice(v.len(), 1, v.as_slice())
}

/// max |a - b| / max(1, |b|) over the entries.
pub fn rel_err(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    assert_eq!(a.shape(), b.shape());
    a.iter().zip(b.iter()).map(|(x, y)| (x - y).abs() / y.abs().max(1.0)).fold(0.0, f64::max)
}

pub fn rel_err_v(a: &DVector<f64>, b: &DVector<f64>) -> f64 {
    rel_err(&col(a), &col(b))
}

/// Deterministic pseudo-random numbers in [-1, 1) (xorshift; no extra dependency).
pub fn uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut s = seed;
    move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}
