//! `ftc.Scenario`: a scenario as data, read from a built-in, a file or TOML text, changed by
//! sweep key path (`controllers.gfxtsmc.k1`, `faults[1].onset`), checked with every problem
//! reported at once (`ftc.ScenarioError.problems`).

use std::path::{Path, PathBuf};

use ftc_core::scenario::{PlantMismatch, Scenario as CoreScenario, ScenarioError as CoreError, ScenarioTextError};
use pyo3::exceptions::{PyKeyError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString};

use ftc_core::sweep::value_at;

use crate::ScenarioError;

/// One problem of a scenario: where (file, 1-based line, key path), the value found and what is allowed.
#[pyclass(module = "ftc._native", frozen, get_all)]
#[derive(Clone)]
pub struct Problem {
    pub file: Option<String>,
    pub line: Option<usize>,
    pub key: String,
    pub value: Option<String>,
    pub allowed: String,
}

#[pymethods]
impl Problem {
    fn __repr__(&self) -> String {
        format!("Problem(file={:?}, line={:?}, key={:?}, value={:?}, allowed={:?})", self.file, self.line, self.key, self.value, self.allowed)
    }

    /// `FILE:LINE: key: value: allowed`, as the CLI prints it.
    fn __str__(&self) -> String {
        let line = self.line.map_or("-".to_string(), |l| l.to_string());
        let value = self.value.as_deref().map_or(String::new(), |v| format!("{v}: "));
        format!("{}:{line}: {}: {value}{}", self.file.as_deref().unwrap_or("<scenario>"), self.key, self.allowed)
    }
}

/// A `ftc.ScenarioError` carrying `problems`; `summary` heads the message.
pub fn error(py: Python<'_>, summary: &str, problems: Vec<Problem>) -> PyErr {
    let lines: Vec<String> = problems.iter().map(Problem::__str__).collect();
    let err = ScenarioError::new_err(format!("{summary}:\n  {}", lines.join("\n  ")));
    let list: Vec<Py<Problem>> = problems.into_iter().filter_map(|p| Py::new(py, p).ok()).collect();
    if let Ok(l) = PyList::new(py, list) {
        let _ = err.value(py).setattr("problems", l);
    }
    err
}

fn one(py: Python<'_>, key: &str, value: Option<String>, allowed: String) -> PyErr {
    error(py, "scenario problem", vec![Problem { file: None, line: None, key: key.into(), value, allowed }])
}

/// The loader's diagnostics; a validation message `key = value: allowed` is split into its parts.
fn file_error(py: Python<'_>, e: ScenarioTextError) -> PyErr {
    let problems = e
        .diagnostics
        .iter()
        .map(|d| {
            let prefix = format!("{} = ", d.key);
            let (value, allowed) = match d.message.strip_prefix(&prefix).and_then(|rest| rest.split_once(": ")) {
                Some((v, a)) => (Some(v.to_string()), a.to_string()),
                None => (None, d.message.clone()),
            };
            Problem { file: Some(e.file.clone()), line: d.line, key: d.key.clone(), value, allowed }
        })
        .collect();
    error(py, &format!("{} problem(s) in {}", e.diagnostics.len(), e.file), problems)
}

/// A core scenario error as `ftc.ScenarioError` (invalid fields, unknown names, bad combinations).
pub fn core_error(py: Python<'_>, e: CoreError) -> PyErr {
    match e {
        CoreError::Invalid { scenario, errors } => error(
            py,
            &format!("scenario '{scenario}' is invalid"),
            errors.into_iter().map(|f| Problem { file: None, line: None, key: f.field, value: Some(f.value), allowed: f.allowed }).collect(),
        ),
        CoreError::UnknownName { what, name, valid } => one(py, what, Some(format!("'{name}'")), format!("must be one of {}", valid.join(", "))),
        CoreError::Combination(m) => one(py, "run", None, m),
    }
}

/// A scenario (SPEC section 2): robot, run choice, trajectory, faults, gains, timing. Items are
/// read and set by the key paths of sweeps: `s["controllers.gfxtsmc.k1"] = 2.0`, `s["faults[1].onset"]`.
#[pyclass(module = "ftc._native")]
#[derive(Clone)]
pub struct Scenario {
    pub inner: CoreScenario,
    /// Folder that the robot's DH / URDF paths are relative to.
    pub base_dir: PathBuf,
}

impl Scenario {
    fn from_text(py: Python<'_>, text: &str, label: &str, base_dir: PathBuf) -> PyResult<Self> {
        let inner = CoreScenario::from_toml(text, label).map_err(|e| file_error(py, e))?;
        Ok(Scenario { inner, base_dir })
    }

    pub fn load_path(py: Python<'_>, path: &Path) -> PyResult<Self> {
        let text = ftc_dynamics::read_text(path, "scenario").map_err(|e| one(py, "file", Some(path.display().to_string()), e.to_string()))?;
        let dir = path.parent().map_or_else(|| PathBuf::from("."), Path::to_path_buf);
        Self::from_text(py, &text, &path.display().to_string(), dir)
    }

    pub fn builtin_named(py: Python<'_>, name: &str) -> PyResult<Self> {
        let inner = ftc_run::jobs::builtin_scenario(name).map_err(|e| core_error(py, e))?;
        Ok(Scenario { inner, base_dir: PathBuf::from(".") })
    }

    fn tree(&self) -> PyResult<toml::Value> {
        toml::Value::try_from(&self.inner).map_err(|e| PyTypeError::new_err(e.to_string()))
    }
}

fn to_py(py: Python<'_>, v: &toml::Value) -> PyResult<Py<PyAny>> {
    Ok(match v {
        toml::Value::String(s) => s.into_pyobject(py)?.into_any().unbind(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any().unbind(),
        toml::Value::Float(f) => f.into_pyobject(py)?.into_any().unbind(),
        toml::Value::Boolean(b) => PyBool::new(py, *b).to_owned().into_any().unbind(),
        toml::Value::Datetime(d) => d.to_string().into_pyobject(py)?.into_any().unbind(),
        toml::Value::Array(a) => PyList::new(py, a.iter().map(|x| to_py(py, x)).collect::<PyResult<Vec<_>>>()?)?.into_any().unbind(),
        toml::Value::Table(t) => {
            let d = PyDict::new(py);
            for (k, x) in t {
                d.set_item(k, to_py(py, x)?)?;
            }
            d.into_any().unbind()
        }
    })
}

/// A Python value as TOML, shaped like `like` where it matters (an integer field takes a
/// whole float, a float field takes an int).
fn from_py(v: &Bound<'_, PyAny>, like: Option<&toml::Value>, key: &str) -> Result<toml::Value, String> {
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract::<bool>().map_err(|e| e.to_string())?));
    }
    if v.is_instance_of::<PyInt>() || v.is_instance_of::<PyFloat>() || v.hasattr("__float__").unwrap_or(false) && !v.is_instance_of::<PyString>() {
        let x: f64 = v.extract().map_err(|_| format!("{key}: {} is not a number", v.repr().map_or("?".into(), |r| r.to_string())))?;
        return match like {
            Some(toml::Value::Integer(_)) if x.fract() == 0.0 && x.abs() < 9e15 => Ok(toml::Value::Integer(x as i64)),
            Some(toml::Value::Integer(_)) => Err(format!("{key} holds an integer; {x} is not one")),
            _ if v.is_instance_of::<PyInt>() && !matches!(like, Some(toml::Value::Float(_))) => Ok(toml::Value::Integer(x as i64)),
            _ => Ok(toml::Value::Float(x)),
        };
    }
    if let Ok(s) = v.extract::<String>() {
        return Ok(toml::Value::String(s));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut t = toml::map::Map::new();
        for (k, x) in d.iter() {
            let k: String = k.extract().map_err(|_| format!("{key}: table keys must be strings"))?;
            let inner = like.and_then(|l| l.get(&k));
            t.insert(k.clone(), from_py(&x, inner, &format!("{key}.{k}"))?);
        }
        return Ok(toml::Value::Table(t));
    }
    if let Ok(items) = v.try_iter() {
        let mut out = Vec::new();
        for (i, x) in items.enumerate() {
            let x = x.map_err(|e| e.to_string())?;
            let inner = like.and_then(|l| l.as_array()).and_then(|a| a.get(i).or(a.first()));
            out.push(from_py(&x, inner, &format!("{key}[{i}]"))?);
        }
        return Ok(toml::Value::Array(out));
    }
    Err(format!("{key}: cannot store a {} in a scenario (numbers, strings, bools, lists and dicts only)", v.get_type().name().map_or("?".into(), |n| n.to_string())))
}

#[pymethods]
impl Scenario {
    /// A built-in scenario: "paper-fault", "paper-lumped", "paper-fault-literal", "paper-fault-rtb", "puma560-6dof-fault", "panda-fault", "puma560-ranged-fault".
    #[staticmethod]
    fn builtin(py: Python<'_>, name: &str) -> PyResult<Self> {
        Self::builtin_named(py, name)
    }

    /// A scenario file (TOML); robot files in it are relative to its folder.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        Self::load_path(py, &path)
    }

    /// A scenario from TOML text; robot files in it are relative to `base_dir` (default: the current folder).
    #[staticmethod]
    #[pyo3(signature = (text, base_dir=None))]
    fn from_toml(py: Python<'_>, text: &str, base_dir: Option<PathBuf>) -> PyResult<Self> {
        Self::from_text(py, text, "<string>", base_dir.unwrap_or_else(|| PathBuf::from(".")))
    }

    /// The scenario as TOML (what `ftc scenario show` prints for a built-in).
    fn to_toml(&self) -> String {
        self.inner.to_toml()
    }

    /// Raises ftc.ScenarioError listing every field out of range; returns None if all is well.
    fn validate(&self, py: Python<'_>) -> PyResult<()> {
        self.inner.validate().map_err(|e| core_error(py, e))
    }

    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    /// Joint count (of the built-in robot with its locks, or of the initial state for robot files).
    #[getter]
    fn dof(&self) -> usize {
        self.inner.dof()
    }

    fn __getitem__(&self, py: Python<'_>, key: &str) -> PyResult<Py<PyAny>> {
        let mut tree = self.tree()?;
        let v = value_at(&mut tree, key).map_err(|e| PyKeyError::new_err(e.to_string()))?;
        to_py(py, v)
    }

    /// Sets a field by key path; the scenario must still parse (types), ranges are checked by
    /// `validate()` and by `ftc.run`.
    fn __setitem__(&mut self, py: Python<'_>, key: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let mut tree = self.tree()?;
        // An absent [plant] is the matched model: setting one of its keys starts from that.
        if key.starts_with("plant.") {
            if let Some(t) = tree.as_table_mut().filter(|t| !t.contains_key("plant")) {
                t.insert("plant".into(), toml::Value::try_from(PlantMismatch::default()).map_err(|e| PyTypeError::new_err(e.to_string()))?);
            }
        }
        let slot = value_at(&mut tree, key).map_err(|e| PyKeyError::new_err(e.to_string()))?;
        let new = from_py(value, Some(slot), key).map_err(|m| one(py, key, value.repr().ok().map(|r| r.to_string()), m))?;
        *slot = new;
        let inner: CoreScenario = tree.try_into().map_err(|e: toml::de::Error| one(py, key, value.repr().ok().map(|r| r.to_string()), e.message().to_string()))?;
        self.inner = inner;
        Ok(())
    }

    fn __repr__(&self) -> String {
        format!("Scenario('{}', dof={})", self.inner.name, self.inner.dof())
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.inner == other.inner
    }

    fn __copy__(&self) -> Self {
        self.clone()
    }

    fn copy(&self) -> Self {
        self.clone()
    }
}
