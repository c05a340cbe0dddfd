//! NumPy in and out: one state `(dof,)` or a batch `(n, dof)` of float64, with every bad
//! input refused by a `TypeError` / `ValueError` that names the argument, what it got and
//! what is expected.
//!
//! Accepted: float64 arrays (any strides: non-contiguous arrays are copied), other real
//! numeric arrays (ints, bools, float32; converted to float64), lists and tuples of numbers.
//! Refused: complex, object, string and date arrays, ragged lists, NaN and infinities.

use numpy::ndarray::{ArrayD, IxDyn};
use numpy::{IntoPyArray, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

/// Input values, row-major, with the shape they came in.
pub struct Values {
    pub data: Vec<f64>,
    pub shape: Vec<usize>,
}

fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        s => format!("({})", s.iter().map(|d| d.to_string()).collect::<Vec<_>>().join(", ")),
    }
}

/// Float64 values of any array-like, converted from other real dtypes.
pub fn values(obj: &Bound<'_, PyAny>, arg: &str) -> PyResult<Values> {
    if let Ok(a) = obj.cast::<PyArrayDyn<f64>>() {
        let ro = a.readonly();
        let shape = ro.shape().to_vec();
        // as_slice also accepts Fortran order, whose memory order is not the logical one.
        let data = match ro.as_slice() {
            Ok(s) if ro.is_c_contiguous() => s.to_vec(),
            _ => ro.as_array().iter().copied().collect(),
        };
        return Ok(Values { data, shape });
    }
    let np = obj.py().import("numpy")?;
    let arr = if obj.hasattr("dtype")? && obj.hasattr("shape")? {
        obj.clone()
    } else {
        np.call_method1("asarray", (obj,)).map_err(|e| PyValueError::new_err(format!("{arg}: cannot read it as an array of numbers ({e}); expected a float64 array or a list of numbers")))?
    };
    let dtype = arr.getattr("dtype")?;
    let kind: String = dtype.getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "f" | "i" | "u" | "b") {
        let what = match kind.as_str() {
            "c" => "complex values",
            "O" => "Python objects",
            "U" | "S" => "strings",
            _ => "non-numeric values",
        };
        return Err(PyTypeError::new_err(format!("{arg}: got an array of {what} (dtype {}); expected real numbers (float64; ints and bools are converted)", dtype.str()?)));
    }
    // asarray, not ascontiguousarray: that one turns a 0-d array into shape (1,).
    let converted = np.call_method1("asarray", (arr, "float64"))?;
    let a = converted.cast::<PyArrayDyn<f64>>().map_err(|e| PyTypeError::new_err(format!("{arg}: {e}")))?;
    let ro = a.readonly();
    Ok(Values { shape: ro.shape().to_vec(), data: ro.as_array().iter().copied().collect() })
}

/// Refuses NaN and infinities, naming the first one's index.
pub fn finite(v: &Values, arg: &str) -> PyResult<()> {
    if let Some(i) = v.data.iter().position(|x| !x.is_finite()) {
        let idx = match v.shape.as_slice() {
            [_, d] => format!("[{}, {}]", i / d, i % d),
            _ => format!("[{i}]"),
        };
        return Err(PyValueError::new_err(format!("{arg}{idx} = {}: values must be finite", v.data[i])));
    }
    Ok(())
}

/// States of a `dof`-joint robot: `Some(n)` for a batch `(n, dof)`, `None` for one `(dof,)`.
pub fn states(obj: &Bound<'_, PyAny>, arg: &str, dof: usize) -> PyResult<(Values, Option<usize>)> {
    let v = values(obj, arg)?;
    let batch = match v.shape.as_slice() {
        [d] if *d == dof => None,
        [n, d] if *d == dof => Some(*n),
        s => return Err(PyValueError::new_err(format!("{arg}: got shape {}; expected ({dof},) or (n, {dof}) for this {dof}-joint robot", shape_text(s)))),
    };
    finite(&v, arg)?;
    Ok((v, batch))
}

/// Several state arguments that must agree: all single, or all batches of the same length.
pub fn same_states(args: &[(&Bound<'_, PyAny>, &str)], dof: usize) -> PyResult<(Vec<Vec<f64>>, Option<usize>)> {
    let mut out = Vec::with_capacity(args.len());
    let mut first: Option<(Option<usize>, &str, Vec<usize>)> = None;
    for (obj, arg) in args {
        let (v, batch) = states(obj, arg, dof)?;
        match &first {
            None => first = Some((batch, arg, v.shape.clone())),
            Some((b, a, s)) if *b != batch => {
                return Err(PyValueError::new_err(format!("{arg}: got shape {} but {a} has shape {}; expected the same shape (one state, or the same number of states)", shape_text(&v.shape), shape_text(s))));
            }
            Some(_) => {}
        }
        out.push(v.data);
    }
    Ok((out, first.and_then(|f| f.0)))
}

/// A float64 array of `shape` (row-major `data`).
pub fn array<'py>(py: Python<'py>, shape: Vec<usize>, data: Vec<f64>) -> PyResult<Bound<'py, PyAny>> {
    let a = ArrayD::from_shape_vec(IxDyn(&shape), data).map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(a.into_pyarray(py).into_any())
}
