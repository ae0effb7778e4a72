//! `Case.attractors`, `gearhbm.Attractors` and `gearhbm.Attractor`: the stable periodic
//! orbits of the backlash model at one speed and their basins (the library's
//! `Case::attractors`), as `gearhbm attractors` prints them.

use gearhbm_case::{AttractorOptions, Case, Census, CensusOptions, Outcome};
use gearhbm_core::contact::shooting::ContactOrbit;
use numpy::PyArray1;
use numpy::PyArray2;
use numpy::ndarray::Array2;
use pyo3::prelude::*;

use crate::contact::PyContact;
use crate::error::{OrRaise, argument};
use crate::response::mesh_hz;
use crate::series::PySeries;

/// One attractor: a stable periodic orbit of period `period` mesh cycles and the starts
/// of the grid that settle on it.
#[pyclass(frozen, module = "gearhbm", name = "Attractor")]
pub struct PyAttractor {
    /// The orbit's shortest period `ν`, mesh cycles.
    #[pyo3(get)]
    period: usize,
    /// `mesh_frequency_hz / period`, Hz: harmonic `q` of `dte` is `q` times it.
    #[pyo3(get)]
    fundamental_hz: f64,
    /// Starts that settle on it.
    #[pyo3(get)]
    starts: usize,
    /// `starts` over all starts of the grid.
    #[pyo3(get)]
    share: f64,
    /// Always True: only stable orbits attract.
    #[pyo3(get)]
    stable: bool,
    /// Largest Floquet multiplier modulus over one period (`ν` mesh cycles).
    #[pyo3(get)]
    max_floquet_multiplier: f64,
    /// The orbit's `ν` states at `τ = 0, 1, …, ν − 1` mesh cycles: `(δ, dδ/dt)`, m and
    /// m/s, float64 `(ν, 2)`.
    #[pyo3(get)]
    state: Py<PyArray2<f64>>,
    /// The DTE `δ`, m, in harmonics of `fundamental_hz`.
    #[pyo3(get)]
    dte: Py<PySeries>,
    /// The orbit's contact state (exact: its switches were located as events).
    #[pyo3(get)]
    contact: Py<PyContact>,
    orbit: ContactOrbit,
}

impl PyAttractor {
    /// The shooting orbit, for a continuation from it.
    pub fn orbit(&self) -> &ContactOrbit {
        &self.orbit
    }
}

#[pymethods]
impl PyAttractor {
    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "Attractor(period={}, share={}, max_floquet_multiplier={}, impact={:?})",
            self.period,
            self.share,
            self.max_floquet_multiplier,
            self.contact.bind(py).get().impact()
        )
    }
}

/// The attractors at one speed: `S` starts of a grid of initial states and the stable
/// orbits their motions settle on.
#[pyclass(frozen, module = "gearhbm", name = "Attractors")]
pub struct PyAttractors {
    /// Pinion speed, rpm.
    #[pyo3(get)]
    speed_rpm: f64,
    /// `z_p n / 60`, Hz.
    #[pyo3(get)]
    mesh_frequency_hz: f64,
    /// The starts `(δ(0), dδ/dt(0))`, m and m/s, float64 `(S, 2)`, `δ(0)` the outer
    /// index of the grid.
    #[pyo3(get)]
    starts: Py<PyArray2<f64>>,
    /// Index into `orbits` of the orbit each start settles on, int64 `(S,)`; −1 where it
    /// settled on none.
    #[pyo3(get)]
    attractor: Py<PyArray1<i64>>,
    /// Mesh cycles each start was followed until its orbit was accepted, int64 `(S,)`;
    /// −1 where it settled on none.
    #[pyo3(get)]
    cycles: Py<PyArray1<i64>>,
    /// Where each start went: `"settled"`, `"unsettled"` (no stable orbit of period up
    /// to `max_period` within `max_cycles`) or `"failed"` (the integration stopped).
    #[pyo3(get)]
    outcome: Vec<&'static str>,
    /// Starts that reached no stable orbit of period up to `max_period` within
    /// `max_cycles`.
    #[pyo3(get)]
    unsettled: usize,
    /// Starts whose integration stopped.
    #[pyo3(get)]
    failed: usize,
    /// The attractors, by period, then by the share of the period on the drive flank
    /// (most first).
    #[pyo3(get)]
    orbits: Vec<Py<PyAttractor>>,
}

#[pymethods]
impl PyAttractors {
    fn __len__(&self) -> usize {
        self.orbits.len()
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "Attractors(speed_rpm={}, orbits={}, starts={}, unsettled={})",
            self.speed_rpm,
            self.orbits.len(),
            self.starts.bind(py).len().unwrap_or(0),
            self.unsettled
        )
    }
}

/// A count argument as `usize`, refused below `lo`.
fn count(name: &str, v: i64, lo: usize) -> PyResult<usize> {
    usize::try_from(v)
        .ok()
        .filter(|&n| n >= lo)
        .ok_or_else(|| argument(name, format!("must be at least {lo}, got {v}")))
}

/// The census's arguments as Python gives them.
pub struct CensusArgs {
    pub speed_rpm: f64,
    pub grid: i64,
    pub delta: Option<(f64, f64)>,
    pub velocity: Option<(f64, f64)>,
    pub max_period: i64,
    pub max_cycles: i64,
    pub harmonics: i64,
    pub progress: Option<Py<PyAny>>,
}

/// How often the waiting thread looks for Ctrl-C and calls `progress`.
const POLL: std::time::Duration = std::time::Duration::from_millis(50);

/// Runs the census with the GIL released, on a thread of its own (its starts on
/// rayon's): the calling thread, Python's main thread when called from there, waits
/// and every 50 ms takes the GIL back to let Ctrl-C (and a `progress` callable that
/// raises) stop it. Signals reach only the main thread, and rayon's workers never run
/// there, so the census cannot check them itself.
pub fn attractors(py: Python<'_>, case: &Case, args: CensusArgs) -> PyResult<PyAttractors> {
    use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
    use std::sync::mpsc::RecvTimeoutError;
    let CensusArgs {
        speed_rpm,
        grid,
        delta,
        velocity,
        max_period,
        max_cycles,
        harmonics,
        progress,
    } = args;
    let opts = AttractorOptions {
        points: count("grid", grid, 2)?,
        delta: delta.map(|(a, b)| [a, b]),
        velocity: velocity.map(|(a, b)| [a, b]),
        harmonics: count("harmonics", harmonics, 1)?,
        census: CensusOptions {
            max_period: count("max_period", max_period, 1)?,
            max_cycles: count("max_cycles", max_cycles, 1)?,
        },
    };
    let total = (opts.points * opts.points) as f64;
    let done = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    let mut raised: Option<PyErr> = None;
    let census = py.detach(|| {
        std::thread::scope(|scope| {
            let (tx, rx) = std::sync::mpsc::channel();
            let (done, stop) = (&done, &stop);
            scope.spawn(move || {
                let r = case.attractors_with(speed_rpm, &opts, &|| {
                    done.fetch_add(1, Ordering::Relaxed);
                    !stop.load(Ordering::Relaxed)
                });
                // the receiver waits for this; it is gone only if the waiter returned
                let _ = tx.send(r);
            });
            loop {
                match rx.recv_timeout(POLL) {
                    Ok(r) => return Some(r),
                    Err(RecvTimeoutError::Disconnected) => return None,
                    Err(RecvTimeoutError::Timeout) => {}
                }
                if raised.is_some() {
                    continue;
                }
                let fraction = done.load(Ordering::Relaxed) as f64 / total;
                let r = Python::attach(|py| {
                    py.check_signals().and_then(|()| match &progress {
                        Some(p) => p.call1(py, (fraction,)).map(drop),
                        None => Ok(()),
                    })
                });
                if let Err(e) = r {
                    stop.store(true, Ordering::Relaxed);
                    raised = Some(e);
                }
            }
        })
    });
    if let Some(e) = raised {
        return Err(e);
    }
    let runtime = pyo3::exceptions::PyRuntimeError::new_err;
    let census = census
        .ok_or_else(|| runtime("the census's thread ended without an answer"))?
        .py()?
        .ok_or_else(|| runtime("the census stopped, though nothing asked it to"))?;
    let mesh = mesh_hz(case.input().pair.pinion_teeth, speed_rpm);
    PyAttractors::new(py, &census, mesh)
}

impl PyAttractors {
    fn new(py: Python<'_>, c: &Census, mesh: f64) -> PyResult<PyAttractors> {
        let n = c.starts.len();
        let to_i64 = |v: usize| i64::try_from(v).map_err(|e| argument("grid", e));
        let mut attractor = Vec::with_capacity(n);
        let mut cycles = Vec::with_capacity(n);
        for o in &c.outcomes {
            let (a, k) = match o {
                Outcome::Settled { attractor, cycles } => (to_i64(*attractor)?, to_i64(*cycles)?),
                Outcome::Unsettled | Outcome::Failed(_) => (-1, -1),
            };
            attractor.push(a);
            cycles.push(k);
        }
        let pairs = |v: Vec<[f64; 2]>| -> PyResult<Py<PyArray2<f64>>> {
            let rows = v.len();
            Ok(numpy::IntoPyArray::into_pyarray(
                Array2::from_shape_vec((rows, 2), v.into_iter().flatten().collect())
                    .map_err(|e| argument("grid", e))?,
                py,
            )
            .unbind())
        };
        let orbits = c
            .attractors
            .iter()
            .map(|a| {
                let o = &a.orbit;
                let state = a
                    .section
                    .iter()
                    .map(|x| [x[0], x[1] / c.mesh_period])
                    .collect();
                Py::new(
                    py,
                    PyAttractor {
                        period: o.subharmonic,
                        fundamental_hz: mesh / o.subharmonic as f64,
                        starts: a.starts,
                        share: a.starts as f64 / n as f64,
                        stable: o.stability.stable,
                        max_floquet_multiplier: o.stability.max_multiplier,
                        state: pairs(state)?,
                        dte: PySeries::new(py, o.dte.clone())?,
                        contact: PyContact::new(py, &o.contact(c.law))?,
                        orbit: o.clone(),
                    },
                )
            })
            .collect::<PyResult<Vec<_>>>()?;
        Ok(PyAttractors {
            speed_rpm: c.speed_rpm,
            mesh_frequency_hz: mesh,
            starts: pairs(c.starts.clone())?,
            attractor: PyArray1::from_vec(py, attractor).unbind(),
            cycles: PyArray1::from_vec(py, cycles).unbind(),
            outcome: c.outcomes.iter().map(Outcome::name).collect(),
            unsettled: c.unsettled(),
            failed: c.failed(),
            orbits,
        })
    }
}
