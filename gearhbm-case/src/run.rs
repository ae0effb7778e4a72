//! Solving a case: one speed, or a sweep over many (in parallel, in order, streamed),
//! with every derived output (docs/model.md §8).

use gearhbm_core::error::Error;
use gearhbm_core::hbm::Order;
use gearhbm_core::modes::{CriticalSpeed, Modes, critical_speeds, modes};
use gearhbm_core::response::{ModelKind, Responder, Response};
use gearhbm_core::solution::Solution;
use gearhbm_core::solver::Solver;
use rayon::prelude::*;

use crate::case::Case;
use crate::error::{CaseError, Result};

/// What a sweep computes per speed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outputs {
    /// The DTE alone.
    Dte,
    /// The DTE, mesh loads, friction forces and (with bearings) bearing motion.
    All,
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
}

impl Default for SweepOptions {
    fn default() -> Self {
        SweepOptions {
            stability: false,
            outputs: Outputs::All,
            model: ModelKind::Sdof,
        }
    }
}

/// Speeds solved together before their responses are handed on: enough for both cores,
/// few enough that a long sweep holds little in memory.
const CHUNK: usize = 256;

impl Case {
    pub(crate) fn model_error(&self, source: Error) -> CaseError {
        CaseError::Model {
            origin: self.origin().to_string(),
            source,
        }
    }

    /// A solver for the case's model and options (prepared once, then solve per speed).
    pub fn solver(&self) -> Result<Solver<'_>> {
        Solver::new(self.model(), *self.options()).map_err(|e| self.model_error(e))
    }

    /// The speed to solve at: `given`, else `[load] speed_rpm`, checked.
    pub fn speed(&self, given: Option<f64>) -> Result<f64> {
        let rpm = given.or(self.speed_rpm()).ok_or_else(|| {
            self.model_error(Error::invalid(
                "load.speed_rpm",
                "no speed given: set [load] speed_rpm in the case file or pass a speed",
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

    /// The periodic response at pinion speed `rpm` with its stability, mesh loads,
    /// friction forces and (with bearings) bearing motion.
    pub fn solve(&self, rpm: f64) -> Result<Response> {
        let solver = self.solver()?;
        let sol = solver
            .solve_with_stability(rpm)
            .map_err(|source| CaseError::Solve { rpm, source })?;
        let r = Responder::new(self.model(), self.bearings(), sol.order)
            .map_err(|e| self.model_error(e))?;
        let r = r.respond(sol);
        r.check_finite()
            .map_err(|source| CaseError::Solve { rpm, source })?;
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
    /// [`Case::sweep_each`], which holds only a chunk of them at a time.
    pub fn sweep(&self, speeds: &[f64], options: &SweepOptions) -> Result<Vec<Response>> {
        let mut v = Vec::with_capacity(speeds.len());
        self.sweep_each(speeds, options, |r| {
            v.push(r);
            Ok(())
        })?;
        Ok(v)
    }

    /// Solves every speed (in parallel, chunk by chunk) and hands each response to
    /// `sink` in the order of `speeds`. The first error stops the sweep; `sink`'s own
    /// error is returned as [`CaseError::Sink`].
    pub fn sweep_each(
        &self,
        speeds: &[f64],
        options: &SweepOptions,
        mut sink: impl FnMut(Response) -> std::result::Result<(), String>,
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
        let solver = self.solver()?;
        let mut responder: Option<Responder<'_>> = None;
        for chunk in speeds.chunks(CHUNK) {
            let solved: Vec<Solved> = chunk
                .par_iter()
                .map(|&rpm| solve_one(&solver, bearings, rpm, options))
                .collect::<Result<_>>()?;
            let order = solved.iter().map(Solved::order).max().unwrap_or(1);
            if options.outputs == Outputs::All
                && responder.as_ref().is_none_or(|r| r.max_order() < order)
            {
                // grow by powers of two so a sweep whose order rises rebuilds rarely
                let max = order.next_power_of_two().min(max_order(&solver).max(order));
                responder = Some(
                    Responder::new(self.model(), bearings, max).map_err(|e| self.model_error(e))?,
                );
            }
            for s in solved {
                let r = match (&responder, s) {
                    (Some(r), Solved::Sdof(sol)) if options.outputs == Outputs::All => {
                        r.respond(sol)
                    }
                    (_, Solved::Sdof(sol)) => Responder::dte_only(sol),
                    (Some(r), Solved::SixDof(x)) => r.respond_sixdof(*x),
                    (None, Solved::SixDof(x)) => Responder::dte_only(x.solution()),
                };
                let rpm = r.solution.speed_rpm;
                r.check_finite()
                    .map_err(|source| CaseError::Solve { rpm, source })?;
                sink(r).map_err(CaseError::Sink)?;
            }
        }
        Ok(())
    }

    /// Natural frequencies of the line-of-action subsystem (docs/model.md §8).
    pub fn modes(&self) -> Result<Modes> {
        modes(self.model(), self.bearings()).map_err(|e| self.model_error(e))
    }

    /// Critical speeds of mesh orders `1..=orders` with bands of `±margin` (relative).
    pub fn critical_speeds(&self, orders: usize, margin: f64) -> Result<Vec<CriticalSpeed>> {
        let m = self.modes()?;
        critical_speeds(&m, self.input().pair.pinion_teeth, orders, margin)
            .map_err(|e| self.model_error(e))
    }
}

/// One speed's solution before the derived outputs.
enum Solved {
    Sdof(Solution),
    SixDof(Box<gearhbm_core::sixdof::SixDofResponse>),
}

impl Solved {
    fn order(&self) -> usize {
        match self {
            Solved::Sdof(s) => s.order,
            Solved::SixDof(x) => x.order,
        }
    }
}

fn solve_one(
    solver: &Solver<'_>,
    bearings: Option<&gearhbm_core::bearings::Bearings>,
    rpm: f64,
    options: &SweepOptions,
) -> Result<Solved> {
    let err = |source| CaseError::Solve { rpm, source };
    match (options.model, bearings) {
        (ModelKind::SixDof, Some(b)) => Ok(Solved::SixDof(Box::new(
            solver.solve_sixdof(b, rpm).map_err(err)?,
        ))),
        _ if options.stability => Ok(Solved::Sdof(solver.solve_with_stability(rpm).map_err(err)?)),
        _ => Ok(Solved::Sdof(solver.solve(rpm).map_err(err)?)),
    }
}

/// The largest order the solver can return.
fn max_order(solver: &Solver<'_>) -> usize {
    match solver.options().order {
        Order::Given(n) => n,
        Order::Auto { max_order, .. } => max_order,
    }
}
