//! Continuation in speed of the backlash model (docs/contact.md): the branch of periodic
//! solutions from the one at a start speed to an end speed, followed through its folds
//! by pseudo-arclength, every point with its stability, by harmonic balance (method
//! galerkin) or by shooting (method time, the reference branch).

use gearhbm_core::contact::ContactModel;
use gearhbm_core::contact::ContactSummary;
use gearhbm_core::contact::branch::{
    OrbitStability, SpeedBranch, SpeedBranchOptions, continue_speed_auto, continue_speed_lifted,
};
use gearhbm_core::contact::harmonic_balance::BacklashHbm;
use gearhbm_core::contact::shooting::{
    ContactOrbit, OrbitGuess, ShootingContinuationOptions, SpecialPointKind,
};
use gearhbm_core::error::Error;
use gearhbm_core::hbm::{Method, Order};
use gearhbm_core::series::Series;
use gearhbm_core::solution::Stability;

use crate::branch_end::{BranchEnd, DEFAULT_MAX_POINTS};
use crate::case::Case;
use crate::engine::{orbit_solution, reference, reference_orbit};
use crate::error::{CaseError, Result};

/// One point of a branch.
#[derive(Clone, Debug, PartialEq)]
pub struct BranchPoint {
    /// Pinion speed, rpm.
    pub speed_rpm: f64,
    /// Mesh period `t_c`, s.
    pub mesh_period: f64,
    /// The DTE `δ`, m, harmonics of `1/(ν t_c)`.
    pub dte: Series,
    /// Contact metrics of the point.
    pub contact: ContactSummary,
    /// Floquet stability of the periodic solution (absent where it could not be
    /// computed).
    pub stability: Option<Stability>,
    /// A located fold: a turning point in speed, where the response jumps on run-up or
    /// run-down. Not set at [`Branch::branch_point`], where the continuation also turns.
    pub fold: bool,
    /// Harmonic order `N` of this point. At the automatic order of the harmonic balance
    /// the order is raised point by point, so it may differ along the branch.
    pub order: usize,
    /// Harmonic balance at the automatic order: this point's error estimate, relative to
    /// `|δ₁|` and against twice its order, for the mesh orders 0..4 at the point's own
    /// speed and for the speed itself. `None` with an explicit order, where the
    /// estimate's correction failed, and at a fold or within ten fold-speed errors of one, where no solution at the same speed need
    /// exist to compare with (the fold speed's error is bounded there instead, within
    /// [`Branch::error_estimate`]).
    pub error_estimate: Option<f64>,
}

/// A branch of periodic solutions in speed.
#[derive(Clone, Debug, PartialEq)]
pub struct Branch {
    /// `Galerkin` (nonlinear harmonic balance) or `Time` (shooting).
    pub method: Method,
    /// Harmonic order: that of every point, or at the automatic order of the harmonic
    /// balance the highest of the points' orders ([`BranchPoint::order`]).
    pub order: usize,
    /// Subharmonic index `ν`: the orbits have a period of `ν` mesh cycles.
    pub subharmonic: usize,
    /// Points in arclength order (the speed need not increase).
    pub points: Vec<BranchPoint>,
    /// Speeds of the folds, rpm, in branch order.
    pub folds: Vec<f64>,
    /// Speeds where a Floquet multiplier passes through −1 (period doubling: an orbit of
    /// twice the period branches off), rpm.
    pub period_doublings: Vec<f64>,
    /// Where the branch met another one and the continuation stopped, rpm.
    pub branch_point: Option<f64>,
    /// Harmonic balance at the automatic order: the largest error estimate held to the
    /// tolerance (relative to `|δ₁|`, each point against twice its order): every
    /// point's change across the branch and its speed shift (at a fold, the fold
    /// speed's relative error), and outside 0.1 % in speed of a fold also its change at
    /// its own speed. Whether it met the tolerance is [`Branch::converged`].
    pub error_estimate: Option<f64>,
    /// See [`Branch::error_estimate`].
    pub converged: Option<bool>,
    /// Whether the branch reached the end speed (else it stopped at a bound of the
    /// speeds it may visit, at the point limit, or where the corrector failed).
    pub complete: bool,
    /// Why it ended.
    pub end: BranchEnd,
}

impl Case {
    /// The branch of periodic solutions of `[contact] model = "backlash"` from the one
    /// at `from_rpm` (reached from the linear solution) until the speed reaches
    /// `to_rpm`, through its folds. `progress` sees the fraction of the way from
    /// `from_rpm` to `to_rpm` of every accepted point (return `false` to stop). At most
    /// [`DEFAULT_MAX_POINTS`] points ([`Case::continue_branch_with`] takes another limit).
    pub fn continue_branch(
        &self,
        from_rpm: f64,
        to_rpm: f64,
        progress: &mut dyn FnMut(f64) -> bool,
    ) -> Result<Branch> {
        self.continue_branch_with(from_rpm, to_rpm, DEFAULT_MAX_POINTS, progress)
    }

    /// [`Case::continue_branch`] with at most `max_points` points (at least 2; a long
    /// branch, such as one of double-sided impacts whose amplitude keeps growing, may
    /// need more than the default). [`Branch::end`] says why it ended.
    pub fn continue_branch_with(
        &self,
        from_rpm: f64,
        to_rpm: f64,
        max_points: usize,
        progress: &mut dyn FnMut(f64) -> bool,
    ) -> Result<Branch> {
        self.continue_branch_inner(from_rpm, to_rpm, max_points, None, progress)
    }

    /// [`Case::continue_branch_with`] from a given orbit at `from_rpm` instead of the one
    /// reached from the linear solution: e.g. an attractor of [`Case::attractors`] there,
    /// a period-2 orbit or the second of two stable orbits. The branch has the orbit's
    /// period `ν` ([`ContactOrbit::subharmonic`], whatever `[solver] subharmonic` says);
    /// the harmonic balance starts Newton from the orbit's harmonics, the shooting
    /// continuation from its state.
    pub fn continue_branch_from(
        &self,
        start: &ContactOrbit,
        to_rpm: f64,
        max_points: usize,
        progress: &mut dyn FnMut(f64) -> bool,
    ) -> Result<Branch> {
        self.continue_branch_inner(start.speed_rpm, to_rpm, max_points, Some(start), progress)
    }

    fn continue_branch_inner(
        &self,
        from_rpm: f64,
        to_rpm: f64,
        max_points: usize,
        start: Option<&ContactOrbit>,
        progress: &mut dyn FnMut(f64) -> bool,
    ) -> Result<Branch> {
        let model_err = |source| CaseError::Model {
            origin: self.origin().to_string(),
            source,
        };
        let ContactModel::Backlash(law) = *self.contact() else {
            return Err(model_err(Error::invalid(
                "contact.model",
                "continue follows the branch of the backlash model: set [contact] model = \"backlash\" (the linear model has one solution per speed: use sweep)",
            )));
        };
        for (key, rpm) in [("--from", from_rpm), ("--to", to_rpm)] {
            self.model().check_speed(key, rpm).map_err(model_err)?;
        }
        if max_points < 2 {
            return Err(model_err(Error::invalid(
                "max_points",
                format!("a branch needs at least 2 points, got {max_points}"),
            )));
        }
        if from_rpm == to_rpm {
            return Err(model_err(Error::invalid(
                "--to",
                "the branch needs two different speeds",
            )));
        }
        let err = |source| CaseError::Solve {
            rpm: from_rpm,
            source,
        };
        let o = self.options();
        let nu = start.map_or(o.subharmonic, |s| s.subharmonic);
        let fraction = |rpm: f64| ((rpm - from_rpm) / (to_rpm - from_rpm)).clamp(0.0, 1.0);
        match o.method {
            Method::Galerkin => {
                let mut step =
                    |p: &gearhbm_core::contact::branch::SpeedPoint| progress(fraction(p.speed_rpm));
                let oracle_hbm = BacklashHbm::new(self.model(), law, 1, nu).map_err(err)?;
                let mut oracle = OrbitStability::new(&oracle_hbm);
                let mut base = SpeedBranchOptions::default();
                base.continuation.max_points = max_points;
                let mut run = |start: Option<&Series>| match o.order {
                    Order::Given(n) => {
                        let hbm = BacklashHbm::new(self.model(), law, n, nu)?;
                        let opts = SpeedBranchOptions {
                            order: n,
                            ..base.clone()
                        };
                        let b = continue_speed_lifted(
                            &hbm,
                            start,
                            from_rpm,
                            to_rpm,
                            &opts,
                            Some(&mut oracle),
                            &mut step,
                        )?;
                        Ok((b, None))
                    }
                    Order::Auto {
                        tolerance,
                        max_order,
                    } => {
                        let a = continue_speed_auto(
                            self.model(),
                            law,
                            nu,
                            start,
                            from_rpm,
                            to_rpm,
                            tolerance,
                            max_order,
                            &base,
                            Some(&mut oracle),
                            &mut step,
                        )?;
                        let estimates = Estimates {
                            worst: a.worst_estimate(),
                            converged: a.converged,
                            points: a
                                .estimates
                                .iter()
                                .map(|e| e.and_then(|e| e.fixed_speed.map(|_| e.reported())))
                                .collect(),
                        };
                        Ok((a.branch, Some(estimates)))
                    }
                };
                // where neither Newton from the linear solution nor the homotopy reaches an
                // orbit at the start speed (inside the range a resonance leans over), the
                // single-speed solver's transient start gives the orbit to continue from
                let first = match start {
                    Some(s) => run(Some(&s.dte)),
                    None => run(None),
                };
                let (branch, estimate) = match first {
                    Err(e @ Error::Convergence { .. }) if start.is_none() => {
                        let Ok((start, _)) = self.engine()?.solve(from_rpm, false, false) else {
                            return Err(err(e));
                        };
                        run(Some(&start.dte)).map_err(err)?
                    }
                    other => other.map_err(err)?,
                };
                Ok(hbm_branch(branch, to_rpm, estimate))
            }
            Method::Time => {
                let Order::Given(n) = o.order else {
                    return Err(model_err(Error::invalid(
                        "solver.order",
                        "method \"time\" needs an explicit order (the harmonics to report)",
                    )));
                };
                let r = reference(self.model(), law, n).map_err(err)?;
                let mut opts = ShootingContinuationOptions {
                    periods: nu,
                    ..ShootingContinuationOptions::default()
                };
                opts.arclength.max_points = max_points;
                let mut run = |guess: &OrbitGuess| {
                    r.continuation(from_rpm, to_rpm, guess, &opts, &mut |rpm| {
                        progress(fraction(rpm))
                    })
                };
                // as for the harmonic balance: where Newton from the linear state fails at
                // the start, the orbit the motion settles on
                let first = match start {
                    Some(s) => run(&OrbitGuess::State(s.x0)),
                    None => run(&OrbitGuess::Linear),
                };
                let b = match first {
                    Err(e @ Error::Time(_) | e @ Error::Convergence { .. }) if start.is_none() => {
                        let Ok(orbit) = reference_orbit(&r, from_rpm, nu) else {
                            return Err(err(e));
                        };
                        run(&OrbitGuess::State(orbit.x0)).map_err(err)?
                    }
                    other => other.map_err(err)?,
                };
                let mut points: Vec<BranchPoint> = b
                    .points
                    .iter()
                    .map(|p| {
                        let (s, c) = orbit_solution(&p.orbit, law, n);
                        BranchPoint {
                            speed_rpm: s.speed_rpm,
                            mesh_period: s.mesh_period,
                            dte: s.dte,
                            contact: c,
                            stability: s.stability,
                            fold: p.fold,
                            order: n,
                            error_estimate: None,
                        }
                    })
                    .collect();
                let of = |k: SpecialPointKind| -> Vec<f64> {
                    b.special
                        .iter()
                        .filter(|s| s.kind == k)
                        .map(|s| s.speed_rpm)
                        .collect()
                };
                let branch_point = of(SpecialPointKind::BranchPoint).first().copied();
                unflag_branch_point(&mut points, branch_point);
                let complete = reached(&points, to_rpm);
                Ok(Branch {
                    method: Method::Time,
                    order: n,
                    subharmonic: nu,
                    complete,
                    end: BranchEnd::of(&b.stop, complete, last_speed(&points), branch_point),
                    points,
                    folds: of(SpecialPointKind::Fold),
                    period_doublings: of(SpecialPointKind::PeriodDoubling),
                    branch_point,
                    error_estimate: None,
                    converged: None,
                })
            }
            other => Err(model_err(Error::invalid(
                "solver.method",
                format!(
                    "continue solves the backlash model by harmonic balance (\"galerkin\") or shooting (\"time\"), not \"{}\"",
                    other.name()
                ),
            ))),
        }
    }
}

/// The speed of the last point, rpm (NaN for none).
fn last_speed(points: &[BranchPoint]) -> f64 {
    points.last().map_or(f64::NAN, |p| p.speed_rpm)
}

/// Relative distance in speed within which a turning point of the continuation is the
/// branch point rather than a fold: the continuation detects the branch point as two
/// turns at one speed to 1e-7 (the segment of linear orbits is vertical in speed).
const AT_BRANCH_POINT: f64 = 1e-6;

/// Clears the fold flag of the points at the branch point: there the continuation turns
/// back along the segment of orbits of the linear model, which is no saddle-node (no
/// jump on a run-up or run-down); the branch point is reported on its own.
fn unflag_branch_point(points: &mut [BranchPoint], branch_point: Option<f64>) {
    let Some(bp) = branch_point else { return };
    for p in points.iter_mut() {
        if p.fold && (p.speed_rpm - bp).abs() <= AT_BRANCH_POINT * bp {
            p.fold = false;
        }
    }
}

/// Whether the last point is at the end speed (to the continuation's round-off).
fn reached(points: &[BranchPoint], to_rpm: f64) -> bool {
    points
        .last()
        .is_some_and(|p| (p.speed_rpm - to_rpm).abs() <= 1e-6 * to_rpm)
}

/// The automatic order's estimates of a branch: the worst held to the tolerance,
/// whether it met it, and each point's as reported ([`BranchPoint::error_estimate`]).
struct Estimates {
    worst: f64,
    converged: bool,
    points: Vec<Option<f64>>,
}

fn hbm_branch(b: SpeedBranch, to_rpm: f64, estimates: Option<Estimates>) -> Branch {
    let mut points: Vec<BranchPoint> = b
        .points
        .iter()
        .enumerate()
        .map(|(i, p)| BranchPoint {
            speed_rpm: p.speed_rpm,
            mesh_period: p.mesh_period,
            dte: p.dte.clone(),
            contact: p.contact,
            stability: p.stability.clone(),
            fold: p.fold,
            order: p.dte.harmonics(),
            error_estimate: estimates
                .as_ref()
                .and_then(|e| e.points.get(i).copied().flatten()),
        })
        .collect();
    unflag_branch_point(&mut points, b.branch_point);
    let folds = points
        .iter()
        .filter(|p| p.fold)
        .map(|p| p.speed_rpm)
        .collect();
    let complete = reached(&points, to_rpm);
    Branch {
        method: Method::Galerkin,
        order: b.order,
        subharmonic: b.subharmonic,
        complete,
        end: BranchEnd::of(&b.stop, complete, last_speed(&points), b.branch_point),
        points,
        folds,
        period_doublings: b.period_doublings.iter().map(|p| p.speed_rpm).collect(),
        branch_point: b.branch_point,
        error_estimate: estimates.as_ref().map(|e| e.worst),
        converged: estimates.as_ref().map(|e| e.converged),
    }
}
