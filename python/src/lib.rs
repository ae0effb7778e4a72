//! The Python extension module `gearhbm._gearhbm` (re-exported by the `gearhbm`
//! package): the library API of `gearhbm-case` with numpy arrays. No numerics here: the
//! library owns the model; this crate converts values and releases the GIL while it
//! solves.

mod attractors;
mod branch;
mod case;
mod contact;
mod error;
mod modes;
mod polar;
mod response;
mod series;
mod solver_args;
mod stability_map;
mod sweep;
mod values;

use pyo3::prelude::*;

#[pymodule]
fn _gearhbm(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    // rust-numpy loads numpy's C API on first use, running Python code, and panics if
    // that fails: a Ctrl-C arriving while a first result is converted did so
    // (PanicException instead of KeyboardInterrupt). Loaded here, at import, after a
    // plain import of numpy that raises ImportError where numpy is missing.
    py.import("numpy")?;
    let _ = numpy::PyArray1::<f64>::zeros(py, 0, false);
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    let err = py.get_type::<error::CaseError>();
    // the class default, for instances raised from Python code without a key
    err.setattr("key", py.None())?;
    m.add("CaseError", err)?;
    m.add(
        "NUMERIC_KEYS",
        pyo3::types::PyTuple::new(py, gearhbm_case::NUMERIC_KEYS)?,
    )?;
    m.add_class::<case::PyCase>()?;
    m.add_class::<response::PyResponse>()?;
    m.add_class::<contact::PyContact>()?;
    m.add_class::<series::PySeries>()?;
    m.add_class::<sweep::PySweep>()?;
    m.add_class::<modes::PyModes>()?;
    m.add_class::<modes::PyCriticalSpeeds>()?;
    m.add_class::<branch::PyBranch>()?;
    m.add_class::<attractors::PyAttractors>()?;
    m.add_class::<attractors::PyAttractor>()?;
    m.add_class::<stability_map::PyStabilityMap>()?;
    m.add_class::<stability_map::PyTongue>()?;
    m.add_function(wrap_pyfunction!(resolve_key, m)?)?;
    Ok(())
}

/// The dotted case-file key a name stands for (`"friction_coefficient"` →
/// `"mesh.friction_coefficient"`); raises `CaseError` for an unknown or ambiguous name.
#[pyfunction]
fn resolve_key(key: &str) -> PyResult<String> {
    gearhbm_case::resolve_key(key).map_err(|e| error::case_error(Some(key), e.to_string()))
}
