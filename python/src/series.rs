//! `gearhbm.Series`: one truncated Fourier series of the response (the DTE, a mesh load,
//! a friction force, a bearing displacement) with its coefficients as numpy arrays.

use gearhbm_core::series::Series;
use numpy::{Complex64, PyArray1};
use pyo3::prelude::*;

/// `x(τ) = mean + Σ_{q=1..H} (cos[q−1] cos 2πqτ + sin[q−1] sin 2πqτ)` over one period of
/// the fundamental, `τ` dimensionless time (harmonic `q` is `q × fundamental_hz`). The
/// unit is that of the quantity: m for the DTE and bearing displacements, N for loads and
/// friction forces.
#[pyclass(frozen, module = "gearhbm", name = "Series")]
pub struct PySeries {
    series: Series,
    /// The mean `A_0`.
    #[pyo3(get)]
    mean: f64,
    /// `A_1 … A_H`, float64, shape `(H,)`.
    #[pyo3(get)]
    cos: Py<PyArray1<f64>>,
    /// `B_1 … B_H`, float64, shape `(H,)`.
    #[pyo3(get)]
    sin: Py<PyArray1<f64>>,
    /// `|x_q| = sqrt(A_q² + B_q²)`, float64, shape `(H,)`.
    #[pyo3(get)]
    amplitude: Py<PyArray1<f64>>,
    /// `φ_q = arg(A_q − i B_q)` in rad, so the term is `|x_q| cos(2πqτ + φ_q)`.
    #[pyo3(get)]
    phase: Py<PyArray1<f64>>,
    /// The phasors `A_q − i B_q`, complex128, shape `(H,)`: `x(τ) = mean + Re Σ_q
    /// phasor_q e^{i 2πqτ}`, `abs` is `amplitude`, `angle` is `phase`.
    #[pyo3(get)]
    phasor: Py<PyArray1<Complex64>>,
}

impl PySeries {
    /// The Python object of `s`.
    pub fn new(py: Python<'_>, s: Series) -> PyResult<Py<PySeries>> {
        let h = s.harmonics();
        let arr = |v: Vec<f64>| PyArray1::from_vec(py, v).unbind();
        let this = PySeries {
            mean: s.mean,
            cos: arr(s.cos.clone()),
            sin: arr(s.sin.clone()),
            amplitude: arr((1..=h).map(|q| s.amplitude(q)).collect()),
            phase: arr((1..=h).map(|q| s.phase(q)).collect()),
            phasor: PyArray1::from_vec(py, phasors(&s, h)).unbind(),
            series: s,
        };
        Py::new(py, this)
    }
}

/// `A_q − i B_q` for `q = 1..=h` (zero beyond the series' harmonics).
pub fn phasors(s: &Series, h: usize) -> Vec<Complex64> {
    let mut v = Vec::with_capacity(h);
    extend_phasors(&mut v, s, h);
    v
}

/// [`phasors`] appended to `out`.
pub fn extend_phasors(out: &mut Vec<Complex64>, s: &Series, h: usize) {
    out.extend((1..=h).map(|q| {
        let (a, b) = s.coef(q);
        Complex64::new(a, -b)
    }));
}

#[pymethods]
impl PySeries {
    /// Number of harmonics `H`.
    #[getter]
    fn harmonics(&self) -> usize {
        self.series.harmonics()
    }

    /// The value `x(τ)` at dimensionless times `tau` (a float or an array; one period is
    /// `0 ≤ τ < 1`), in the unit of the quantity.
    fn eval<'py>(&self, py: Python<'py>, tau: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        if let Ok(t) = tau.extract::<f64>() {
            return Ok(self.series.eval(t).into_pyobject(py)?.into_any());
        }
        let t: numpy::PyArrayLike1<'py, f64, numpy::AllowTypeChange> = tau.extract()?;
        let v: Vec<f64> = t.as_array().iter().map(|&x| self.series.eval(x)).collect();
        Ok(PyArray1::from_vec(py, v).into_any())
    }

    fn __len__(&self) -> usize {
        self.series.harmonics()
    }

    fn __repr__(&self) -> String {
        format!(
            "Series(mean={:e}, harmonics={}, |x_1|={:e})",
            self.series.mean,
            self.series.harmonics(),
            self.series.amplitude(1)
        )
    }
}

/// A list of series as Python objects.
pub fn series_list(py: Python<'_>, v: Vec<Series>) -> PyResult<Vec<Py<PySeries>>> {
    v.into_iter().map(|s| PySeries::new(py, s)).collect()
}
