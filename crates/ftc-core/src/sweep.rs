//! Sweeps: a base scenario and the axes to vary (a grid over listed values, or seeded random
//! sampling over ranges) of any scenario field, addressed by its TOML key path.

use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

use crate::scenario::Scenario;

/// How the cases are made from the axes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SweepMode {
    /// Every combination of the axes' values (the last axis varies fastest).
    Grid,
    /// `samples` cases, each axis drawn uniformly from its range or its values.
    Random,
}

/// One varied field: `path` is a TOML key path such as `controllers.gfxtsmc.k1` or
/// `faults[0].onset`; give `values`, or a `range` with `steps` (grid) or without (random).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    /// The scenario field, as a TOML key path.
    pub path: String,
    /// The values to take (finite, at least one); they win over `range`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub values: Option<Vec<f64>>,
    /// `[low, high]`, low <= high.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub range: Option<[f64; 2]>,
    /// Grid mode: evenly spaced values over `range`, both ends included (1: `low` only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steps: Option<usize>,
}

/// A sweep file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Names the sweep's outputs.
    pub name: String,
    /// Built-in scenario to start from...
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base: Option<String>,
    /// ...or a scenario file, relative to the sweep file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base_file: Option<String>,
    /// Grid or random.
    pub mode: SweepMode,
    /// Random mode: number of cases, 1..=[`MAX_CASES`].
    #[serde(default)]
    pub samples: usize,
    /// Random mode: the generator's seed.
    #[serde(default)]
    pub seed: u64,
    /// The varied fields, at least one.
    pub axes: Vec<Axis>,
}

/// One case: its index in the sweep and one value per axis.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// 0-based position in the sweep.
    pub index: usize,
    /// The value of each axis, in the axes' order.
    pub values: Vec<f64>,
}

/// Largest sweep accepted (a typo in `steps` should not try to allocate a billion cases).
pub const MAX_CASES: usize = 10_000_000;

/// A sweep file that does not define a set of cases.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field}: {message}")]
pub struct SweepError {
    /// The sweep file's key, e.g. `axes[1].steps`.
    pub field: String,
    /// What is wrong.
    pub message: String,
}

fn err(field: impl Into<String>, message: impl Into<String>) -> SweepError {
    SweepError { field: field.into(), message: message.into() }
}

impl SweepSpec {
    fn axis_values(&self, i: usize) -> Result<Vec<f64>, SweepError> {
        let a = &self.axes[i];
        let f = format!("axes[{i}]");
        if let Some(v) = &a.values {
            if v.is_empty() || v.iter().any(|x| !x.is_finite()) {
                return Err(err(format!("{f}.values"), "must be a non-empty list of finite numbers"));
            }
            return Ok(v.clone());
        }
        let Some([lo, hi]) = a.range else { return Err(err(&f, "give `values`, or a `range` = [low, high]")) };
        if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
            return Err(err(format!("{f}.range"), format!("[{lo}, {hi}] must be finite with low <= high")));
        }
        match (self.mode, a.steps) {
            (SweepMode::Grid, Some(n)) if n >= 2 => Ok((0..n).map(|k| lo + (hi - lo) * k as f64 / (n - 1) as f64).collect()),
            (SweepMode::Grid, Some(1)) => Ok(vec![lo]),
            (SweepMode::Grid, _) => Err(err(format!("{f}.steps"), "a grid over a range needs `steps` >= 1")),
            (SweepMode::Random, _) => Ok(vec![lo, hi]),
        }
    }

    /// Every case, in index order; deterministic for a given file.
    pub fn cases(&self) -> Result<Vec<Case>, SweepError> {
        if self.axes.is_empty() {
            return Err(err("axes", "list at least one axis to vary"));
        }
        if self.base.is_some() == self.base_file.is_some() {
            return Err(err("base", "give exactly one of `base` (a built-in scenario) or `base_file`"));
        }
        let lists: Vec<Vec<f64>> = (0..self.axes.len()).map(|i| self.axis_values(i)).collect::<Result<_, _>>()?;
        match self.mode {
            SweepMode::Grid => {
                let total = lists.iter().try_fold(1usize, |n, l| n.checked_mul(l.len())).filter(|&n| n <= MAX_CASES);
                let total = total.ok_or_else(|| err("axes", format!("the grid has more than {MAX_CASES} cases")))?;
                Ok((0..total)
                    .map(|index| {
                        let mut rest = index;
                        let mut values = vec![0.0; lists.len()];
                        for (a, l) in lists.iter().enumerate().rev() {
                            values[a] = l[rest % l.len()];
                            rest /= l.len();
                        }
                        Case { index, values }
                    })
                    .collect())
            }
            SweepMode::Random => {
                if self.samples == 0 || self.samples > MAX_CASES {
                    return Err(err("samples", format!("{} must be 1..={MAX_CASES}", self.samples)));
                }
                let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(self.seed);
                Ok((0..self.samples)
                    .map(|index| {
                        let values = self
                            .axes
                            .iter()
                            .zip(&lists)
                            .map(|(a, l)| if a.values.is_some() { l[rng.random_range(0..l.len())] } else { l[0] + (l[1] - l[0]) * rng.random::<f64>() })
                            .collect();
                        Case { index, values }
                    })
                    .collect())
            }
        }
    }
}

/// Why a key path does not lead to a number of the scenario.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KeyPathError {
    /// `faults[x]`: the index is not a number.
    #[error("'{segment}' has a bad index")]
    BadIndex {
        /// The path segment.
        segment: String,
    },
    /// A key below something that is not a table.
    #[error("'{at}' is not a table")]
    NotTable {
        /// The path so far.
        at: String,
    },
    /// No such key.
    #[error("no key '{key}' at '{at}'; keys there: {}", .keys.join(", "))]
    NoKey {
        /// The missing key.
        key: String,
        /// The path so far.
        at: String,
        /// The keys there are.
        keys: Vec<String>,
    },
    /// An index into something that is not a list.
    #[error("'{at}' is not a list")]
    NotList {
        /// The path so far.
        at: String,
    },
    /// An index past the end.
    #[error("'{at}' has {len} entries; index {index} is out of range")]
    OutOfRange {
        /// The path so far.
        at: String,
        /// Entries there.
        len: usize,
        /// The index given.
        index: usize,
    },
    /// A fractional value for an integer field.
    #[error("'{path}' holds an integer; {value} is not one")]
    NotInteger {
        /// The key path.
        path: String,
        /// The value given.
        value: f64,
    },
    /// The path leads to something other than a number.
    #[error("'{path}' holds {found}, not a number")]
    NotNumber {
        /// The key path.
        path: String,
        /// What it holds (`string`, `table`, ...).
        found: &'static str,
    },
    /// The scenario with the values set is not a scenario any more.
    #[error("{0}")]
    Toml(String),
}

/// The value at a sweep key path (`controllers.gfxtsmc.k1`, `faults[1].onset`) of a
/// scenario's TOML tree, or what is missing there (also used by the Python `Scenario[key]`).
pub fn value_at<'v>(root: &'v mut toml::Value, path: &str) -> Result<&'v mut toml::Value, KeyPathError> {
    let mut cur = root;
    let mut walked = String::new();
    for seg in path.split('.') {
        let (key, idx) = match seg.split_once('[') {
            Some((k, rest)) => (k, Some(rest.trim_end_matches(']').parse::<usize>().map_err(|_| KeyPathError::BadIndex { segment: seg.to_string() })?)),
            None => (seg, None),
        };
        let table = cur.as_table_mut().ok_or_else(|| KeyPathError::NotTable { at: walked.clone() })?;
        let keys: Vec<String> = table.keys().cloned().collect();
        cur = table.get_mut(key).ok_or_else(|| KeyPathError::NoKey { key: key.to_string(), at: walked.clone(), keys })?;
        walked = if walked.is_empty() { key.to_string() } else { format!("{walked}.{key}") };
        if let Some(i) = idx {
            let arr = cur.as_array_mut().ok_or_else(|| KeyPathError::NotList { at: walked.clone() })?;
            let n = arr.len();
            cur = arr.get_mut(i).ok_or_else(|| KeyPathError::OutOfRange { at: walked.clone(), len: n, index: i })?;
            walked = format!("{walked}[{i}]");
        }
    }
    Ok(cur)
}

fn set_path(root: &mut toml::Value, path: &str, value: f64) -> Result<(), KeyPathError> {
    match value_at(root, path)? {
        toml::Value::Float(f) => *f = value,
        toml::Value::Integer(n) if value.fract() == 0.0 && value.abs() < 9e15 => *n = value as i64,
        toml::Value::Integer(_) => return Err(KeyPathError::NotInteger { path: path.to_string(), value }),
        other => return Err(KeyPathError::NotNumber { path: path.to_string(), found: other.type_str() }),
    }
    Ok(())
}

/// The base scenario with each axis set to its value of this case.
pub fn apply(base: &Scenario, axes: &[Axis], case: &Case) -> Result<Scenario, KeyPathError> {
    let mut v = toml::Value::try_from(base).map_err(|e| KeyPathError::Toml(e.to_string()))?;
    for (a, x) in axes.iter().zip(&case.values) {
        set_path(&mut v, &a.path, *x)?;
    }
    let mut s: Scenario = v.try_into().map_err(|e: toml::de::Error| KeyPathError::Toml(e.to_string()))?;
    s.name = format!("{}#{}", base.name, case.index);
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(mode: SweepMode, axes: Vec<Axis>) -> SweepSpec {
        SweepSpec { name: "t".into(), base: Some("paper-fault".into()), base_file: None, mode, samples: 50, seed: 7, axes }
    }

    fn axis(path: &str, values: Option<Vec<f64>>, range: Option<[f64; 2]>, steps: Option<usize>) -> Axis {
        Axis { path: path.into(), values, range, steps }
    }

    #[test]
    fn grid_is_the_product_with_the_last_axis_fastest() {
        let s = spec(SweepMode::Grid, vec![axis("controllers.gfxtsmc.k1", Some(vec![1.0, 2.0]), None, None), axis("faults[0].onset", None, Some([5.0, 15.0]), Some(3))]);
        let c = s.cases().unwrap();
        assert_eq!(c.len(), 6);
        assert_eq!(c[1].values, vec![1.0, 10.0]);
        assert_eq!(c[5].values, vec![2.0, 15.0]);
    }

    #[test]
    fn random_cases_are_reproducible_and_in_range() {
        let s = spec(SweepMode::Random, vec![axis("controllers.gfxtsmc.k1", None, Some([1.0, 4.0]), None)]);
        let (a, b) = (s.cases().unwrap(), s.cases().unwrap());
        assert_eq!(a, b);
        assert!(a.iter().all(|c| (1.0..=4.0).contains(&c.values[0])));
        assert!(a.iter().any(|c| c.values[0] != a[0].values[0]));
    }

    #[test]
    fn apply_sets_the_field_and_rejects_bad_paths() {
        let base = Scenario::paper_fault();
        let axes = vec![axis("controllers.gfxtsmc.k1", Some(vec![2.5]), None, None), axis("observers.fxtsosmo.substeps", Some(vec![20.0]), None, None)];
        let s = apply(&base, &axes, &Case { index: 3, values: vec![2.5, 20.0] }).unwrap();
        assert_eq!(s.controllers.gfxtsmc.k1, 2.5);
        assert_eq!(s.observers.fxtsosmo.substeps, 20);
        let bad = vec![axis("controllers.gfxtsmc.kk", Some(vec![1.0]), None, None)];
        let e = apply(&base, &bad, &Case { index: 0, values: vec![1.0] }).unwrap_err().to_string();
        assert!(e.contains("no key 'kk'") && e.contains("k1"), "{e}");
        let bad = vec![axis("observers.fxtsosmo.substeps", Some(vec![2.5]), None, None)];
        assert!(apply(&base, &bad, &Case { index: 0, values: vec![2.5] }).unwrap_err().to_string().contains("integer"));
        let bad = vec![axis("faults[9].onset", Some(vec![1.0]), None, None)];
        assert!(apply(&base, &bad, &Case { index: 0, values: vec![1.0] }).unwrap_err().to_string().contains("out of range"));
    }
}
