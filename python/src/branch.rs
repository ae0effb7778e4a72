//! `Case.continuation` and `gearhbm.Branch`: the branch of periodic solutions of the
//! backlash model in speed, followed through its folds (the library's
//! `Case::continue_branch`), as the command line's `gearhbm continue` prints it.

use gearhbm_case::{Branch, BranchPoint, Case, CaseError};
use gearhbm_core::contact::shooting::ContactOrbit;
use gearhbm_core::error::Error;
use numpy::ndarray::Array2;
use numpy::{Complex64, IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::error::{argument, from_case};
use crate::polar::Polar;
use crate::response::mesh_hz;
use crate::sweep::{Block, columns};

/// A branch of periodic solutions of the backlash model (`[contact] model =
/// "backlash"`) in pinion speed: `P` points in arclength order (the speed need not
/// increase: it turns back at each fold), `H` DTE harmonics per point.
#[pyclass(frozen, module = "gearhbm", name = "Branch")]
pub struct PyBranch {
    /// `"galerkin"` (nonlinear harmonic balance) or `"time"` (shooting).
    #[pyo3(get)]
    method: &'static str,
    /// Harmonic order `N` of every point.
    #[pyo3(get)]
    order: usize,
    /// Subharmonic index `ν`: the orbits have a period of `ν` mesh cycles.
    #[pyo3(get)]
    subharmonic: usize,
    /// Whether the branch reached `to_rpm` (else it stopped at a bound of the speeds it
    /// may visit, at the point limit, or where the corrector failed).
    #[pyo3(get)]
    complete: bool,
    /// Why it ended: `"reached"`, `"speed_bound"` (it turned back past its start and
    /// left the speeds it may visit), `"point_limit"` (`max_points`),
    /// `"corrector_failed"`, `"branch_point"` or `"cancelled"`.
    #[pyo3(get)]
    end: &'static str,
    /// Harmonic balance at the automatic order: the largest per-point error estimate
    /// (relative to `|δ_1|`, against twice the order); None with an explicit order.
    #[pyo3(get)]
    error_estimate: Option<f64>,
    /// Whether the automatic order met its tolerance at every point; else None.
    #[pyo3(get)]
    converged: Option<bool>,
    /// Speeds of the folds (turning points in speed: the jump speeds of a run-up or
    /// run-down), rpm, in branch order, float64 `(F,)`.
    #[pyo3(get)]
    folds_rpm: Py<PyArray1<f64>>,
    /// Speeds where a Floquet multiplier passes through −1 (an orbit of twice the
    /// period branches off), rpm, float64.
    #[pyo3(get)]
    period_doublings_rpm: Py<PyArray1<f64>>,
    /// Where the branch met another one and the continuation stopped, rpm, or None.
    #[pyo3(get)]
    branch_point_rpm: Option<f64>,
    /// Index of each point along the branch, int64 `(P,)`.
    #[pyo3(get)]
    point: Py<PyArray1<i64>>,
    /// Pinion speed, rpm, `(P,)`.
    #[pyo3(get)]
    speed_rpm: Py<PyArray1<f64>>,
    /// Mesh frequency `z_p n / 60`, Hz, `(P,)`.
    #[pyo3(get)]
    mesh_frequency_hz: Py<PyArray1<f64>>,
    /// Fundamental `mesh_frequency_hz / subharmonic`, Hz, `(P,)`: column `q − 1` of the
    /// harmonic arrays is harmonic `q` of it.
    #[pyo3(get)]
    fundamental_hz: Py<PyArray1<f64>>,
    /// Floquet stability per point (all multipliers inside the unit circle), a numpy
    /// masked bool array `(P,)`: masked where the multipliers could not be computed.
    #[pyo3(get)]
    stable: Py<PyAny>,
    /// Largest Floquet multiplier modulus per point, a numpy masked float64 array
    /// `(P,)`, masked where it could not be computed.
    #[pyo3(get)]
    max_floquet_multiplier: Py<PyAny>,
    /// `True` at a located fold, bool `(P,)`.
    #[pyo3(get)]
    fold: Py<PyArray1<bool>>,
    /// Harmonic order `N` of each point, int64 `(P,)`: the automatic order raises it
    /// point by point where the tolerance needs it, so it may differ along the branch.
    #[pyo3(get)]
    point_order: Py<PyArray1<i64>>,
    /// Each point's error estimate at the automatic order (relative to `|δ_1|`, against
    /// twice its order, at the point's own speed), a numpy masked float64 array `(P,)`:
    /// masked with an explicit order, and at a fold or within ten fold-speed errors of
    /// one, where there is no solution at the same speed to compare with.
    #[pyo3(get)]
    point_error_estimate: Py<PyAny>,
    /// Mean DTE `A_0`, m, `(P,)`.
    #[pyo3(get)]
    dte_mean: Py<PyArray1<f64>>,
    /// DTE phasors `A_q − i B_q`, m, complex128 `(P, H)`.
    #[pyo3(get)]
    dte: Py<PyArray2<Complex64>>,
    dte_polar: Polar,
    /// `min_τ d(τ)` of each point's solution (`d = δ − e`, the mesh deflection), m,
    /// `(P,)`.
    #[pyo3(get)]
    min_deflection: Py<PyArray1<f64>>,
    /// `min_deflection < 0`: the teeth separate somewhere in the period, bool `(P,)`.
    #[pyo3(get)]
    contact_loss: Py<PyArray1<bool>>,
    /// Share of the period on the drive flanks (`d > 0`), 0..1, `(P,)`.
    #[pyo3(get)]
    drive_fraction: Py<PyArray1<f64>>,
    /// Share of the period with the teeth separated, 0..1, `(P,)`.
    #[pyo3(get)]
    separated_fraction: Py<PyArray1<f64>>,
    /// Share of the period on the back flanks (`d < −b`), 0..1, `(P,)`.
    #[pyo3(get)]
    back_fraction: Py<PyArray1<f64>>,
    /// `"none"`, `"single-sided"` or `"double-sided"` impacts, per point.
    #[pyo3(get)]
    impact: Vec<&'static str>,
    /// DTE harmonics per point `H`.
    #[pyo3(get)]
    harmonics: usize,
    len: usize,
}

/// The library's error, with the speeds named as this API's arguments (the library
/// names them as the command line's flags `--from`, `--to`).
fn continuation_error(e: CaseError) -> PyErr {
    if let CaseError::Model {
        origin,
        source: Error::Invalid { key, reason },
    } = &e
    {
        let arg = match key.as_str() {
            "--from" => Some("from_rpm"),
            "--to" => Some("to_rpm"),
            _ => None,
        };
        if let Some(arg) = arg {
            return from_case(CaseError::Model {
                origin: origin.clone(),
                source: Error::invalid(arg, reason.clone()),
            });
        }
    }
    from_case(e)
}

/// A masked numpy array of `data`, masked where `known` is false.
fn masked<'py, T: numpy::Element>(
    py: Python<'py>,
    data: Vec<T>,
    known: &[bool],
) -> PyResult<Py<PyAny>> {
    let mask: Vec<bool> = known.iter().map(|k| !k).collect();
    let kw = PyDict::new(py);
    kw.set_item("mask", PyArray1::from_vec(py, mask))?;
    Ok(py
        .import("numpy.ma")?
        .call_method("masked_array", (PyArray1::from_vec(py, data),), Some(&kw))?
        .unbind())
}

/// Where a continuation runs: from `from_rpm` (from the orbit `start` there, if given)
/// until the speed reaches `to_rpm`, at most `max_points` points.
#[derive(Clone, Copy)]
pub struct Range<'a> {
    pub from_rpm: f64,
    pub to_rpm: f64,
    pub max_points: usize,
    pub start: Option<&'a ContactOrbit>,
}

/// Runs the continuation with the GIL released; between points it takes the GIL back to
/// let Ctrl-C (and a `progress` callable that raises) stop it.
pub fn continuation(
    py: Python<'_>,
    case: &Case,
    range: &Range<'_>,
    harmonics: usize,
    progress: Option<Py<PyAny>>,
) -> PyResult<PyBranch> {
    let Range {
        from_rpm,
        to_rpm,
        max_points,
        start,
    } = *range;
    if harmonics == 0 {
        return Err(argument("harmonics", "must be at least 1"));
    }
    let mut stop: Option<PyErr> = None;
    let branch = py.detach(|| {
        let mut step = |f: f64| {
            Python::attach(|py| {
                let r = py.check_signals().and_then(|()| match &progress {
                    Some(p) => p.call1(py, (f,)).map(drop),
                    None => Ok(()),
                });
                match r {
                    Ok(()) => true,
                    Err(e) => {
                        stop = Some(e);
                        false
                    }
                }
            })
        };
        match start {
            Some(s) => case.continue_branch_from(s, to_rpm, max_points, &mut step),
            None => case.continue_branch_with(from_rpm, to_rpm, max_points, &mut step),
        }
    });
    if let Some(e) = stop {
        return Err(e);
    }
    let branch = branch.map_err(continuation_error)?;
    let h = columns(harmonics, case).min(branch.order);
    PyBranch::new(py, case, &branch, h)
}

impl PyBranch {
    fn new(py: Python<'_>, case: &Case, b: &Branch, h: usize) -> PyResult<PyBranch> {
        let n = b.points.len();
        let zp = case.input().pair.pinion_teeth;
        let nu = b.subharmonic.max(1);
        let pts = &b.points;
        let f64s = |f: &dyn Fn(&BranchPoint) -> f64| -> Py<PyArray1<f64>> {
            PyArray1::from_vec(py, pts.iter().map(f).collect()).unbind()
        };
        let bools = |f: &dyn Fn(&BranchPoint) -> bool| -> Py<PyArray1<bool>> {
            PyArray1::from_vec(py, pts.iter().map(f).collect()).unbind()
        };
        let mut dte = Block::new(h, n);
        for p in pts {
            dte.push(&p.dte);
        }
        let known: Vec<bool> = pts.iter().map(|p| p.stability.is_some()).collect();
        let stable = pts
            .iter()
            .map(|p| p.stability.as_ref().is_some_and(|s| s.stable))
            .collect();
        let multiplier = pts
            .iter()
            .map(|p| p.stability.as_ref().map_or(0.0, |s| s.max_multiplier))
            .collect();
        let point_order = pts
            .iter()
            .map(|p| i64::try_from(p.order).map_err(|e| argument("order", e)))
            .collect::<PyResult<Vec<i64>>>()?;
        let estimated: Vec<bool> = pts.iter().map(|p| p.error_estimate.is_some()).collect();
        let estimate = pts
            .iter()
            .map(|p| p.error_estimate.unwrap_or(0.0))
            .collect();
        let index = (0..n)
            .map(|i| i64::try_from(i).map_err(|e| argument("points", e)))
            .collect::<PyResult<Vec<i64>>>()?;
        Ok(PyBranch {
            method: b.method.name(),
            order: b.order,
            subharmonic: b.subharmonic,
            complete: b.complete,
            end: b.end.name(),
            error_estimate: b.error_estimate,
            converged: b.converged,
            folds_rpm: PyArray1::from_slice(py, &b.folds).unbind(),
            period_doublings_rpm: PyArray1::from_slice(py, &b.period_doublings).unbind(),
            branch_point_rpm: b.branch_point,
            point: PyArray1::from_vec(py, index).unbind(),
            speed_rpm: f64s(&|p| p.speed_rpm),
            mesh_frequency_hz: f64s(&|p| mesh_hz(zp, p.speed_rpm)),
            fundamental_hz: f64s(&|p| mesh_hz(zp, p.speed_rpm) / nu as f64),
            stable: masked(py, stable, &known)?,
            max_floquet_multiplier: masked(py, multiplier, &known)?,
            fold: bools(&|p| p.fold),
            point_order: PyArray1::from_vec(py, point_order).unbind(),
            point_error_estimate: masked(py, estimate, &estimated)?,
            dte_mean: f64s(&|p| p.dte.mean),
            dte: Array2::from_shape_vec((n, h), dte.phasor)
                .map_err(|e| argument("harmonics", e))?
                .into_pyarray(py)
                .unbind(),
            dte_polar: Polar::default(),
            min_deflection: f64s(&|p| p.contact.min_deflection),
            contact_loss: bools(&|p| p.contact.contact_loss),
            drive_fraction: f64s(&|p| p.contact.drive_fraction),
            separated_fraction: f64s(&|p| p.contact.separated_fraction),
            back_fraction: f64s(&|p| p.contact.back_fraction),
            impact: pts.iter().map(|p| p.contact.impact.name()).collect(),
            harmonics: h,
            len: n,
        })
    }
}

#[pymethods]
impl PyBranch {
    /// DTE amplitudes `|δ_q|`, m, `(P, H)` (from `dte` at the first access, then kept).
    #[getter]
    fn dte_amplitude(&self, py: Python<'_>) -> Py<PyArray2<f64>> {
        self.dte_polar.amplitude(py, &self.dte)
    }

    /// DTE phases `arg(A_q − i B_q)`, rad, `(P, H)` (from `dte` at the first access, then
    /// kept).
    #[getter]
    fn dte_phase(&self, py: Python<'_>) -> Py<PyArray2<f64>> {
        self.dte_polar.phase(py, &self.dte)
    }

    fn __len__(&self) -> usize {
        self.len
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "Branch(points={}, method={:?}, order={}, complete={}, folds_rpm={})",
            self.len,
            self.method,
            self.order,
            if self.complete { "True" } else { "False" },
            self.folds_rpm.bind(py)
        )
    }
}
