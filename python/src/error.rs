//! `gearhbm.CaseError`: every refusal of the library, as a `ValueError` that names the
//! case-file key.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

pyo3::create_exception!(
    gearhbm,
    CaseError,
    PyValueError,
    "A case, a value or a solve was refused. The message is the library's (it names the \
     file and the key); `key` is the dotted case-file key (e.g. \
     \"mesh.friction_coefficient\") or argument (\"harmonics\") it names, or None when the \
     message alone names it (a TOML syntax error, an unknown section)."
);

/// A Python `CaseError` with the message `message` and `.key = key`.
pub fn case_error(key: Option<&str>, message: impl Into<String>) -> PyErr {
    let message = message.into();
    let key = key.map(str::to_string);
    Python::attach(|py| {
        let err = CaseError::new_err(message);
        // the attribute is set on the instance; the class carries `key = None` for
        // instances raised from Python code
        if let Err(e) = err.value(py).setattr("key", key) {
            return e;
        }
        err
    })
}

/// The library's error as a Python `CaseError`.
pub fn from_case(e: gearhbm_case::CaseError) -> PyErr {
    case_error(e.key(), e.to_string())
}

/// A refused keyword argument of the Python API (not a case-file key), e.g.
/// `harmonics`.
pub fn argument(name: &str, reason: impl std::fmt::Display) -> PyErr {
    case_error(Some(name), format!("{name}: {reason}"))
}

/// `Result` of the library mapped to Python.
pub trait OrRaise<T> {
    /// The value, or the error as a `CaseError`.
    fn py(self) -> PyResult<T>;
}

impl<T> OrRaise<T> for gearhbm_case::Result<T> {
    fn py(self) -> PyResult<T> {
        self.map_err(from_case)
    }
}
