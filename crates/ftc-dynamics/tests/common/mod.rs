#![allow(dead_code)]
//! Shared helpers: the fixtures, the reference JSON files, error measures and
//! pseudo-random numbers.

use std::path::{Component, Path, PathBuf};

use nalgebra::{DMatrix, DVector};
use serde_json::Value;

/// The environment variable naming the folder of reference data.
pub const REFERENCE_ENV: &str = "FTC_REFERENCE_DIR";

/// A file under `tests/fixtures`.
pub fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures").join(name)
}

/// The text of a file under `tests/fixtures`; panics naming the file.
pub fn fixture_text(name: &str) -> String {
    let path = fixture(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("fixture {} cannot be read: {e}", path.display()))
}

/// `path` with `.` and `dir/..` taken out, for messages.
fn tidy(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir if matches!(out.components().next_back(), Some(Component::Normal(_))) => {
                out.pop();
            }
            c => out.push(c),
        }
    }
    out
}

/// `$FTC_REFERENCE_DIR`, else `shared/reference` beside the repository.
pub fn reference_dir() -> PathBuf {
    match std::env::var_os(REFERENCE_ENV) {
        Some(d) => PathBuf::from(d),
        None => tidy(Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/reference"))),
    }
}

/// Parsed reference file. When it is missing the test fails saying which
/// file, where it looked and how to point it elsewhere.
pub fn load(name: &str) -> Value {
    let dir = reference_dir();
    let path = dir.join(name);
    let looked = match std::env::var_os(REFERENCE_ENV) {
        Some(_) => format!("in {} (from {REFERENCE_ENV})", dir.display()),
        None => format!("in {} (shared/reference beside the repository; {REFERENCE_ENV} is not set)", dir.display()),
    };
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!("reference data missing: {name} is not readable {looked}: {e}. This test compares against it; set {REFERENCE_ENV} to the folder that holds {name}")
    });
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("reference file {} is not JSON: {e}", path.display()))
}

/// A JSON array of numbers as a vector; panics showing the value otherwise.
pub fn vector(v: &Value) -> DVector<f64> {
    let items = v.as_array().unwrap_or_else(|| panic!("reference value is not an array: {v}"));
    DVector::from_iterator(items.len(), items.iter().map(|x| x.as_f64().unwrap_or_else(|| panic!("reference value is not a number: {x}"))))
}

/// A JSON array of rows as a matrix; panics showing the value otherwise.
pub fn matrix(v: &Value) -> DMatrix<f64> {
    let rows: Vec<DVector<f64>> = v.as_array().unwrap_or_else(|| panic!("reference value is not an array of rows: {v}")).iter().map(vector).collect();
    assert!(!rows.is_empty() && rows.iter().all(|r| r.len() == rows[0].len()), "reference matrix is empty or ragged: {v}");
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
