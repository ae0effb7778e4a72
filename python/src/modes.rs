//! `Case.modes` and `Case.critical_speeds`: natural frequencies and the speeds where
//! mesh orders meet them (docs/model.md §8), as the command line's `modes` prints.

use gearhbm_core::modes::{CriticalSpeed, Modes};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::error::argument;

/// Natural frequencies of the line-of-action subsystem.
#[pyclass(frozen, module = "gearhbm", name = "Modes")]
pub struct PyModes {
    /// Mean mesh stiffness `k_m = mean(Σ k_i)`, N/m.
    #[pyo3(get)]
    mean_mesh_stiffness: f64,
    /// SDOF natural frequency `sqrt(k_m/m_e)/(2π)`, Hz.
    #[pyo3(get)]
    sdof_hz: f64,
    /// The LOA subsystem's natural frequencies, Hz, ascending, shape `(3,)` with
    /// bearings, `(0,)` without.
    #[pyo3(get)]
    modes_hz: Py<PyArray1<f64>>,
}

impl PyModes {
    /// The Python object of `m`.
    pub fn new(py: Python<'_>, m: Modes) -> PyModes {
        PyModes {
            mean_mesh_stiffness: m.mean_mesh_stiffness,
            sdof_hz: m.sdof_hz,
            modes_hz: PyArray1::from_vec(py, m.modes_hz).unbind(),
        }
    }
}

#[pymethods]
impl PyModes {
    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "Modes(mean_mesh_stiffness={:e}, sdof_hz={}, modes_hz={})",
            self.mean_mesh_stiffness,
            self.sdof_hz,
            self.modes_hz.bind(py)
        )
    }
}

/// Critical speeds, one row per (mesh order, mode), by order then mode.
#[pyclass(frozen, module = "gearhbm", name = "CriticalSpeeds")]
pub struct PyCriticalSpeeds {
    /// Mesh order `n ≥ 1`, int64, shape `(K,)`.
    #[pyo3(get)]
    order: Py<PyArray1<i64>>,
    /// Mode `j`: 0 is the SDOF frequency, `j ≥ 1` is `modes_hz[j − 1]`; int64.
    #[pyo3(get)]
    mode: Py<PyArray1<i64>>,
    /// Pinion speed `60 f_j / (n z_p)`, rpm, shape `(K,)`.
    #[pyo3(get)]
    speed_rpm: Py<PyArray1<f64>>,
    /// `[speed (1 − margin), speed (1 + margin)]`, rpm, shape `(K, 2)`.
    #[pyo3(get)]
    band_rpm: Py<PyArray2<f64>>,
    len: usize,
}

impl PyCriticalSpeeds {
    /// The Python object of `cs`.
    pub fn new(py: Python<'_>, cs: &[CriticalSpeed]) -> PyResult<PyCriticalSpeeds> {
        let int = |x: usize| i64::try_from(x).map_err(|e| argument("orders", e));
        let band: Vec<f64> = cs.iter().flat_map(|c| c.band_rpm).collect();
        Ok(PyCriticalSpeeds {
            order: PyArray1::from_vec(
                py,
                cs.iter().map(|c| int(c.order)).collect::<PyResult<_>>()?,
            )
            .unbind(),
            mode: PyArray1::from_vec(py, cs.iter().map(|c| int(c.mode)).collect::<PyResult<_>>()?)
                .unbind(),
            speed_rpm: PyArray1::from_vec(py, cs.iter().map(|c| c.speed_rpm).collect()).unbind(),
            band_rpm: Array2::from_shape_vec((cs.len(), 2), band)
                .map_err(|e| argument("orders", e))?
                .into_pyarray(py)
                .unbind(),
            len: cs.len(),
        })
    }
}

#[pymethods]
impl PyCriticalSpeeds {
    fn __len__(&self) -> usize {
        self.len
    }

    fn __repr__(&self) -> String {
        format!("CriticalSpeeds({} rows)", self.len)
    }
}
