//! The reference data of `shared/reference` (dynamics values from the Robotics Toolbox for
//! Python and from the Armstrong model): found beside the repository or through
//! `$FTC_REFERENCE_DIR`, and when missing the test says plainly what it needs and where it
//! looked.

use std::path::PathBuf;

use serde_json::Value;

/// The environment variable naming the folder of reference data.
pub const REFERENCE_ENV: &str = "FTC_REFERENCE_DIR";

/// `$FTC_REFERENCE_DIR`, else `shared/reference` beside the repository.
pub fn reference_dir() -> PathBuf {
    match std::env::var_os(REFERENCE_ENV) {
        Some(d) => PathBuf::from(d),
        None => crate::tidy(&crate::repo_root().join("../shared/reference")),
    }
}

/// The parsed reference file `name`; when it is missing the test fails saying which file,
/// where it looked and how to point it elsewhere.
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

/// A JSON array of numbers; panics showing the value otherwise.
pub fn numbers(v: &Value) -> Vec<f64> {
    let items = v.as_array().unwrap_or_else(|| panic!("reference value is not an array: {v}"));
    items.iter().map(|x| x.as_f64().unwrap_or_else(|| panic!("reference value is not a number: {x}"))).collect()
}

/// A JSON array of rows of numbers, not ragged; panics showing the value otherwise.
pub fn rows(v: &Value) -> Vec<Vec<f64>> {
    let rows: Vec<Vec<f64>> = v.as_array().unwrap_or_else(|| panic!("reference value is not an array of rows: {v}")).iter().map(numbers).collect();
    assert!(!rows.is_empty() && rows.iter().all(|r| r.len() == rows[0].len()), "reference matrix is empty or ragged: {v}");
    rows
}
