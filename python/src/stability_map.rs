//! `Case.stability_map`, `gearhbm.StabilityMap` and `gearhbm.Tongue`: the largest
//! Floquet multiplier of the SDOF equation over pinion speed × the values of one case
//! key (the library's `Case::stability_map`, docs/stability.md), as the command line's
//! `gearhbm stability-map` computes it, with the instability tongues it labels.

use gearhbm_case::{Case, StabilityMap, Tongue};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::error::{OrRaise, argument};
use crate::sweep::pool;

/// Grid points refused beyond (as the command line: 32 bytes of map each, and one
/// shooting of a 2×2 monodromy per point).
const MAX_POINTS: usize = 10_000_000;

/// The stability map: `max_k |μ_k|` of the SDOF equation (docs/model.md §7) at every
/// (value, speed) of the grid, `M` values of `key` × `K` speeds.
#[pyclass(frozen, module = "gearhbm", name = "StabilityMap")]
pub struct PyStabilityMap {
    /// The key varied, by its dotted case-file name (e.g. `"mesh.damping_ratio"`).
    #[pyo3(get)]
    key: String,
    /// Pinion speeds, rpm, `(K,)`, as given.
    #[pyo3(get)]
    speed_rpm: Py<PyArray1<f64>>,
    /// Values of `key`, in its case-file unit, `(M,)`, as given.
    #[pyo3(get)]
    values: Py<PyArray1<f64>>,
    /// `max_k |μ_k|`, float64 `(M, K)`: row `i` is `values[i]`, column `j` is
    /// `speed_rpm[j]`; above 1 the periodic response is unstable.
    #[pyo3(get)]
    max_floquet_multiplier: Py<PyArray2<f64>>,
    /// Sign of the multiplier of largest modulus where it is real (`+1`, `−1`: a
    /// tongue of even or odd order `p`), `0` where the two are a complex pair; int8 `(M,
    /// K)`.
    #[pyo3(get)]
    sign: Py<PyArray2<i8>>,
    /// SDOF natural frequency `sqrt(mean(K)/m_e)/(2π)` per value, Hz, `(M,)`.
    #[pyo3(get)]
    natural_hz: Py<PyArray1<f64>>,
    /// The instability tongues: connected sets of grid points with `max |μ| > 1 +
    /// 1e-9`, each labelled by its parametric resonance.
    #[pyo3(get)]
    tongues: Vec<Py<PyTongue>>,
    shape: (usize, usize),
}

/// One instability tongue of a stability map: grid points (four-neighbour connected)
/// where `max |μ| > 1 + 1e-9`, and the parametric resonance `2 f_n / p` that causes it.
#[pyclass(frozen, module = "gearhbm", name = "Tongue")]
pub struct PyTongue {
    /// Grid points `(value index, speed index)`, int64 `(T, 2)`, sorted.
    #[pyo3(get)]
    points: Py<PyArray2<i64>>,
    /// Speeds covered on the grid `(lowest, highest)`, rpm.
    #[pyo3(get)]
    rpm_range: (f64, f64),
    /// Values covered on the grid `(lowest, highest)`, in the key's unit.
    #[pyo3(get)]
    value_range: (f64, f64),
    /// Largest multiplier modulus in the tongue.
    #[pyo3(get)]
    peak: f64,
    /// The grid point of `peak` as `(value, rpm)`.
    #[pyo3(get)]
    peak_at: (f64, f64),
    /// Order `p` of the resonance `2 f_n / p` nearest the peak (in log speed, among the
    /// orders `p ≤ 8` whose parity fits the multiplier's sign), or None.
    #[pyo3(get)]
    resonance_order: Option<u32>,
    /// Pinion speed of that resonance, `60 f_mesh / z_p`, rpm, or None.
    #[pyo3(get)]
    resonance_rpm: Option<f64>,
    /// Mesh frequency of that resonance, `2 f_n / p`, Hz, or None.
    #[pyo3(get)]
    resonance_mesh_hz: Option<f64>,
    /// Its label as the plot of `gearhbm stability-map --plot` writes it (`"2f_n"`,
    /// `"2f_n/3"`), or None.
    #[pyo3(get)]
    label: Option<String>,
}

impl PyTongue {
    fn new(py: Python<'_>, t: &Tongue) -> PyResult<Py<PyTongue>> {
        let index = |i: usize| i64::try_from(i).map_err(|e| argument("values", e));
        let flat = t
            .points
            .iter()
            .flat_map(|&(i, j)| [index(i), index(j)])
            .collect::<PyResult<Vec<i64>>>()?;
        let points = Array2::from_shape_vec((t.points.len(), 2), flat)
            .map_err(|e| argument("values", e))?
            .into_pyarray(py)
            .unbind();
        let r = t.resonance.as_ref();
        Py::new(
            py,
            PyTongue {
                points,
                rpm_range: t.rpm_range,
                value_range: t.value_range,
                peak: t.peak,
                peak_at: t.peak_at,
                resonance_order: r.map(|r| r.p),
                resonance_rpm: r.map(|r| r.rpm),
                resonance_mesh_hz: r.map(|r| r.mesh_hz),
                label: r.map(|r| r.label(&["n"])),
            },
        )
    }
}

#[pymethods]
impl PyTongue {
    fn __len__(&self, py: Python<'_>) -> usize {
        self.points.bind(py).len().unwrap_or(0)
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "Tongue(points={}, rpm_range={:?}, peak={}, label={:?})",
            self.__len__(py),
            self.rpm_range,
            self.peak,
            self.label
        )
    }
}

/// Runs the map with the GIL released (on `threads` threads, or all cores).
pub fn stability_map(
    py: Python<'_>,
    case: &Case,
    speeds: Vec<f64>,
    key: &str,
    values: Vec<f64>,
    threads: Option<usize>,
) -> PyResult<PyStabilityMap> {
    if speeds.len().saturating_mul(values.len()) > MAX_POINTS {
        return Err(argument(
            "speeds",
            format!(
                "{} × {} grid points: at most {MAX_POINTS}; use fewer speeds or values",
                speeds.len(),
                values.len()
            ),
        ));
    }
    let pool = threads.map(pool).transpose()?;
    let map = py
        .detach(|| {
            let run = || case.stability_map(&speeds, key, &values);
            match &pool {
                Some(p) => p.install(run),
                None => run(),
            }
        })
        .py()?;
    PyStabilityMap::new(py, &map)
}

impl PyStabilityMap {
    fn new(py: Python<'_>, m: &StabilityMap) -> PyResult<PyStabilityMap> {
        let shape = (m.values.len(), m.speeds_rpm.len());
        let tongues = m
            .tongues()
            .iter()
            .map(|t| PyTongue::new(py, t))
            .collect::<PyResult<_>>()?;
        Ok(PyStabilityMap {
            key: m.key.clone(),
            speed_rpm: PyArray1::from_slice(py, &m.speeds_rpm).unbind(),
            values: PyArray1::from_slice(py, &m.values).unbind(),
            max_floquet_multiplier: Array2::from_shape_vec(shape, m.max_multiplier.clone())
                .map_err(|e| argument("values", e))?
                .into_pyarray(py)
                .unbind(),
            sign: Array2::from_shape_vec(shape, m.sign.clone())
                .map_err(|e| argument("values", e))?
                .into_pyarray(py)
                .unbind(),
            natural_hz: PyArray1::from_slice(py, &m.natural_hz).unbind(),
            tongues,
            shape,
        })
    }
}

#[pymethods]
impl PyStabilityMap {
    /// `(M, K)`: values × speeds.
    #[getter]
    fn shape(&self) -> (usize, usize) {
        self.shape
    }

    fn __repr__(&self) -> String {
        format!(
            "StabilityMap(key={:?}, values={}, speeds={}, tongues={})",
            self.key,
            self.shape.0,
            self.shape.1,
            self.tongues.len()
        )
    }
}
