//! `Case.sweep`: many speeds in one call, solved by the library in parallel with the
//! GIL released, returned as 2-D arrays (speeds × harmonics).

use std::cell::RefCell;
use std::sync::Arc;

use gearhbm_case::{Case, ModelKind, Outputs, Response, SweepOptions};
use gearhbm_core::contact::ContactSummary;
use gearhbm_core::hbm::Order;
use gearhbm_core::series::Series;
use numpy::ndarray::Array2;
use numpy::{Complex64, IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::error::{OrRaise, argument};
use crate::polar::Polar;
use crate::response::mesh_hz;
use crate::series::extend_phasors;

/// DTE harmonics per speed (`H`), as the command line's `--harmonics`: no more than an
/// explicit order `N` has; with the automatic order `H`, zero beyond a speed's order.
pub fn columns(harmonics: usize, case: &Case) -> usize {
    match case.options().order {
        Order::Given(n) => harmonics.min(n),
        Order::Auto { .. } => harmonics,
    }
}

/// Rows of complex phasors of one series per speed (or per branch point); amplitudes
/// and phases follow from them on first access ([`Polar`]).
pub struct Block {
    /// Harmonics per row.
    pub width: usize,
    /// `A_q − i B_q`, row after row.
    pub phasor: Vec<Complex64>,
}

impl Block {
    /// Room for `rows` rows of `width` harmonics.
    pub fn new(width: usize, rows: usize) -> Block {
        Block {
            width,
            phasor: Vec::with_capacity(width * rows),
        }
    }

    /// Harmonics `1..=width` of `s` (`Series::coef` is zero beyond its own: a truncated
    /// order has no higher harmonics).
    pub fn push(&mut self, s: &Series) {
        extend_phasors(&mut self.phasor, s, self.width);
    }

    /// The next `width` phasors of `from` as one row; returns the rest.
    fn push_from<'a>(&mut self, from: &'a [Complex64]) -> &'a [Complex64] {
        let (row, rest) = from.split_at(self.width.min(from.len()));
        self.phasor.extend_from_slice(row);
        rest
    }
}

/// One speed's values, taken from its response on the worker thread that computed it
/// (which then also frees the response), so that appending them to the columns in the
/// order of the speeds is all that is left serial.
struct Row {
    speed_rpm: f64,
    order: usize,
    subharmonic: usize,
    error_estimate: Option<f64>,
    converged: Option<bool>,
    /// Largest Floquet multiplier and stability.
    stability: Option<(f64, bool)>,
    dte_mean: f64,
    contact: ContactSummary,
    /// The DTE phasors (`H`), then with bearings those of `x_p` (`2H`), `y_p` (`3H`),
    /// `x_g` (`2H`), `y_g` (`3H`).
    phasors: Vec<Complex64>,
}

impl Row {
    fn of(r: &Response, h: usize, bearings: bool) -> Result<Row, String> {
        let s = &r.solution;
        let mut phasors = Vec::with_capacity(if bearings { 11 * h } else { h });
        extend_phasors(&mut phasors, &s.dte, h);
        if bearings {
            let b = r
                .bearings
                .as_ref()
                .ok_or_else(|| "a response without bearing motion".to_string())?;
            for (x, w) in [
                (&b.xp, 2 * h),
                (&b.yp, 3 * h),
                (&b.xg, 2 * h),
                (&b.yg, 3 * h),
            ] {
                extend_phasors(&mut phasors, x, w);
            }
        }
        Ok(Row {
            speed_rpm: s.speed_rpm,
            order: s.order,
            subharmonic: s.subharmonic.max(1),
            error_estimate: s.error_estimate,
            converged: s.converged,
            stability: s.stability.as_ref().map(|x| (x.max_multiplier, x.stable)),
            dte_mean: s.dte.mean,
            contact: r.contact,
            phasors,
        })
    }
}

/// The columns of a sweep as they are collected, speed by speed.
struct Rows {
    speed_rpm: Vec<f64>,
    order: Vec<i64>,
    subharmonic: Vec<usize>,
    error_estimate: Vec<Option<f64>>,
    converged: Vec<Option<bool>>,
    max_multiplier: Vec<Option<f64>>,
    stable: Vec<Option<bool>>,
    dte_mean: Vec<f64>,
    dte: Block,
    bearings: Option<[Block; 4]>,
    /// `min d(τ)`, `min_deflection < 0`, and the drive, separated, back fractions.
    contact: ContactColumns,
}

/// The contact columns of a sweep's rows (the CLI CSV's `min_deflection`,
/// `contact_loss`, fractions).
#[derive(Default)]
struct ContactColumns {
    min_deflection: Vec<f64>,
    contact_loss: Vec<bool>,
    drive: Vec<f64>,
    separated: Vec<f64>,
    back: Vec<f64>,
}

impl ContactColumns {
    fn push(&mut self, c: &ContactSummary) {
        self.min_deflection.push(c.min_deflection);
        self.contact_loss.push(c.contact_loss);
        self.drive.push(c.drive_fraction);
        self.separated.push(c.separated_fraction);
        self.back.push(c.back_fraction);
    }
}

impl Rows {
    fn new(n: usize, h: usize, bearings: bool) -> Rows {
        Rows {
            speed_rpm: Vec::with_capacity(n),
            order: Vec::with_capacity(n),
            subharmonic: Vec::with_capacity(n),
            error_estimate: Vec::with_capacity(n),
            converged: Vec::with_capacity(n),
            max_multiplier: Vec::with_capacity(n),
            stable: Vec::with_capacity(n),
            dte_mean: Vec::with_capacity(n),
            dte: Block::new(h, n),
            bearings: bearings.then(|| {
                [
                    Block::new(2 * h, n),
                    Block::new(3 * h, n),
                    Block::new(2 * h, n),
                    Block::new(3 * h, n),
                ]
            }),
            contact: ContactColumns::default(),
        }
    }

    fn push(&mut self, r: Row) -> Result<(), String> {
        self.speed_rpm.push(r.speed_rpm);
        self.order
            .push(i64::try_from(r.order).map_err(|e| e.to_string())?);
        self.subharmonic.push(r.subharmonic);
        self.error_estimate.push(r.error_estimate);
        self.converged.push(r.converged);
        self.max_multiplier.push(r.stability.map(|x| x.0));
        self.stable.push(r.stability.map(|x| x.1));
        self.dte_mean.push(r.dte_mean);
        let rest = self.dte.push_from(&r.phasors);
        self.contact.push(&r.contact);
        if let Some(blocks) = &mut self.bearings {
            let mut rest = rest;
            for block in blocks.iter_mut() {
                rest = block.push_from(rest);
            }
        }
        Ok(())
    }
}

/// Every speed's value, or None when any speed lacks it (it is then absent for the
/// whole sweep, e.g. the error estimate of an explicit order).
fn all<T: Copy>(v: &[Option<T>]) -> Option<Vec<T>> {
    v.iter().copied().collect()
}

thread_local! {
    /// Rayon pools of a given size, built once per size and per calling thread:
    /// `threads=n` runs the sweep's speeds on `n` threads instead of the global pool (one
    /// per core). Per calling thread, because a pool shared between Python threads would
    /// run their sweeps one after the other (`install` waits for the pool's threads):
    /// two Python threads sweeping with `threads=1` each get a pool of their own and run
    /// side by side.
    static POOLS: RefCell<Vec<(usize, Arc<rayon::ThreadPool>)>> = const { RefCell::new(Vec::new()) };
}

pub fn pool(threads: usize) -> PyResult<Arc<rayon::ThreadPool>> {
    if threads == 0 {
        return Err(argument(
            "threads",
            "must be at least 1 (or None for all cores)",
        ));
    }
    if let Some(p) = POOLS.with_borrow(|pools| {
        pools
            .iter()
            .find(|(n, _)| *n == threads)
            .map(|(_, p)| Arc::clone(p))
    }) {
        return Ok(p);
    }
    let p = Arc::new(
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| argument("threads", e))?,
    );
    POOLS.with_borrow_mut(|pools| pools.push((threads, Arc::clone(&p))));
    Ok(p)
}

/// A sweep's results: one row per speed, in the order of the speeds.
#[pyclass(frozen, module = "gearhbm", name = "Sweep")]
pub struct PySweep {
    /// Pinion speeds, rpm, shape `(S,)`.
    #[pyo3(get)]
    speed_rpm: Py<PyArray1<f64>>,
    /// Mesh frequency `z_p n / 60`, Hz, shape `(S,)`.
    #[pyo3(get)]
    mesh_frequency_hz: Py<PyArray1<f64>>,
    /// Fundamental `mesh_frequency_hz / subharmonic`, Hz, shape `(S,)`: column `q − 1`
    /// of the harmonic arrays is harmonic `q` of it.
    #[pyo3(get)]
    fundamental_hz: Py<PyArray1<f64>>,
    /// Harmonic order `N` per speed, int64, shape `(S,)`.
    #[pyo3(get)]
    order: Py<PyArray1<i64>>,
    /// The automatic order's error estimate per speed, shape `(S,)`; None with an
    /// explicit order.
    #[pyo3(get)]
    error_estimate: Option<Py<PyArray1<f64>>>,
    /// Whether the automatic order met its tolerance, bool, shape `(S,)`; else None.
    #[pyo3(get)]
    converged: Option<Py<PyArray1<bool>>>,
    /// Largest Floquet multiplier per speed (with `stability=True`), else None.
    #[pyo3(get)]
    max_floquet_multiplier: Option<Py<PyArray1<f64>>>,
    /// Floquet stability per speed (with `stability=True`), else None.
    #[pyo3(get)]
    stable: Option<Py<PyArray1<bool>>>,
    /// Mean DTE `A_0`, m, shape `(S,)`.
    #[pyo3(get)]
    dte_mean: Py<PyArray1<f64>>,
    /// DTE phasors `A_q − i B_q`, m, complex128, shape `(S, H)`.
    #[pyo3(get)]
    dte: Py<PyArray2<Complex64>>,
    dte_polar: Polar,
    /// Pinion LOA bearing displacement phasors, m, shape `(S, 2H)`; None without
    /// bearings.
    #[pyo3(get)]
    xp: Option<Py<PyArray2<Complex64>>>,
    /// Pinion OLOA displacement phasors, m, shape `(S, 3H)`; None without bearings.
    #[pyo3(get)]
    yp: Option<Py<PyArray2<Complex64>>>,
    /// Gear LOA displacement phasors, m, shape `(S, 2H)`; None without bearings.
    #[pyo3(get)]
    xg: Option<Py<PyArray2<Complex64>>>,
    /// Gear OLOA displacement phasors, m, shape `(S, 3H)`; None without bearings.
    #[pyo3(get)]
    yg: Option<Py<PyArray2<Complex64>>>,
    /// The polar forms of `xp`, `yp`, `xg`, `yg`, in that order
    /// ([`PySweep::bearing_amplitude`]).
    bearing_polar: [Polar; 4],
    /// `min_τ d(τ)` of each speed's solution (`d = δ − e`, the mesh deflection), m,
    /// shape `(S,)`.
    #[pyo3(get)]
    min_deflection: Py<PyArray1<f64>>,
    /// `min_deflection < 0`, bool `(S,)`: the teeth separate somewhere in the period
    /// (for the linear model: its answer does not hold at that speed).
    #[pyo3(get)]
    contact_loss: Py<PyArray1<bool>>,
    /// Share of the period on the drive flanks (`d > 0`), 0..1, shape `(S,)`.
    #[pyo3(get)]
    drive_fraction: Py<PyArray1<f64>>,
    /// Share of the period with the teeth separated, 0..1, shape `(S,)`.
    #[pyo3(get)]
    separated_fraction: Py<PyArray1<f64>>,
    /// Share of the period on the back flanks (`d < −b`), 0..1, shape `(S,)`.
    #[pyo3(get)]
    back_fraction: Py<PyArray1<f64>>,
    /// The contact law solved: `"linear"` or `"backlash"`.
    #[pyo3(get)]
    contact_model: &'static str,
    /// DTE harmonics per speed `H`.
    #[pyo3(get)]
    harmonics: usize,
    /// `"sdof"` or `"6dof"`.
    #[pyo3(get)]
    model: &'static str,
    /// `"fixed"`, `"galerkin"`, `"collocation"` or `"time"`.
    #[pyo3(get)]
    method: &'static str,
    /// Subharmonic index `ν`.
    #[pyo3(get)]
    subharmonic: usize,
    len: usize,
}

/// What one sweep is asked for.
pub struct SweepRequest {
    /// Pinion speeds, rpm.
    pub speeds: Vec<f64>,
    /// DTE harmonics per speed (before the explicit-order cap).
    pub harmonics: usize,
    /// Floquet multipliers per speed.
    pub stability: bool,
    /// SDOF or 6DOF.
    pub model: ModelKind,
    /// Rayon threads (None: the global pool).
    pub threads: Option<usize>,
}

/// Runs the sweep with the GIL released and returns its arrays.
pub fn sweep(py: Python<'_>, case: &Case, req: SweepRequest) -> PyResult<PySweep> {
    if req.harmonics == 0 {
        return Err(argument("harmonics", "must be at least 1"));
    }
    let h = columns(req.harmonics, case);
    let bearings = case.bearings().is_some();
    let options = SweepOptions {
        stability: req.stability,
        // the loads only where the bearing motion needs them, and only to the harmonics
        // the arrays keep (as the CLI's CSV)
        outputs: if bearings {
            Outputs::Truncated { harmonics: h }
        } else {
            Outputs::Dte
        },
        model: req.model,
        ..SweepOptions::default()
    };
    let pool = req.threads.map(pool).transpose()?;
    let speeds = req.speeds;
    let n = speeds.len();
    let rows = py.detach(|| {
        let mut rows = Rows::new(n, h, bearings);
        let mut run = || {
            case.sweep_map_each(
                &speeds,
                &options,
                |r| Row::of(&r, h, bearings),
                |row| rows.push(row),
            )
        };
        match &pool {
            Some(p) => p.install(run),
            None => run(),
        }
        .map(|()| rows)
    });
    let rows = rows.py()?;
    let teeth = case.input().pair.pinion_teeth;
    let mesh: Vec<f64> = rows.speed_rpm.iter().map(|&s| mesh_hz(teeth, s)).collect();
    let fundamental: Vec<f64> = mesh
        .iter()
        .zip(&rows.subharmonic)
        .map(|(m, &nu)| m / nu as f64)
        .collect();
    let v1 = |v: Vec<f64>| PyArray1::from_vec(py, v).unbind();
    let b1 = |v: Vec<bool>| PyArray1::from_vec(py, v).unbind();
    let cgrid = |w: usize, v: Vec<Complex64>| -> PyResult<Py<PyArray2<Complex64>>> {
        Ok(Array2::from_shape_vec((n, w), v)
            .map_err(|e| argument("harmonics", e))?
            .into_pyarray(py)
            .unbind())
    };
    let options = case.options();
    let nu = rows
        .subharmonic
        .first()
        .copied()
        .unwrap_or(options.subharmonic);
    let mut out = PySweep {
        speed_rpm: v1(rows.speed_rpm),
        mesh_frequency_hz: v1(mesh),
        fundamental_hz: v1(fundamental),
        order: PyArray1::from_vec(py, rows.order).unbind(),
        error_estimate: all(&rows.error_estimate).map(v1),
        converged: all(&rows.converged).map(b1),
        max_floquet_multiplier: all(&rows.max_multiplier).map(v1),
        stable: all(&rows.stable).map(b1),
        dte_mean: v1(rows.dte_mean),
        dte: cgrid(h, rows.dte.phasor)?,
        dte_polar: Polar::default(),
        xp: None,
        yp: None,
        xg: None,
        yg: None,
        bearing_polar: Default::default(),
        min_deflection: v1(rows.contact.min_deflection),
        contact_loss: b1(rows.contact.contact_loss),
        drive_fraction: v1(rows.contact.drive),
        separated_fraction: v1(rows.contact.separated),
        back_fraction: v1(rows.contact.back),
        contact_model: case.contact().name(),
        harmonics: h,
        model: req.model.name(),
        method: options.method.name(),
        subharmonic: nu,
        len: n,
    };
    if let Some([xp, yp, xg, yg]) = rows.bearings {
        out.xp = Some(cgrid(xp.width, xp.phasor)?);
        out.yp = Some(cgrid(yp.width, yp.phasor)?);
        out.xg = Some(cgrid(xg.width, xg.phasor)?);
        out.yg = Some(cgrid(yg.width, yg.phasor)?);
    }
    Ok(out)
}

impl PySweep {
    /// `|z|` of bearing phasor array `i` (`xp`, `yp`, `xg`, `yg`), None without bearings.
    fn bearing_amplitude(&self, py: Python<'_>, i: usize) -> Option<Py<PyArray2<f64>>> {
        [&self.xp, &self.yp, &self.xg, &self.yg][i]
            .as_ref()
            .map(|z| self.bearing_polar[i].amplitude(py, z))
    }
}

#[pymethods]
impl PySweep {
    /// DTE amplitudes `|δ_q|`, m, shape `(S, H)` (computed from `dte` at the first
    /// access, then kept).
    #[getter]
    fn dte_amplitude(&self, py: Python<'_>) -> Py<PyArray2<f64>> {
        self.dte_polar.amplitude(py, &self.dte)
    }

    /// DTE phases `arg(A_q − i B_q)`, rad, shape `(S, H)` (computed from `dte` at the
    /// first access, then kept).
    #[getter]
    fn dte_phase(&self, py: Python<'_>) -> Py<PyArray2<f64>> {
        self.dte_polar.phase(py, &self.dte)
    }

    /// `|x_p,q|`, m, shape `(S, 2H)`; None without bearings.
    #[getter]
    fn xp_amplitude(&self, py: Python<'_>) -> Option<Py<PyArray2<f64>>> {
        self.bearing_amplitude(py, 0)
    }

    /// `|y_p,q|`, m, shape `(S, 3H)`; None without bearings.
    #[getter]
    fn yp_amplitude(&self, py: Python<'_>) -> Option<Py<PyArray2<f64>>> {
        self.bearing_amplitude(py, 1)
    }

    /// `|x_g,q|`, m, shape `(S, 2H)`; None without bearings.
    #[getter]
    fn xg_amplitude(&self, py: Python<'_>) -> Option<Py<PyArray2<f64>>> {
        self.bearing_amplitude(py, 2)
    }

    /// `|y_g,q|`, m, shape `(S, 3H)`; None without bearings.
    #[getter]
    fn yg_amplitude(&self, py: Python<'_>) -> Option<Py<PyArray2<f64>>> {
        self.bearing_amplitude(py, 3)
    }

    fn __len__(&self) -> usize {
        self.len
    }

    fn __repr__(&self) -> String {
        format!(
            "Sweep(speeds={}, harmonics={}, model={:?}, method={:?})",
            self.len, self.harmonics, self.model, self.method
        )
    }
}
