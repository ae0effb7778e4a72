//! `gearhbm.Response`: everything `Case.solve` reports for one speed, as the command
//! line's `solve --format json` does (docs/cli.md), with the series as numpy arrays.

use gearhbm_case::{Case, Response};
use numpy::{Complex64, PyArray1};
use pyo3::prelude::*;

use crate::contact::PyContact;
use crate::series::{PySeries, series_list};

/// The periodic response at one pinion speed. Frequencies in Hz, the DTE and bearing
/// displacements in m, loads and friction forces in N.
#[pyclass(frozen, module = "gearhbm", name = "Response")]
pub struct PyResponse {
    /// Pinion speed, rpm.
    #[pyo3(get)]
    speed_rpm: f64,
    /// `"sdof"` or `"6dof"`: which equations were solved.
    #[pyo3(get)]
    model: &'static str,
    /// Mesh frequency `z_p n / 60`, Hz.
    #[pyo3(get)]
    mesh_frequency_hz: f64,
    /// Fundamental `mesh_frequency_hz / subharmonic`, Hz: harmonic `q` of every series
    /// is `q × fundamental_hz`.
    #[pyo3(get)]
    fundamental_hz: f64,
    /// Harmonic order `N` (the automatic order's choice, or the one given).
    #[pyo3(get)]
    order: usize,
    /// `"fixed"`, `"galerkin"`, `"collocation"` or `"time"`.
    #[pyo3(get)]
    method: &'static str,
    /// `"exact"` or `"truncated"` (fixed, galerkin), else None.
    #[pyo3(get)]
    coefficients: Option<&'static str>,
    /// Subharmonic index `ν`.
    #[pyo3(get)]
    subharmonic: usize,
    /// The automatic order's error estimate (relative to `|δ_1|`), else None.
    #[pyo3(get)]
    error_estimate: Option<f64>,
    /// Whether the automatic order met its tolerance, else None.
    #[pyo3(get)]
    converged: Option<bool>,
    /// Floquet stability: the largest multiplier `< 1` (None when not computed).
    #[pyo3(get)]
    stable: Option<bool>,
    /// The largest Floquet multiplier modulus, else None.
    #[pyo3(get)]
    max_floquet_multiplier: Option<f64>,
    /// Every Floquet multiplier (complex128), else None.
    #[pyo3(get)]
    floquet_multipliers: Option<Py<PyArray1<Complex64>>>,
    /// Contact ratio `σ`.
    #[pyo3(get)]
    contact_ratio: f64,
    /// Pitch point, base pitches from the start of contact.
    #[pyo3(get)]
    pitch_point: f64,
    /// Effective mass `m_e = J_p J_g / (J_g r_bp² + J_p r_bg²)`, kg (Eq. 3e).
    #[pyo3(get)]
    m_e: f64,
    /// Effective force `F_e = (T_p J_g r_bp + T_g J_p r_bg) / (J_g r_bp² + J_p r_bg²)`, N
    /// (Eq. 3f).
    #[pyo3(get)]
    f_e: f64,
    /// The dynamic transmission error `δ`, m (`N` harmonics).
    #[pyo3(get)]
    dte: Py<PySeries>,
    /// Dynamic normal load of each tooth pair (Eq. 18), N, `2N` harmonics each.
    #[pyo3(get)]
    mesh_load: Vec<Py<PySeries>>,
    /// Friction force of each tooth pair (Eq. 19), N, `3N` harmonics each.
    #[pyo3(get)]
    friction_force: Vec<Py<PySeries>>,
    /// Pinion bearing displacement along the line of action `x_p`, m (with bearings).
    #[pyo3(get)]
    xp: Option<Py<PySeries>>,
    /// Pinion displacement off the line of action `y_p`, m (with bearings).
    #[pyo3(get)]
    yp: Option<Py<PySeries>>,
    /// Gear displacement along the line of action `x_g`, m (with bearings).
    #[pyo3(get)]
    xg: Option<Py<PySeries>>,
    /// Gear displacement off the line of action `y_g`, m (with bearings).
    #[pyo3(get)]
    yg: Option<Py<PySeries>>,
    /// `|y_p,n| / |x_p,n|` for mesh orders `n = 1..N/ν` (None where `x_p,n = 0`), with
    /// bearings; else None.
    #[pyo3(get)]
    yp_over_xp: Option<Vec<Option<f64>>>,
    /// How the teeth touch over the period: `min_deflection`, `contact_loss`, the
    /// fractions on each flank (docs/model.md §11).
    #[pyo3(get)]
    contact: Py<PyContact>,
}

/// Mesh frequency `z_p n / 60` (Hz) at pinion speed `rpm`, computed from the speed as the
/// command line does (not as `1/t_c`), so that both print the same number.
pub fn mesh_hz(pinion_teeth: u32, rpm: f64) -> f64 {
    f64::from(pinion_teeth) * rpm / 60.0
}

impl PyResponse {
    /// The Python object of `r`, solved for `case`.
    pub fn new(py: Python<'_>, case: &Case, r: Response) -> PyResult<PyResponse> {
        let model = case.model();
        let g = &model.geometry;
        let s = &r.solution;
        let mesh = mesh_hz(g.input.pinion_teeth, s.speed_rpm);
        let nu = s.subharmonic.max(1);
        let stability = s.stability.as_ref();
        let (xp, yp, xg, yg, ratio) = match &r.bearings {
            Some(b) => (
                Some(PySeries::new(py, b.xp.clone())?),
                Some(PySeries::new(py, b.yp.clone())?),
                Some(PySeries::new(py, b.xg.clone())?),
                Some(PySeries::new(py, b.yg.clone())?),
                Some(b.yp_over_xp(s.order / nu, nu)),
            ),
            None => (None, None, None, None, None),
        };
        Ok(PyResponse {
            speed_rpm: s.speed_rpm,
            model: r.model.name(),
            mesh_frequency_hz: mesh,
            fundamental_hz: mesh / nu as f64,
            order: s.order,
            method: s.method.name(),
            coefficients: s.variant.map(|v| v.name()),
            subharmonic: s.subharmonic,
            error_estimate: s.error_estimate,
            converged: s.converged,
            stable: stability.map(|x| x.stable),
            max_floquet_multiplier: stability.map(|x| x.max_multiplier),
            floquet_multipliers: stability
                .map(|x| PyArray1::from_slice(py, &x.multipliers).unbind()),
            contact_ratio: g.contact_ratio,
            pitch_point: g.pitch_point,
            m_e: model.m_e,
            f_e: model.f_e,
            dte: PySeries::new(py, s.dte.clone())?,
            mesh_load: series_list(py, r.loads)?,
            friction_force: series_list(py, r.friction)?,
            xp,
            yp,
            xg,
            yg,
            yp_over_xp: ratio,
            contact: PyContact::new(py, &r.contact)?,
        })
    }
}

#[pymethods]
impl PyResponse {
    fn __repr__(&self) -> String {
        format!(
            "Response(speed_rpm={}, model={:?}, method={:?}, order={}, stable={:?})",
            self.speed_rpm, self.model, self.method, self.order, self.stable
        )
    }
}
