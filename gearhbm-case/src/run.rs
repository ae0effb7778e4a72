//! Solving a case: one speed, or a sweep over many (in parallel, in order, streamed),
//! with every derived output (docs/model.md §8).

use gearhbm_core::contact::ContactModel;
use gearhbm_core::error::Error;
use gearhbm_core::hbm::{Method, Order};
use gearhbm_core::modes::{CriticalSpeed, Modes, critical_speeds, modes};
use gearhbm_core::response::{ModelKind, Responder, Response};
use gearhbm_core::solution::Solution;
use gearhbm_core::solver::Solver;
use gearhbm_core::sweep::SweepPlan;
use gearhbm_core::sweep::resonance::{Resonance, resonances};
use rayon::prelude::*;

use crate::case::Case;
use crate::chunks::{Stages, in_order};
use crate::engine::Engine;
use crate::error::{CaseError, Result};
use crate::responders::Responders;

/// What a sweep computes per speed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outputs {
    /// The DTE alone.
    Dte,
    /// The DTE, mesh loads, friction forces and (with bearings) bearing motion.
    All,
    /// The DTE, and the loads and bearing motion of the linear model only to the
    /// harmonics a table of `harmonics` DTE harmonics prints: loads and `x` to `2H`,
    /// friction and `y` to `3H` (`H = min(harmonics, N)`), equal to those of
    /// [`Outputs::All`] to round-off (about 1e-15 of the largest harmonic: the products may
    /// take FFTs of different lengths) and much cheaper at the high orders low speeds need
    /// ([`Responder::respond_to`]).
    Truncated {
        /// `H`.
        harmonics: usize,
    },
}

/// How [`Case::sweep`] solves its speeds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SweepRoute {
    /// The whole-sweep machinery where it applies (the linear model, SDOF, methods
    /// galerkin and collocation: [`gearhbm_core::sweep`], one eigendecomposition per
    /// harmonic order where that is cheaper than the solves it replaces, checked against
    /// direct solves and falling back to them), else as [`SweepRoute::Direct`]. The
    /// results equal the direct route's to round-off (docs/performance.md "Sweeps").
    #[default]
    Fastest,
    /// Every speed solved as [`Case::solve`] solves it.
    Direct,
}

/// Options of [`Case::sweep`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SweepOptions {
    /// Add the Floquet multipliers of every speed (by shooting the monodromy).
    pub stability: bool,
    /// What to compute per speed.
    pub outputs: Outputs,
    /// SDOF (harmonic balance or shooting per the solver options) or the 6DOF model
    /// (shooting; needs bearings and method `time` with an explicit order).
    pub model: ModelKind,
    /// How the speeds are solved.
    pub route: SweepRoute,
}

impl Default for SweepOptions {
    fn default() -> Self {
        SweepOptions {
            stability: false,
            outputs: Outputs::All,
            model: ModelKind::Sdof,
            route: SweepRoute::Fastest,
        }
    }
}

impl Case {
    pub(crate) fn model_error(&self, source: Error) -> CaseError {
        CaseError::Model {
            origin: self.origin().to_string(),
            source,
        }
    }

    /// A solver of the linear model for the case's options (prepared once, then solve
    /// per speed); refused for a case with `[contact] model = "backlash"`, whose solves go
    /// through [`Case::solve`] and [`Case::sweep`].
    pub fn solver(&self) -> Result<Solver<'_>> {
        if let ContactModel::Backlash(_) = self.contact() {
            return Err(self.model_error(Error::invalid(
                "contact.model",
                "this is computed for the linear model only (the harmonic matrix K_h of kh, the 6DOF model, torque-sweep); with model = \"backlash\" use solve or sweep (SDOF), continue or attractors, or set model = \"linear\"",
            )));
        }
        Solver::new(self.model(), *self.options()).map_err(|e| self.model_error(e))
    }

    /// The solver of the case's contact law and options.
    pub(crate) fn engine(&self) -> Result<Engine<'_>> {
        Engine::new(self.model(), self.options(), self.contact()).map_err(|e| self.model_error(e))
    }

    /// The speed to solve at: `given`, else `[load] speed_rpm`, checked.
    pub fn speed(&self, given: Option<f64>) -> Result<f64> {
        let rpm = given.or(self.speed_rpm()).ok_or_else(|| {
            self.model_error(Error::invalid(
                "load.speed_rpm",
                "no speed given: set [load] speed_rpm in the case file or pass one (--speed-rpm on the command line)",
            ))
        })?;
        let key = if given.is_some() {
            "speed_rpm"
        } else {
            "load.speed_rpm"
        };
        self.model()
            .check_speed(key, rpm)
            .map_err(|e| self.model_error(e))?;
        Ok(rpm)
    }

    /// The periodic response at pinion speed `rpm` with its stability, contact metrics,
    /// mesh loads, friction forces and (with bearings) bearing motion; for
    /// `[contact] model = "backlash"` the solution Newton reaches from the linear one
    /// (method galerkin) or the shooting reference's orbit (method time).
    pub fn solve(&self, rpm: f64) -> Result<Response> {
        let engine = self.engine()?;
        let err = |source| CaseError::Solve { rpm, source };
        let (sol, contact) = engine.solve(rpm, true, true).map_err(err)?;
        let r = Responder::new(self.model(), self.bearings(), self.contact(), sol.order)
            .map_err(|e| self.model_error(e))?;
        let r = r.respond(sol, contact).map_err(err)?;
        r.check_finite().map_err(err)?;
        Ok(r)
    }

    /// The 6DOF model's periodic response at `rpm` (shooting; needs `[bearings]`,
    /// method `time` and an explicit order).
    pub fn solve_sixdof(&self, rpm: f64) -> Result<Response> {
        let mut v = Vec::new();
        self.sweep_each(
            &[rpm],
            &SweepOptions {
                stability: true,
                outputs: Outputs::All,
                model: ModelKind::SixDof,
                route: SweepRoute::Direct,
            },
            |r| {
                v.push(r);
                Ok(())
            },
        )?;
        v.pop()
            .ok_or_else(|| CaseError::Sink("no response".to_string()))
    }

    /// Responses at every speed, in order. For long sweeps prefer
    /// [`Case::sweep_each`], which holds only a few chunks of them at a time.
    pub fn sweep(&self, speeds: &[f64], options: &SweepOptions) -> Result<Vec<Response>> {
        let mut v = Vec::with_capacity(speeds.len());
        self.sweep_each(speeds, options, |r| {
            v.push(r);
            Ok(())
        })?;
        Ok(v)
    }

    /// Solves every speed (in parallel, chunk by chunk, by [`SweepOptions::route`]) and
    /// hands each response to `sink` in the order of `speeds`. The first error in that
    /// order stops the sweep; `sink`'s own error is returned as [`CaseError::Sink`]. The
    /// result does not depend on the number of threads (bit for bit). It holds the
    /// responses of one chunk of 256 speeds at a time, and of up to ten more while the
    /// plan's deferred decomposition is built (docs/performance.md, "Sweeps").
    pub fn sweep_each(
        &self,
        speeds: &[f64],
        options: &SweepOptions,
        sink: impl FnMut(Response) -> std::result::Result<(), String>,
    ) -> Result<()> {
        self.sweep_map_each(speeds, options, Ok, sink)
    }

    /// [`Case::sweep_each`] with `map` applied to each response on the worker threads
    /// (say, formatting its output row), so that `sink` receives the mapped values in the
    /// order of `speeds` and only has the serial part left (writing them). An error of
    /// `map` stops the sweep as one of `sink` does ([`CaseError::Sink`]).
    pub fn sweep_map_each<T: Send>(
        &self,
        speeds: &[f64],
        options: &SweepOptions,
        map: impl Fn(Response) -> std::result::Result<T, String> + Sync,
        mut sink: impl FnMut(T) -> std::result::Result<(), String>,
    ) -> Result<()> {
        for &rpm in speeds {
            self.model()
                .check_speed("speed_rpm", rpm)
                .map_err(|source| CaseError::Solve { rpm, source })?;
        }
        let bearings = match options.model {
            ModelKind::Sdof => self.bearings(),
            ModelKind::SixDof => Some(self.bearings().ok_or_else(|| {
                self.model_error(Error::invalid(
                    "bearings",
                    "the 6DOF model needs [bearings] (stiffness_x, stiffness_y) and pair.mass_pinion, pair.mass_gear",
                ))
            })?),
        };
        if options.model == ModelKind::SixDof {
            self.solver()?;
        }
        let engine = self.engine()?;
        let plan = self.plan(&engine, speeds, options)?;
        let loads = options.outputs != Outputs::Dte || options.model == ModelKind::SixDof;
        let truncated = match options.outputs {
            Outputs::Truncated { harmonics } => harmonics,
            Outputs::All | Outputs::Dte => usize::MAX,
        };
        let solve = |rpm: f64, wait: bool| -> Result<Option<Solved>> {
            match &plan {
                Some(p) => planned(p, &engine, rpm, options.stability, wait),
                None => solve_one(&engine, bearings, rpm, options).map(Some),
            }
        };
        let respond = |solved: Vec<Solved>, responder: &Responder<'_>| -> Result<Vec<T>> {
            let each = solved
                .into_par_iter()
                .map(|s| {
                    let rpm = s.speed_rpm();
                    let err = |source| CaseError::Solve { rpm, source };
                    let r = match s {
                        Solved::Sdof(sol, contact) if loads => {
                            responder.respond_to(sol, contact, truncated)
                        }
                        Solved::Sdof(sol, contact) => responder.dte_only(sol, contact),
                        Solved::SixDof(x) => responder.respond_sixdof(*x),
                    }
                    .map_err(err)?;
                    r.check_finite().map_err(err)?;
                    map(r).map_err(CaseError::Sink)
                })
                .collect::<Vec<_>>();
            in_order(each)
        };
        let stages = Stages {
            case: self,
            plan: plan.as_ref(),
            solve: &solve,
            respond: &respond,
        };
        // the 6DOF responses are always whole
        let prepared = match options.model {
            ModelKind::Sdof => truncated,
            ModelKind::SixDof => usize::MAX,
        };
        let mut responders = Responders::new(self, bearings, loads, max_order(&engine), prepared);
        stages.run(speeds, &mut responders, |r| {
            sink(r).map_err(CaseError::Sink)
        })?;
        Ok(())
    }

    /// The whole-sweep plan over `speeds` where [`SweepRoute::Fastest`] applies: the
    /// linear SDOF model by galerkin or collocation.
    fn plan<'s>(
        &'s self,
        engine: &Engine<'s>,
        speeds: &[f64],
        options: &SweepOptions,
    ) -> Result<Option<SweepPlan<'s>>> {
        let Engine::Linear(solver) = engine else {
            return Ok(None);
        };
        let o = solver.options();
        if options.route == SweepRoute::Direct
            || options.model != ModelKind::Sdof
            || !matches!(o.method, Method::Galerkin | Method::Collocation)
        {
            return Ok(None);
        }
        let whole = gearhbm_core::sweep::SweepOptions {
            // every harmonic of the solution: the loads, bearings and contact metrics
            // are derived from it as for a direct solve
            harmonics: usize::MAX,
            loads: false,
            parallel: true,
            route: gearhbm_core::sweep::Route::Cheapest,
        };
        SweepPlan::new(self.model(), o, speeds, &whole)
            .map(Some)
            .map_err(|e| self.model_error(e))
    }

    /// Natural frequencies of the line-of-action subsystem (docs/model.md §8).
    pub fn modes(&self) -> Result<Modes> {
        modes(self.model(), self.bearings()).map_err(|e| self.model_error(e))
    }

    /// The resonances of the SDOF model between `from_rpm` and `to_rpm` from the poles of
    /// the harmonic pencil at the case's subharmonic index `ν` (`ν = 2` adds the
    /// half-order ones): [`gearhbm_core::sweep::resonance::resonances`]. The contact law
    /// does not enter (the poles are those of the linear model, in full contact).
    pub fn resonances(&self, from_rpm: f64, to_rpm: f64) -> Result<Vec<Resonance>> {
        resonances(self.model(), from_rpm, to_rpm, self.options().subharmonic)
            .map_err(|e| self.model_error(e))
    }

    /// Critical speeds of mesh orders `1..=orders` with bands of `±margin` (relative).
    pub fn critical_speeds(&self, orders: usize, margin: f64) -> Result<Vec<CriticalSpeed>> {
        let m = self.modes()?;
        critical_speeds(&m, self.input().pair.pinion_teeth, orders, margin)
            .map_err(|e| self.model_error(e))
    }
}

/// One speed's solution before the derived outputs.
// the SDOF variant is nearly every speed of a sweep: boxing it would allocate once per
// speed to shrink the rare 6DOF one's slot
#[allow(clippy::large_enum_variant)]
pub(crate) enum Solved {
    Sdof(Solution, Option<gearhbm_core::contact::ContactSummary>),
    SixDof(Box<gearhbm_core::sixdof::SixDofResponse>),
}

impl Solved {
    pub(crate) fn order(&self) -> usize {
        match self {
            Solved::Sdof(s, _) => s.order,
            Solved::SixDof(x) => x.order,
        }
    }

    fn speed_rpm(&self) -> f64 {
        match self {
            Solved::Sdof(s, _) => s.speed_rpm,
            Solved::SixDof(x) => x.speed_rpm,
        }
    }
}

fn solve_one(
    engine: &Engine<'_>,
    bearings: Option<&gearhbm_core::bearings::Bearings>,
    rpm: f64,
    options: &SweepOptions,
) -> Result<Solved> {
    let err = |source| CaseError::Solve { rpm, source };
    match (options.model, bearings) {
        (ModelKind::SixDof, Some(b)) => Ok(Solved::SixDof(Box::new(
            engine
                .linear()
                .map_err(err)?
                .solve_sixdof(b, rpm)
                .map_err(err)?,
        ))),
        _ => {
            let loads = options.outputs != Outputs::Dte;
            let (sol, contact) = engine.solve(rpm, options.stability, loads).map_err(err)?;
            Ok(Solved::Sdof(sol, contact))
        }
    }
}

/// One speed of a plan, with the Floquet multipliers when asked (as
/// [`Solver::solve_with_stability`] adds them); `None` when `wait` is false and the speed
/// needs the plan's deferred decomposition before it is built.
fn planned(
    plan: &SweepPlan<'_>,
    engine: &Engine<'_>,
    rpm: f64,
    stability: bool,
    wait: bool,
) -> Result<Option<Solved>> {
    let err = |source| CaseError::Solve { rpm, source };
    let point = if wait {
        Some(plan.point(rpm).map_err(err)?)
    } else {
        plan.try_point(rpm).map_err(err)?
    };
    let Some(point) = point else {
        return Ok(None);
    };
    let mut sol = point.solution;
    if stability && sol.stability.is_none() {
        sol.stability = Some(engine.linear().map_err(err)?.stability(rpm).map_err(err)?);
    }
    sol.check_finite().map_err(err)?;
    Ok(Some(Solved::Sdof(sol, None)))
}

/// The largest order the engine can return.
fn max_order(engine: &Engine<'_>) -> usize {
    let order = match engine {
        Engine::Linear(s) => s.options().order,
        Engine::Backlash(s) => s.order(),
        Engine::BacklashTime { order, .. } => Order::Given(*order),
    };
    match order {
        Order::Given(n) => n,
        Order::Auto { max_order, .. } => max_order,
    }
}
