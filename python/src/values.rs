//! Python values to TOML values and back: what `Case.from_dict`, `Case.replace` and
//! `Case.to_dict` exchange. Each value keeps its type (an `int` stays a TOML integer, a
//! `float` a float); the case layer then reads a number where a number belongs.

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use crate::error::case_error;

/// `v` as a TOML value; `key` (dotted) names it in the error.
pub fn to_toml(key: &str, v: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        return v
            .extract::<i64>()
            .map(toml::Value::Integer)
            .map_err(|_| case_error(Some(key), format!("{key}: integer {v} is out of range")));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(v.extract()?));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        return to_table(key, d).map(toml::Value::Table);
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        return v
            .try_iter()?
            .enumerate()
            .map(|(j, x)| to_toml(&format!("{key}[{j}]"), &x?))
            .collect::<PyResult<Vec<_>>>()
            .map(toml::Value::Array);
    }
    // numpy arrays and scalars: their Python equivalents
    if v.hasattr("tolist")? && v.hasattr("dtype")? {
        return to_toml(key, &v.call_method0("tolist")?);
    }
    Err(case_error(
        Some(key),
        format!(
            "{key}: {} is not a case-file value (give a number, string, bool, list or dict)",
            v.get_type().name()?
        ),
    ))
}

/// A dict with string keys as a TOML table; `prefix` is the dotted path to it ("" at
/// the top).
pub fn to_table(prefix: &str, d: &Bound<'_, PyDict>) -> PyResult<toml::Table> {
    let mut t = toml::Table::new();
    for (k, v) in d.iter() {
        let name: String = k.extract().map_err(|_| {
            case_error(
                (!prefix.is_empty()).then_some(prefix),
                format!("{}: section keys must be strings, got {k}", display(prefix)),
            )
        })?;
        let path = if prefix.is_empty() {
            name.clone()
        } else {
            format!("{prefix}.{name}")
        };
        t.insert(name, to_toml(&path, &v)?);
    }
    Ok(t)
}

fn display(prefix: &str) -> &str {
    if prefix.is_empty() { "case" } else { prefix }
}

/// A TOML value as a Python object (tables as dicts, arrays as lists, dates as ISO
/// strings).
pub fn to_py<'py>(py: Python<'py>, v: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        toml::Value::String(s) => s.into_pyobject(py)?.into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(x) => x.into_pyobject(py)?.into_any(),
        toml::Value::Boolean(b) => PyBool::new(py, *b).to_owned().into_any(),
        toml::Value::Datetime(d) => d.to_string().into_pyobject(py)?.into_any(),
        toml::Value::Array(a) => {
            let items = a
                .iter()
                .map(|x| to_py(py, x))
                .collect::<PyResult<Vec<_>>>()?;
            PyList::new(py, items)?.into_any()
        }
        toml::Value::Table(t) => table_to_py(py, t)?.into_any(),
    })
}

/// A TOML table as a dict.
pub fn table_to_py<'py>(py: Python<'py>, t: &toml::Table) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in t {
        d.set_item(k, to_py(py, v)?)?;
    }
    Ok(d)
}
