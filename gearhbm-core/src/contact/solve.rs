//! The backlash model at one speed (docs/model.md §11): Newton from the linear solution,
//! a homotopy from the linear model when Newton fails, the automatic order, the contact
//! metrics and the Floquet stability — what `solve` and `sweep` report for
//! `model = "backlash"`.

use alloc::format;
use alloc::string::ToString;
use nalgebra::DVector;

use super::harmonic_balance::{BacklashHbm, NewtonSolution, resize, to_series};
use super::shooting::{BacklashReference, MAX_SETTLE_CYCLES, OrbitGuess};
use super::stability::{VariationalCoefficients, orbit_shooting_options, orbit_stability};
use super::{Backlash, ContactModel, ContactSummary};
use crate::continuation::{
    ContinuationOptions, ContinuationProblem, Linearization, StopReason, continue_branch,
};
use crate::error::{Error, Result};
use crate::hbm::auto::{change_estimate, natural_harmonic, orders};
use crate::hbm::{Method, Order, SolverOptions, Variant};
use crate::model::{GearModel, check_speed};
use crate::series::Series;
use crate::solution::{Solution, Stability};
use crate::time::ShootingOptions;
use crate::time::switched::OrbitOptions;

/// How the solution was reached from the linear one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Start {
    /// Newton's method from the linear solution converged.
    Newton,
    /// Newton failed; the homotopy `θ: 0 → 1` from the linear model to the backlash
    /// model (pseudo-arclength, through its folds) reached `θ = 1`.
    Homotopy,
    /// Newton from a given start ([`BacklashSolver::solve_from`], e.g. the solution at
    /// the previous speed of a run) converged.
    Given,
    /// Newton and the homotopy failed; Newton converged from the stable orbit that the
    /// motion from the linear model's periodic state settles on (integrated in time with
    /// the contact switches as events, [`BacklashReference::settle`]).
    Transient,
}

/// One speed of the backlash model.
#[derive(Clone, Debug, PartialEq)]
pub struct BacklashSolution {
    /// The periodic response (method galerkin, variant exact; `error_estimate` and
    /// `converged` from the automatic order; `stability` when asked for).
    pub solution: Solution,
    /// Contact metrics of `solution.dte`.
    pub contact: ContactSummary,
    /// Newton iterations at the last order.
    pub iterations: usize,
    /// How the lowest order was reached (from the linear solution, or from a given
    /// start).
    pub start: Start,
}

/// The nonlinear harmonic balance of the backlash model for one gear model and options.
pub struct BacklashSolver<'a> {
    hbm: BacklashHbm<'a>,
    order: Order,
    coef: VariationalCoefficients,
    /// Integrator settings of the stability along the orbit.
    pub shooting: ShootingOptions,
}

impl<'a> BacklashSolver<'a> {
    /// Checks the options (method galerkin, coefficients exact; any order or `auto`, any
    /// `ν`) and prepares the operator at the (maximum) order.
    pub fn new(model: &'a GearModel, law: Backlash, options: &SolverOptions) -> Result<Self> {
        options.validate()?;
        if options.method != Method::Galerkin {
            return Err(Error::invalid(
                "solver.method",
                format!(
                    "the backlash model is solved by nonlinear harmonic balance (\"galerkin\") or by the time reference; \"{}\" is linear only",
                    options.method.name()
                ),
            ));
        }
        if options.variant != Variant::Exact {
            return Err(Error::invalid(
                "solver.coefficients",
                "the backlash model needs coefficients = \"exact\" (the contact force is integrated exactly between the switching instants)",
            ));
        }
        let max = match options.order {
            Order::Given(n) => n,
            Order::Auto { max_order, .. } => max_order,
        };
        Ok(BacklashSolver {
            hbm: BacklashHbm::new(model, law, max, options.subharmonic)?,
            order: options.order,
            coef: VariationalCoefficients::new(model, &law),
            shooting: orbit_shooting_options(),
        })
    }

    /// The prepared harmonic balance (for [`super::branch::continue_speed`]).
    pub fn hbm(&self) -> &BacklashHbm<'a> {
        &self.hbm
    }

    /// The order: given, or automatic up to a maximum.
    pub fn order(&self) -> Order {
        self.order
    }

    /// The periodic response at pinion speed `rpm`, without stability.
    pub fn solve(&self, rpm: f64) -> Result<BacklashSolution> {
        self.solve_start(rpm, None)
    }

    /// The periodic response at `rpm` that Newton reaches from `start` (harmonics of the
    /// period `ν t_c`, m, padded with zeros or truncated to the order) instead of from
    /// the linear solution: where several periodic solutions coexist, the one nearest
    /// `start` — what a slow run in speed follows from the solution at the previous
    /// speed. With the automatic order the lowest order starts from `start`, each higher
    /// one from the order below. No homotopy: an [`Error::Convergence`] (or
    /// [`Error::Singular`]) when Newton fails from `start`.
    pub fn solve_from(&self, rpm: f64, start: &Series) -> Result<BacklashSolution> {
        self.solve_start(rpm, Some(start))
    }

    /// [`BacklashSolver::solve_from`] with the Floquet multipliers along the orbit.
    pub fn solve_from_with_stability(&self, rpm: f64, start: &Series) -> Result<BacklashSolution> {
        let mut s = self.solve_from(rpm, start)?;
        s.solution.stability = Some(self.stability(&s.solution)?);
        Ok(s)
    }

    fn solve_start(&self, rpm: f64, given: Option<&Series>) -> Result<BacklashSolution> {
        check_speed("speed_rpm", rpm)?;
        let model = self.hbm.model();
        let t_c = model.mesh_period_rpm(rpm);
        let nu = self.hbm.subharmonic();
        let (delta, n, iterations, start, estimate) = match self.order {
            Order::Given(n) => {
                let (s, start) = self.reach(n, rpm, t_c, given)?;
                (s.delta, n, s.iterations, start, None)
            }
            Order::Auto {
                tolerance,
                max_order,
            } => {
                // from the natural-frequency harmonic as the linear rule, but not below
                // N = 8: separation adds harmonics the linear solution does not have
                let h = natural_harmonic(model.mean_mesh_stiffness(), model.m_e, t_c) * nu as f64;
                let list = orders(h.max(16.0 * nu as f64), nu, max_order);
                let mut prev: Option<(DVector<f64>, usize)> = None;
                let mut result = None;
                let mut start = Start::Newton;
                for &n in &list {
                    let s = match &prev {
                        None => {
                            let (s, st) = self.reach(n, rpm, t_c, given)?;
                            start = st;
                            s
                        }
                        Some((d, _)) => self.hbm.solve_from(n, t_c, &resize(d, n))?,
                    };
                    if let Some((d, _)) = &prev {
                        let est = change_estimate(&to_series(d), &to_series(&s.delta), nu);
                        let done = est < tolerance;
                        result = Some((s.delta.clone(), n, s.iterations, est, done));
                        if done {
                            break;
                        }
                    }
                    prev = Some((s.delta, n));
                }
                let (d, n, it, est, done) = result.ok_or_else(|| {
                    Error::invalid("solver.max_order", "the automatic order needs two orders")
                })?;
                (d, n, it, start, Some((est, done)))
            }
        };
        let dte = to_series(&delta);
        let contact =
            ContactSummary::of(model, &ContactModel::Backlash(*self.hbm.law()), &dte, nu)?;
        Ok(BacklashSolution {
            solution: Solution {
                speed_rpm: rpm,
                mesh_period: t_c,
                method: Method::Galerkin,
                variant: Some(Variant::Exact),
                order: n,
                subharmonic: nu,
                dte,
                error_estimate: estimate.map(|e| e.0),
                converged: estimate.map(|e| e.1),
                stability: None,
                orbit: None,
            },
            contact,
            iterations,
            start,
        })
    }

    /// [`BacklashSolver::solve`] with the Floquet multipliers along the orbit.
    pub fn solve_with_stability(&self, rpm: f64) -> Result<BacklashSolution> {
        let mut s = self.solve(rpm)?;
        s.solution.stability = Some(self.stability(&s.solution)?);
        Ok(s)
    }

    /// Floquet multipliers of a solution of this solver (along its orbit, with saltation
    /// at the switching instants; see [`super::stability`]).
    pub fn stability(&self, solution: &Solution) -> Result<Stability> {
        orbit_stability(
            self.hbm.model(),
            self.hbm.law(),
            &self.coef,
            &solution.dte,
            solution.subharmonic,
            solution.mesh_period,
            &self.shooting,
        )
    }

    /// Newton from `given` at order `n`; without it, Newton from the linear solution,
    /// else the homotopy, else Newton from the orbit a transient settles on.
    fn reach(
        &self,
        n: usize,
        rpm: f64,
        t_c: f64,
        given: Option<&Series>,
    ) -> Result<(NewtonSolution, Start)> {
        if let Some(g) = given {
            let guess = resize(&DVector::from_vec(g.to_vec()), n);
            return Ok((self.hbm.solve_from(n, t_c, &guess)?, Start::Given));
        }
        match self.hbm.solve(n, t_c) {
            Ok(s) => Ok((s, Start::Newton)),
            Err(Error::Convergence { .. }) | Err(Error::Singular { .. }) => {
                match homotopy(&self.hbm, n, t_c) {
                    Ok(s) => Ok((s, Start::Homotopy)),
                    // the homotopy path can end at a kink of the piecewise-smooth
                    // residual (a switch appearing); the motion itself gets past it
                    Err(h @ (Error::Convergence { .. } | Error::Singular { .. })) => {
                        match self.newton_after_transient(n, rpm, t_c) {
                            Ok(s) => Ok((s, Start::Transient)),
                            Err(e @ Error::Invalid { .. }) => Err(e),
                            Err(e) => {
                                // the homotopy's error already names this solver
                                let first = match &h {
                                    Error::Convergence { reason, .. } => reason.clone(),
                                    other => other.to_string(),
                                };
                                Err(Error::convergence(
                                    "nonlinear harmonic balance",
                                    format!("{first}; and from the transient: {e}"),
                                ))
                            }
                        }
                    }
                    Err(e) => Err(e),
                }
            }
            Err(e) => Err(e),
        }
    }

    /// Newton at order `n` from the stable orbit the motion from the linear model's
    /// periodic state settles on (at most [`MAX_SETTLE_CYCLES`] mesh cycles, the orbit
    /// integrator's settings of the stability check, `n` harmonics).
    pub(crate) fn newton_after_transient(
        &self,
        n: usize,
        rpm: f64,
        t_c: f64,
    ) -> Result<NewtonSolution> {
        let shooting = ShootingOptions {
            harmonics: n,
            ..self.shooting.clone()
        };
        let reference = BacklashReference::new(
            self.hbm.model(),
            *self.hbm.law(),
            shooting,
            OrbitOptions::default(),
        )?;
        let nu = self.hbm.subharmonic();
        let orbit = reference.settle(rpm, &OrbitGuess::Linear, nu, MAX_SETTLE_CYCLES)?;
        let guess = resize(&DVector::from_vec(orbit.dte.to_vec()), n);
        self.hbm.solve_from(n, t_c, &guess)
    }
}

/// `R_θ` of [`BacklashHbm::linearize_homotopy`] at fixed `t_c`, scaled `u = Δ/δ_s`.
struct Homotopy<'h, 'a> {
    hbm: &'h BacklashHbm<'a>,
    order: usize,
    t_c: f64,
    delta_scale: f64,
    force_scale: f64,
}

impl ContinuationProblem for Homotopy<'_, '_> {
    fn dim(&self) -> usize {
        2 * self.order + 1
    }

    fn residual(&mut self, u: &DVector<f64>, theta: f64) -> Result<DVector<f64>> {
        Ok(self.linearize(u, theta)?.residual)
    }

    fn linearize(&mut self, u: &DVector<f64>, theta: f64) -> Result<Linearization> {
        let (lin, dtheta) =
            self.hbm
                .linearize_homotopy(self.order, self.t_c, &(u * self.delta_scale), theta)?;
        let fs = 1.0 / self.force_scale;
        Ok(Linearization {
            residual: lin.residual * fs,
            du: lin.jacobian * (self.delta_scale * fs),
            dlambda: dtheta * fs,
        })
    }
}

/// The solution of the backlash model at order `n`, `t_c` reached by continuing
/// `R_θ = 0` from the linear solution (`θ = 0`) to `θ = 1`, then polished by Newton.
pub fn homotopy(hbm: &BacklashHbm<'_>, n: usize, t_c: f64) -> Result<NewtonSolution> {
    let lin = hbm.linear_solution(n, t_c)?;
    let s = to_series(&lin);
    let delta_scale = s
        .mean
        .abs()
        .max(s.amplitude(hbm.subharmonic()))
        .max(f64::MIN_POSITIVE);
    let mut problem = Homotopy {
        hbm,
        order: n,
        t_c,
        delta_scale,
        force_scale: hbm.model().f_e,
    };
    let opts = ContinuationOptions {
        lambda_min: -1.0,
        lambda_max: 1.0,
        step: 0.05,
        max_step: 0.2,
        min_step: 1e-8,
        max_points: 400,
        locate_folds: false,
        ..Default::default()
    };
    let branch = continue_branch(&mut problem, &(lin / delta_scale), 0.0, &opts, &mut |_| {
        true
    })?;
    let end = branch.points.last();
    match (&branch.stop, end) {
        (StopReason::Bound { lambda }, Some(p)) if *lambda == 1.0 && p.lambda == 1.0 => {
            hbm.solve_from(n, t_c, &(&p.u * delta_scale))
        }
        _ => Err(Error::convergence(
            "nonlinear harmonic balance",
            format!(
                "Newton from the linear solution failed and the homotopy from the linear model stopped at θ = {:.4} ({:?})",
                end.map_or(0.0, |p| p.lambda),
                branch.stop
            ),
        )),
    }
}
