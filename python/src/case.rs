//! `gearhbm.Case`: a parsed and checked case (the library's `gearhbm_case::Case`), with
//! changed copies, solves, sweeps and modes.

use std::path::{Path, PathBuf};

use gearhbm_case::{Case, CaseError, DEFAULT_MAX_POINTS, ModelKind, resolve_key};
use gearhbm_core::contact::ContactModel;
use gearhbm_core::hbm::Order;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString, PyTuple};

use crate::attractors::{CensusArgs, PyAttractor, PyAttractors, attractors};
use crate::branch::{PyBranch, Range, continuation};
use crate::error::{OrRaise, case_error, from_case};
use crate::modes::{PyCriticalSpeeds, PyModes};
use crate::response::PyResponse;
use crate::solver_args::{model_kind, overrides};
use crate::stability_map::{PyStabilityMap, stability_map};
use crate::sweep::{PySweep, SweepRequest, sweep};
use crate::values::{table_to_py, to_py, to_table, to_toml};

// the default of `Case.continuation`'s `max_points`, written out in its signature
const _: () = assert!(
    DEFAULT_MAX_POINTS == 2000,
    "Case.continuation's max_points default"
);

/// One gear pair case: geometry, load, mesh, bearings, contact and solver options,
/// checked like a case file (docs/case-file.md). Immutable: `replace` gives a changed
/// copy. Pickles as its self-contained TOML text.
#[pyclass(frozen, module = "gearhbm", name = "Case")]
pub struct PyCase {
    case: Case,
}

/// `source` is TOML text rather than a path: it has a line break or an `=`.
fn is_toml_text(s: &str) -> bool {
    s.contains('\n') || s.contains('=')
}

#[pymethods]
impl PyCase {
    /// A case from a case file (a path: `str` or `os.PathLike`) or from TOML text (a
    /// `str` with a line break or an `=`). CSV tables named by `file = "…"` are read
    /// relative to the file's directory, or for text relative to `base` (default: the
    /// working directory).
    #[staticmethod]
    #[pyo3(signature = (source, /, *, base = None))]
    fn from_toml(source: &Bound<'_, PyAny>, base: Option<PathBuf>) -> PyResult<PyCase> {
        if let Ok(s) = source.cast::<PyString>() {
            let s: String = s.extract()?;
            let s = s.as_str();
            if is_toml_text(s) {
                let base = base.unwrap_or_else(|| PathBuf::from("."));
                return Case::parse(s, "case", &base).py().map(PyCase::from);
            }
            return Case::load(s).py().map(PyCase::from);
        }
        let path: PathBuf = source.extract()?;
        Case::load(path).py().map(PyCase::from)
    }

    /// A case from a dict with the structure of the case file (`{"pair": {...},
    /// "load": {...}, "mesh": {"stiffness": {...}}, ...}`); lists and numpy arrays give
    /// arrays. `base` is the directory of `file = "…"` tables (default: the working
    /// directory).
    #[staticmethod]
    #[pyo3(signature = (table, /, *, base = None))]
    fn from_dict(table: &Bound<'_, PyDict>, base: Option<PathBuf>) -> PyResult<PyCase> {
        let t = to_table("", table)?;
        let base = base.unwrap_or_else(|| PathBuf::from("."));
        Case::from_table(t, "case", &base).py().map(PyCase::from)
    }

    /// The case as TOML text (self-contained: CSV tables inline); `from_toml` reads it
    /// back into the same case.
    fn to_toml(&self) -> String {
        self.case.to_toml()
    }

    /// The case as a dict of sections (the structure `from_dict` takes).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        table_to_py(py, self.case.table())
    }

    /// The value of one key (dotted, `"mesh.friction_coefficient"`, or its last part
    /// where unambiguous, `"friction_coefficient"`), or None when the case does not set
    /// it.
    fn get<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Option<Bound<'py, PyAny>>> {
        let dotted = resolve_key(key).map_err(|e| model_error(&self.case, e))?;
        let mut v: Option<&toml::Value> = None;
        let mut table = Some(self.case.table());
        for part in dotted.split('.') {
            v = table.and_then(|t| t.get(part));
            table = v.and_then(toml::Value::as_table);
        }
        v.map(|v| to_py(py, v)).transpose()
    }

    /// A changed copy: keys by name as keywords (`torque_pinion=31.07`,
    /// `friction_coefficient=0.07`; the last part of a dotted key where unambiguous) or
    /// dotted in a dict (`{"mesh.static_error.e": [...], "solver.method": "time"}`),
    /// applied together and checked like a case file. Units as in the case file (SI).
    #[pyo3(signature = (changes = None, /, **keys))]
    fn replace(
        &self,
        changes: Option<&Bound<'_, PyDict>>,
        keys: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<PyCase> {
        let mut all: Vec<(String, toml::Value)> = Vec::new();
        for d in [changes, keys].into_iter().flatten() {
            for (k, v) in d.iter() {
                let k: String = k
                    .extract()
                    .map_err(|_| case_error(None, format!("case keys are strings, got {k}")))?;
                let v = to_toml(&k, &v)?;
                all.push((k, v));
            }
        }
        let changed = self
            .case
            .with_all(all.iter().map(|(k, v)| (k.as_str(), v.clone())));
        match changed {
            Ok(c) => Ok(c.into()),
            Err(CaseError::Syntax { origin, message }) => {
                // the base case parsed, so an unknown or ill-typed key is one of the
                // changed ones: the first that fails alone is the one to name
                let culprit = all
                    .iter()
                    .find(|(k, v)| {
                        matches!(self.case.with(k, v.clone()), Err(CaseError::Syntax { .. }))
                    })
                    .map(|(k, _)| resolve_key(k).unwrap_or_else(|_| k.clone()));
                Err(match culprit {
                    Some(k) => case_error(Some(&k), format!("{origin}: {k}: {message}")),
                    None => case_error(None, format!("{origin}: {message}")),
                })
            }
            Err(e) => Err(from_case(e)),
        }
    }

    /// A copy at pinion torque `torque` (N m); a given `[load] torque_gear` is scaled in
    /// proportion, and with `[mesh.stiffness] kind = "geometry"` the stiffness is
    /// recomputed for the new torque.
    fn at_torque(&self, torque: f64) -> PyResult<PyCase> {
        self.case.at_torque(torque).py().map(PyCase::from)
    }

    /// The periodic response at pinion speed `speed_rpm` (rpm; default `[load]
    /// speed_rpm`), with Floquet stability, mesh loads, friction forces and (with
    /// bearings) bearing motion. The keywords override `[solver]` as the command line's
    /// flags do: `method` ("fixed", "galerkin", "collocation", "time"), `order` (N or
    /// "auto"), `coefficients` ("exact", "truncated"), `points`, `subharmonic`,
    /// `tolerance`, `max_order`; `model` is "sdof" or "6dof" (shooting, needs bearings,
    /// method "time" and an explicit order). The GIL is released while it solves.
    #[pyo3(signature = (speed_rpm = None, *, model = "sdof", **solver))]
    fn solve(
        &self,
        py: Python<'_>,
        speed_rpm: Option<f64>,
        model: &str,
        solver: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<PyResponse> {
        let o = overrides(solver)?;
        let kind = model_kind(model)?;
        let case = self.case.with_solver(&o).py()?;
        let rpm = case.speed(speed_rpm).py()?;
        let r = py
            .detach(|| match kind {
                ModelKind::Sdof => case.solve(rpm),
                ModelKind::SixDof => case.solve_sixdof(rpm),
            })
            .py()?;
        PyResponse::new(py, &case, r)
    }

    /// The response at every speed of `speeds` (rpm, any 1-D array-like), solved by the
    /// library in parallel with the GIL released, as arrays of shape `(speeds,
    /// harmonics)`: `harmonics` DTE harmonics of the fundamental per speed (`H`; no more
    /// than an explicit order has), bearing displacements `2H`/`3H` with bearings.
    /// `stability=True` adds the largest Floquet multiplier per speed. `threads` runs
    /// the speeds on that many threads (default: all cores; 1 in a worker that runs one
    /// task per core). Solver keywords as in `solve`.
    #[pyo3(signature = (
        speeds, *, harmonics = 8, stability = false, model = "sdof", threads = None,
        **solver
    ))]
    #[allow(clippy::too_many_arguments)]
    fn sweep(
        &self,
        py: Python<'_>,
        speeds: numpy::PyArrayLike1<'_, f64, numpy::AllowTypeChange>,
        harmonics: i64,
        stability: bool,
        model: &str,
        threads: Option<i64>,
        solver: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<PySweep> {
        let o = overrides(solver)?;
        let kind = model_kind(model)?;
        let harmonics = usize::try_from(harmonics)
            .map_err(|_| crate::error::argument("harmonics", "must be at least 1"))?;
        let threads = threads_arg(threads)?;
        let case = self.case.with_solver(&o).py()?;
        let req = SweepRequest {
            speeds: speeds.as_array().to_vec(),
            harmonics,
            stability,
            model: kind,
            threads,
        };
        sweep(py, &case, req)
    }

    /// The branch of periodic solutions of the backlash model (`[contact] model =
    /// "backlash"`, docs/contact.md) from the one reached at `from_rpm` (rpm) from the
    /// linear solution until the speed reaches `to_rpm` (rpm), followed by
    /// pseudo-arclength continuation through its folds (the speed may turn back, and
    /// pass beyond `from_rpm`), every point with its Floquet stability: `gearhbm
    /// continue`. `harmonics` is `H`, the DTE harmonics per point (no more than the
    /// branch's order). Solver keywords as in `solve`: `method` "galerkin" (nonlinear
    /// harmonic balance; with the automatic order the branch is recomputed at `N = 16,
    /// 32, …` until every point settles to `tolerance`) or "time" (shooting, the
    /// reference branch; needs `order`), `order`, `tolerance`, `max_order`,
    /// `subharmonic`. `max_points` (at least 2) bounds the points; `Branch.end` says why
    /// the branch ended (`"point_limit"` at it). `progress`, if given, is called with the fraction (0..1) of the
    /// way from `from_rpm` to `to_rpm` after every point; an exception it raises (or
    /// Ctrl-C) stops the continuation and propagates. The GIL is released between
    /// those calls. `start`, an `Attractor` of `attractors(from_rpm)`, starts the
    /// branch from that orbit instead (with its period; `gearhbm continue
    /// --from-attractor`).
    // the default written out (a constant would show as `...` in the signature the stubs
    // are checked against); the assertion below keeps it the library's
    #[pyo3(signature = (from_rpm, to_rpm, *, harmonics = 8, max_points = 2000, progress = None, start = None, **solver))]
    #[allow(clippy::too_many_arguments)]
    fn continuation(
        &self,
        py: Python<'_>,
        from_rpm: f64,
        to_rpm: f64,
        harmonics: i64,
        max_points: i64,
        progress: Option<Py<PyAny>>,
        start: Option<Py<PyAttractor>>,
        solver: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<PyBranch> {
        let o = overrides(solver)?;
        let harmonics = usize::try_from(harmonics)
            .map_err(|_| crate::error::argument("harmonics", "must be at least 1"))?;
        let max_points = usize::try_from(max_points).map_err(|_| {
            crate::error::argument("max_points", "a branch needs at least 2 points")
        })?;
        let case = self.case.with_solver(&o).py()?;
        let start = start.map(|a| a.get().orbit().clone());
        if let Some(s) = &start
            && s.speed_rpm != from_rpm
        {
            return Err(crate::error::argument(
                "start",
                format!(
                    "is an attractor at {} rpm, not at from_rpm = {from_rpm}",
                    s.speed_rpm
                ),
            ));
        }
        let range = Range {
            from_rpm,
            to_rpm,
            max_points,
            start: start.as_ref(),
        };
        continuation(py, &case, &range, harmonics, progress)
    }

    /// With `[contact] model = "backlash"`: every stable periodic orbit at `speed_rpm`
    /// and the share of a `grid × grid` grid of initial states `(δ(0), dδ/dt(0))` (m,
    /// m/s; `delta`, `velocity` as `(lo, hi)`, default: from beyond the back flank to ten
    /// static deflections, and the rates of a six-static-deflection oscillation at mesh
    /// frequency) whose motion settles on it: `gearhbm attractors`. Each start is
    /// followed in time by the shooting reference for at most `max_cycles` mesh cycles,
    /// looking for orbits of period 1 to `max_period` (at most 8); `harmonics` DTE
    /// harmonics of each orbit's fundamental. The starts run in parallel with the GIL
    /// released; every 50 ms `progress` (a callable) gets the fraction of the starts
    /// followed, and an exception it raises (or Ctrl-C) stops the census.
    #[pyo3(signature = (speed_rpm, *, grid = 15, delta = None, velocity = None, max_period = 4, max_cycles = 4000, harmonics = 8, progress = None))]
    #[allow(clippy::too_many_arguments)]
    fn attractors(
        &self,
        py: Python<'_>,
        speed_rpm: f64,
        grid: i64,
        delta: Option<(f64, f64)>,
        velocity: Option<(f64, f64)>,
        max_period: i64,
        max_cycles: i64,
        harmonics: i64,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<PyAttractors> {
        let args = CensusArgs {
            speed_rpm,
            grid,
            delta,
            velocity,
            max_period,
            max_cycles,
            harmonics,
            progress,
        };
        attractors(py, &self.case, args)
    }

    /// The largest Floquet multiplier of the SDOF equation (docs/model.md §7) on the
    /// grid `values` of the case key `key` × pinion `speeds` (rpm), all points in
    /// parallel with the GIL released: `gearhbm stability-map`. `key` is a dotted
    /// case-file name or an unambiguous last component (`"damping_ratio"` means
    /// `mesh.damping_ratio`); `values` are in the key's case-file unit. Keys that cannot
    /// change the multipliers (bearings, masses, solver and contact keys, the speed, the
    /// gear torque, the pinion torque unless the stiffness comes from the geometry) are
    /// refused with the reason. The multipliers come from the time-domain monodromy, so
    /// no solver keywords apply. `threads` as in `sweep`.
    #[pyo3(signature = (speeds, key, values, *, threads = None))]
    fn stability_map(
        &self,
        py: Python<'_>,
        speeds: numpy::PyArrayLike1<'_, f64, numpy::AllowTypeChange>,
        key: &str,
        values: numpy::PyArrayLike1<'_, f64, numpy::AllowTypeChange>,
        threads: Option<i64>,
    ) -> PyResult<PyStabilityMap> {
        let threads = threads_arg(threads)?;
        stability_map(
            py,
            &self.case,
            speeds.as_array().to_vec(),
            key,
            values.as_array().to_vec(),
            threads,
        )
    }

    /// Natural frequencies (Hz) of the line-of-action subsystem and the SDOF one.
    fn modes(&self, py: Python<'_>) -> PyResult<PyModes> {
        Ok(PyModes::new(py, self.case.modes().py()?))
    }

    /// Critical speeds (rpm) of mesh orders `1..=orders` against every natural
    /// frequency, with bands of `±margin` (relative, `0 ≤ margin < 1`).
    #[pyo3(signature = (orders = 4, margin = 0.1))]
    fn critical_speeds(
        &self,
        py: Python<'_>,
        orders: i64,
        margin: f64,
    ) -> PyResult<PyCriticalSpeeds> {
        let orders = usize::try_from(orders)
            .map_err(|_| crate::error::argument("orders", "must be at least 1"))?;
        let cs = self.case.critical_speeds(orders, margin).py()?;
        PyCriticalSpeeds::new(py, &cs)
    }

    /// Where the case came from: its path, or "case".
    #[getter]
    fn origin(&self) -> &str {
        self.case.origin()
    }

    /// `[load] speed_rpm`, rpm, or None.
    #[getter]
    fn speed_rpm(&self) -> Option<f64> {
        self.case.speed_rpm()
    }

    /// Whether the case has `[bearings]` (bearing outputs, LOA modes, the 6DOF model).
    #[getter]
    fn has_bearings(&self) -> bool {
        self.case.bearings().is_some()
    }

    /// Number of pinion teeth `z_p` (mesh frequency `z_p n / 60` Hz at `n` rpm).
    #[getter]
    fn pinion_teeth(&self) -> u32 {
        self.case.input().pair.pinion_teeth
    }

    /// The resolved solver options: `method`, `coefficients`, `order` (N or "auto"),
    /// `tolerance` and `max_order` (automatic order), `points`, `subharmonic`.
    #[getter]
    fn solver<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let o = self.case.options();
        let d = PyDict::new(py);
        d.set_item("method", o.method.name())?;
        d.set_item("coefficients", o.variant.name())?;
        match o.order {
            Order::Given(n) => d.set_item("order", n)?,
            Order::Auto {
                tolerance,
                max_order,
            } => {
                d.set_item("order", "auto")?;
                d.set_item("tolerance", tolerance)?;
                d.set_item("max_order", max_order)?;
            }
        }
        d.set_item("points", o.points)?;
        d.set_item("subharmonic", o.subharmonic)?;
        Ok(d)
    }

    /// The contact law: `{"model": "linear"}` or `{"model": "backlash", "backlash": b_l
    /// (m, inf: drive flank only), "damping": "contact" | "always"}`.
    #[getter]
    fn contact<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let c = self.case.contact();
        d.set_item("model", c.name())?;
        if let ContactModel::Backlash(b) = c {
            d.set_item("backlash", b.backlash)?;
            d.set_item("damping", b.damping.name())?;
        }
        Ok(d)
    }

    /// Reads back the pickled TOML text (internal: the target of `__reduce__`).
    #[staticmethod]
    fn _from_pickle(text: &str, origin: &str) -> PyResult<PyCase> {
        Case::parse(text, origin, Path::new("."))
            .py()
            .map(PyCase::from)
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let this = slf.get();
        let ctor = py.get_type::<PyCase>().getattr("_from_pickle")?;
        let args = PyTuple::new(py, [this.case.to_toml(), this.case.origin().to_string()])?;
        PyTuple::new(py, [ctor.into_any(), args.into_any()])
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PyCase>()
            .is_ok_and(|o| o.get().case.table() == self.case.table())
    }

    fn __copy__(slf: PyRef<'_, Self>) -> PyRef<'_, Self> {
        slf
    }

    fn __deepcopy__<'py>(slf: PyRef<'py, Self>, _memo: &Bound<'py, PyAny>) -> PyRef<'py, Self> {
        slf
    }

    fn __repr__(&self) -> String {
        let i = self.case.input();
        format!(
            "Case(origin={:?}, teeth={}/{}, torque_pinion={} N m, method={:?})",
            self.case.origin(),
            i.pair.pinion_teeth,
            i.pair.gear_teeth,
            i.torque_pinion,
            self.case.options().method.name()
        )
    }
}

impl From<Case> for PyCase {
    fn from(case: Case) -> Self {
        PyCase { case }
    }
}

/// `threads=`: a positive thread count, or None for all cores.
fn threads_arg(threads: Option<i64>) -> PyResult<Option<usize>> {
    threads
        .map(|t| {
            usize::try_from(t).map_err(|_| {
                crate::error::argument("threads", "must be at least 1 (or None for all cores)")
            })
        })
        .transpose()
}

fn model_error(case: &Case, e: gearhbm_core::error::Error) -> PyErr {
    from_case(CaseError::Model {
        origin: case.origin().to_string(),
        source: e,
    })
}
