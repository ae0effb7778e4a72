//! `gearhbm.Contact`: the contact state of a periodic solution, as the command line's
//! `contact` object (docs/cli.md, docs/model.md §11).

use gearhbm_core::contact::ContactSummary;
use pyo3::prelude::*;

/// How the teeth touch over one period of the solution. `d(τ) = δ(τ) − e(τ)` is the
/// deflection of the mesh (m): the drive flanks are in contact while `d > 0`, the teeth
/// separated while `−b ≤ d ≤ 0` and the back flanks in contact while `d < −b` (`b` the
/// backlash of the case; infinite for the linear model).
#[pyclass(frozen, module = "gearhbm", name = "Contact")]
pub struct PyContact {
    /// `"linear"` or `"backlash"`: the contact law the solution was computed with.
    #[pyo3(get)]
    model: &'static str,
    /// `min_τ d(τ)`, m. Negative: the teeth separate somewhere in the period.
    #[pyo3(get)]
    min_deflection: f64,
    /// `min_deflection < 0`. For the linear model: the linear solution does not hold at
    /// this speed (it has the teeth pull on each other).
    #[pyo3(get)]
    contact_loss: bool,
    /// Share of the period with `d > 0` (drive flanks in contact), 0..1.
    #[pyo3(get)]
    drive_fraction: f64,
    /// Share of the period with the teeth separated, 0..1.
    #[pyo3(get)]
    separated_fraction: f64,
    /// Share of the period on the back flanks, 0..1.
    #[pyo3(get)]
    back_fraction: f64,
    /// `"none"`, `"single-sided"` or `"double-sided"` (back-flank) impacts.
    #[pyo3(get)]
    impact: &'static str,
}

impl PyContact {
    /// The Python object of `c`.
    pub fn new(py: Python<'_>, c: &ContactSummary) -> PyResult<Py<PyContact>> {
        Py::new(
            py,
            PyContact {
                model: c.model.name(),
                min_deflection: c.min_deflection,
                contact_loss: c.contact_loss,
                drive_fraction: c.drive_fraction,
                separated_fraction: c.separated_fraction,
                back_fraction: c.back_fraction,
                impact: c.impact.name(),
            },
        )
    }

    /// `"none"`, `"single-sided"` or `"double-sided"`.
    pub fn impact(&self) -> &'static str {
        self.impact
    }
}

#[pymethods]
impl PyContact {
    fn __repr__(&self) -> String {
        format!(
            "Contact(model={:?}, min_deflection={:e}, contact_loss={}, impact={:?})",
            self.model, self.min_deflection, self.contact_loss, self.impact
        )
    }
}
