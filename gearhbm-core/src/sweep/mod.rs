//! Whole speed sweeps from one eigendecomposition per harmonic order
//! (docs/performance.md "Sweeps").
//!
//! `K_h` is quadratic in the fundamental `w = 2π/(ν t_c)` and the right-hand side is
//! affine in it, so after one eigendecomposition of the linearised pencil
//! ([`pencil::Pencil`]) every speed's `Δ`, and every output linear in `Δ`
//! ([`outputs`]: DTE harmonics, mesh loads, friction forces), is a pole–residue sum:
//! `O(poles × outputs)` per speed instead of a dense LU. The automatic order runs its
//! rule ([`crate::hbm::auto`]) per speed exactly as [`crate::solver::Solver`] does, each
//! order's solve replaced by the pole–residue sum of that order, so speeds that need
//! different orders (low speeds need more) take them from the same set of
//! decompositions, and the result equals the per-speed solve to round-off.
//!
//! Each order's decomposition is checked against direct solves at the lowest, middle and
//! highest speed of the sweep; where the sums disagree by more than [`CHECK_TOLERANCE`]
//! (defective or ill-conditioned eigenvectors) or the decomposition fails, that order
//! falls back to a dense LU per speed. Speeds run in parallel (rayon) with
//! deterministic per-speed work, so the result is bit-identical to the serial run.

mod expected;
pub mod outputs;
pub mod pencil;
pub mod resonance;

use alloc::boxed::Box;
use alloc::string::{String, ToString};
use alloc::sync::Arc;
use alloc::vec::Vec;
use std::sync::OnceLock;

use nalgebra::DVector;
use num_complex::Complex64;
use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::hbm::auto::{AutoOrder, natural_harmonic, orders, solve_auto_with};
use crate::hbm::exact::{ExactSeries, ITERATIVE_FROM};
use crate::hbm::galerkin::galerkin_operator;
use crate::hbm::{HarmonicOperator, Method, Order, SolverOptions};
use crate::loads::LoadSeries;
use crate::model::{GearModel, check_speed};
use crate::series::Series;
use crate::solution::Solution;
use crate::solver::Solver;
use expected::{expected_speeds, possible_orders};
use outputs::{Layout, OutputSpec, estimate_functional, functional};
use pencil::{Functional, Pencil, Residues};

/// Largest disagreement, relative to the largest value of each output series, between a
/// pole–residue sum and the direct solve at a check speed before the order falls back to
/// direct solves: four orders of magnitude below the automatic order's default tolerance,
/// and far above the round-off of a well-conditioned decomposition (about 1e-13).
pub const CHECK_TOLERANCE: f64 = 1e-8;

/// Largest [`SweepOptions::harmonics`] with loads: the loads of an order-`N` solution
/// have `2N` harmonics and the friction forces `3N`, so more than `3 ×` the largest order
/// are zero rows.
pub const MAX_LOAD_HARMONICS: usize = 3 * crate::limits::MAX_ORDER;

/// Cost model of the choice per order `N` between one decomposition and a solve per
/// speed, in seconds of one core (only the ratios matter). Fitted on 2026-12-24 to
/// fixed-order sweeps of nasa-like over 1,500–6,000 rpm, 2,000 and 4,000 speeds by both
/// routes, one thread (docs/performance.md, "Sweeps", the cost model):
///
/// - the decomposition, with `m = 4N` the companion matrix's size:
///   `EIG_FIXED + EIG_SQUARE m² + EIG_CUBE m³` (its eigendecomposition, the residues of
///   the outputs and the check solves; measured 0.31, 0.63, 3.5, 18.3, 132 ms at
///   N = 8 … 128, the fit within 16 %);
/// - what each speed then saves, a dense solve of `K_h` less the pole sums that replace
///   it: `LU_FIXED + LU_CUBE (2N + 1)³` (measured 0.9, 2.6, 10.5 µs at N = 8, 16, 32);
/// - or, from [`ITERATIVE_FROM`] on with the automatic order, BiCGStab with FFT products
///   less the pole sums: `ITERATIVE_SECONDS_PER_ORDER · N` (61 µs at N = 64, 122 at 128).
///
/// The break-even is some 250–450 speeds per order up to N = 64 and 1,100 at N = 128.
/// The choice depends on the speeds alone, not on the threads, so that a sweep's result
/// does not either.
const EIG_FIXED: f64 = 2.5e-4;
const EIG_SQUARE: f64 = 5.3e-8;
const EIG_CUBE: f64 = 8.84e-10;
const LU_FIXED: f64 = 6e-7;
const LU_CUBE: f64 = 3.6e-11;
const ITERATIVE_SECONDS_PER_ORDER: f64 = 9.5e-7;

/// What a sweep returns besides `δ`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SweepOptions {
    /// ϑ-harmonics `H` of the loads and the friction forces returned (harmonics of the
    /// fundamental `1/(ν t_c)`; with `ν = 1` mesh orders); `δ` of order `N` gets
    /// `min(H, N)` of them, so `usize::MAX` without `loads` returns every harmonic of the
    /// solution (as [`Solver::solve`] does). At most [`MAX_LOAD_HARMONICS`] with `loads`.
    pub harmonics: usize,
    /// Whether the per-pair mesh loads and friction forces are returned.
    pub loads: bool,
    /// Speeds on all cores (rayon); the result is bit-identical either way.
    pub parallel: bool,
    /// Per order: a decomposition or a solve per speed.
    pub route: Route,
}

/// How each order of a sweep is evaluated.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Route {
    /// A decomposition where it costs less than the solves it replaces (a cost model of
    /// the expected speeds per order).
    #[default]
    Cheapest,
    /// Always the pole–residue sums (still checked, and falling back on failure).
    Poles,
    /// A solve per speed.
    PerSpeed,
}

impl Default for SweepOptions {
    fn default() -> Self {
        SweepOptions {
            harmonics: 8,
            loads: true,
            parallel: true,
            route: Route::Cheapest,
        }
    }
}

/// One speed of a sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepPoint {
    /// The solution; its `dte` holds harmonics `0..=min(H, N)` of the order-`N` solution
    /// (`order` is `N`).
    pub solution: Solution,
    /// Mesh load `N_i` of each pair, N, harmonics `0..=H` (empty without `loads`).
    pub loads: Vec<Series>,
    /// Friction force `F_fi` of each pair, N, harmonics `0..=H` (empty without `loads`).
    pub friction: Vec<Series>,
}

/// How one harmonic order was evaluated over the sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct OrderReport {
    /// Order `N`.
    pub order: usize,
    /// `true`: pole–residue sums; `false`: a solve per speed (dense LU, or BiCGStab from
    /// `ITERATIVE_FROM` on): fewer speeds use the order than a decomposition is worth, or
    /// the decomposition or its check failed.
    pub poles: bool,
    /// Speeds expected to use this order (its share of the sweep): all of them for a
    /// given order; with the automatic order, estimated from the rule run at a few
    /// sampled speeds (`docs/performance.md`, "Sweeps").
    pub expected_speeds: usize,
    /// Largest relative disagreement with the direct solves at the check speeds (`None`
    /// when the decomposition failed).
    pub check_error: Option<f64>,
}

/// The result of [`sweep`].
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// One point per speed, in the order given.
    pub points: Vec<SweepPoint>,
    /// The orders used, ascending.
    pub orders: Vec<OrderReport>,
}

/// How one order is evaluated.
enum Evaluation {
    /// Pole–residue sums.
    Poles(Box<Poles>),
    /// Dense LU per speed.
    Direct,
}

/// The decomposition of one order and the residues of its outputs.
struct Poles {
    pencil: Pencil,
    estimate: Residues,
    outputs: Residues,
}

/// One order, built on first use (or the reason it could not be).
type Slot = OnceLock<core::result::Result<Arc<Level>, String>>;

/// One order, prepared.
struct Level {
    /// `P[K]`, `P[C] D` of the order: kept for its decomposition, its check solves and
    /// the dense solves per speed; `None` for an order from [`ITERATIVE_FROM`] on that is
    /// solved per speed by BiCGStab with the exact series (their dense LU, where BiCGStab
    /// fails, assembles `K_h` from the series instead: at N = 128–256 building both
    /// matrices up front was most of what a short sweep over 100–20,000 rpm spent beyond
    /// its solves).
    op: Option<HarmonicOperator>,
    estimate: Functional,
    outputs: LevelOutputs,
    evaluation: Evaluation,
    report: OrderReport,
}

/// The output rows of one order.
enum LevelOutputs {
    /// Affine functionals of `Δ` (with loads, or for a decomposition's residues).
    Rows(Functional),
    /// The first rows of `Δ` itself, as [`Functional::unknowns`] would give them, for an
    /// order solved per speed without loads: at N = 256 that functional is two 513 × 513
    /// matrices, zeroed and then multiplied with every speed's `Δ`.
    Unknowns(usize),
}

impl LevelOutputs {
    /// The functional, where one was built.
    fn functional(&self) -> Option<&Functional> {
        match self {
            LevelOutputs::Rows(f) => Some(f),
            LevelOutputs::Unknowns(_) => None,
        }
    }

    /// The outputs of a solved `Δ` at `w`. The unknowns are `0 + Δ_r`, the sum the
    /// identity functional forms (the same numbers, also for a zero's sign).
    fn apply(&self, w: f64, delta: &DVector<f64>) -> Vec<f64> {
        match self {
            LevelOutputs::Rows(f) => f.apply(w, delta).as_slice().to_vec(),
            LevelOutputs::Unknowns(rows) => delta.iter().take(*rows).map(|x| 0.0 + x).collect(),
        }
    }
}

/// An order's values at one speed: `Δ`'s compared harmonics and the outputs, computed
/// on demand.
struct AtSpeed {
    level: Arc<Level>,
    /// Pole weights, or the solved `Δ` of the direct route.
    state: State,
}

enum State {
    Poles(Vec<Complex64>),
    Direct(DVector<f64>),
}

/// Everything a sweep shares between speeds.
struct Context<'a> {
    model: &'a GearModel,
    options: SolverOptions,
    layout: Layout,
    route: Route,
    exact: Option<ExactSeries<'a>>,
    /// Check speeds, rpm.
    checks: Vec<f64>,
    /// One slot per possible order (ascending).
    levels: Vec<(usize, Slot)>,
    /// Speeds expected to use each order of `levels`.
    expected: Vec<usize>,
    /// The order whose decomposition [`SweepPlan::new`] left to
    /// [`SweepPlan::build_deferred`] (or to the first speed that needs it).
    deferred: Option<usize>,
    /// The other decompositions, when [`SweepPlan::new`] left them too (a parallel plan
    /// with a deferred one): [`SweepPlan::build_others`] builds them beside it.
    others: Vec<usize>,
}

/// A sweep prepared for a list of speeds: the decompositions those speeds will use (by
/// the cost model, from the whole list), checked against direct solves at its lowest,
/// middle and highest speed. [`SweepPlan::point`] then solves any one speed, so a long
/// sweep can be evaluated chunk by chunk without holding all of it; every speed's result
/// depends only on the plan, not on which speeds were evaluated with it or in what order.
///
/// With the automatic order, the largest decomposition (the one the slowest speeds need,
/// and the longest by far: `O(N³)`) is left out of [`SweepPlan::new`]: a caller builds
/// it on one thread ([`SweepPlan::build_deferred`]) while the others build the other
/// decompositions, which a parallel plan also leaves out ([`SweepPlan::build_others`]),
/// and then solve the speeds that do not need it ([`SweepPlan::try_point`]). Which
/// speeds used a decomposition, and when or by which thread it was built, changes no
/// result: each is built once, the same way, whoever builds it.
pub struct SweepPlan<'a> {
    route: PlanRoute<'a>,
    parallel: bool,
}

enum PlanRoute<'a> {
    /// Galerkin and collocation: pole–residue sums per order (or solves per speed).
    Orders(Box<Context<'a>>),
    /// Fixed and time: a solve per speed, loads from [`LoadSeries`].
    PerSpeed(Box<PerSpeed<'a>>),
}

/// The fixed and time methods, solved per speed.
struct PerSpeed<'a> {
    solver: Solver<'a>,
    loads: Option<LoadSeries>,
    harmonics: usize,
}

impl<'a> SweepPlan<'a> {
    /// Prepares a sweep of `model` with `options` (any method; Galerkin and collocation
    /// by pole–residue sums, the automatic order included; fixed and time per speed) over
    /// `speeds` (rpm): checks the options and speeds, and builds the decompositions the
    /// speeds will use but the deferred one (see [`SweepPlan`]). A parallel plan with a
    /// deferred decomposition leaves the others too, to be built beside it
    /// ([`SweepPlan::build_others`]). The errors of what is left are returned by
    /// [`SweepPlan::build_others`], [`SweepPlan::build_deferred`], [`SweepPlan::point`]
    /// and [`SweepPlan::points`].
    pub fn new(
        model: &'a GearModel,
        options: &SolverOptions,
        speeds: &[f64],
        sweep: &SweepOptions,
    ) -> Result<Self> {
        options.validate()?;
        for &rpm in speeds {
            check_speed("speed_rpm", rpm)?;
        }
        if sweep.loads && sweep.harmonics > MAX_LOAD_HARMONICS {
            return Err(Error::invalid(
                "harmonics",
                alloc::format!(
                    "{} harmonics of the loads: the loads of the largest order have at most {MAX_LOAD_HARMONICS}",
                    sweep.harmonics
                ),
            ));
        }
        let layout = Layout {
            spec: OutputSpec {
                harmonics: sweep.harmonics,
                loads: sweep.loads,
            },
            pairs: model.pairs.len(),
        };
        let parallel = sweep.parallel;
        if let Method::Fixed | Method::Time = options.method {
            let solver = Solver::new(model, *options)?;
            let n = match options.order {
                Order::Given(n) => n,
                Order::Auto { max_order, .. } => max_order,
            };
            let loads = if sweep.loads {
                Some(LoadSeries::new(model, n)?)
            } else {
                None
            };
            let per_speed = PerSpeed {
                solver,
                loads,
                harmonics: sweep.harmonics,
            };
            return Ok(SweepPlan {
                route: PlanRoute::PerSpeed(Box::new(per_speed)),
                parallel,
            });
        }
        let exact = match options.order {
            Order::Auto { .. } => Some(ExactSeries::new(model)?),
            Order::Given(_) => None,
        };
        let possible = possible_orders(options);
        let mut ctx = Context {
            model,
            options: *options,
            layout,
            route: sweep.route,
            exact,
            checks: check_speeds(speeds),
            levels: possible.iter().map(|&n| (n, OnceLock::new())).collect(),
            expected: Vec::new(),
            deferred: None,
            others: Vec::new(),
        };
        ctx.expected = expected_speeds(&ctx, speeds, parallel);
        // the decompositions the speeds will use, built side by side (largest first, one
        // per task: the largest alone takes most of the time, and the others should not
        // queue behind it on the same thread)
        // (order, speeds expected to use it), largest first
        let mut wanted: Vec<(usize, usize)> = ctx
            .levels
            .iter()
            .zip(&ctx.expected)
            .filter(|(slot, e)| **e > 0 && ctx.worth_poles(slot.0, **e))
            .map(|(slot, e)| (slot.0, *e))
            .rev()
            .collect();
        // the largest is the sequential part of a parallel sweep (N = 64: about 40 ms
        // against 1-10 ms for the others); with the automatic order the speeds that stop
        // below it can run meanwhile (not where most speeds need it: they would wait for
        // it anyway, and it would not be built beside the others)
        if matches!(options.order, Order::Auto { .. })
            && wanted.len() >= 2
            && 2 * wanted[0].1 <= speeds.len()
        {
            ctx.deferred = Some(wanted.remove(0).0);
        }
        if parallel && ctx.deferred.is_some() {
            // built beside the deferred one rather than before it: the largest of these
            // (N = 32, about 8 ms) held one thread while the other had nothing to do
            ctx.others = wanted.iter().map(|&(n, _)| n).collect();
        } else {
            let build = |(n, _): &(usize, usize)| ctx.level(*n).map(|_| ());
            if parallel {
                wanted.par_iter().with_max_len(1).try_for_each(build)?;
            } else {
                wanted.iter().try_for_each(build)?;
            }
        }
        Ok(SweepPlan {
            route: PlanRoute::Orders(Box::new(ctx)),
            parallel,
        })
    }

    /// One speed (rpm). A speed that needs the deferred decomposition builds it, or
    /// waits for the thread that does.
    pub fn point(&self, rpm: f64) -> Result<SweepPoint> {
        check_speed("speed_rpm", rpm)?;
        match &self.route {
            PlanRoute::Orders(ctx) => ctx
                .point(rpm, true)?
                .ok_or_else(|| Error::invalid("sweep", "a decomposition was not built")),
            PlanRoute::PerSpeed(p) => p.point(rpm),
        }
    }

    /// One speed (rpm) if it does not need the deferred decomposition while that is
    /// not yet built (`None`: call [`SweepPlan::point`] once it is). The result is the
    /// one [`SweepPlan::point`] gives.
    pub fn try_point(&self, rpm: f64) -> Result<Option<SweepPoint>> {
        check_speed("speed_rpm", rpm)?;
        match &self.route {
            PlanRoute::Orders(ctx) => ctx.point(rpm, false),
            PlanRoute::PerSpeed(p) => p.point(rpm).map(Some),
        }
    }

    /// Whether the deferred decomposition is still to be built
    /// ([`SweepPlan::build_deferred`]).
    pub fn is_deferred(&self) -> bool {
        match &self.route {
            PlanRoute::Orders(ctx) => ctx.deferred.is_some_and(|n| ctx.pending(n)),
            PlanRoute::PerSpeed(_) => false,
        }
    }

    /// Builds the decomposition [`SweepPlan::new`] deferred (none, or already built:
    /// nothing to do; being built by another thread: waits for it). Its errors are those
    /// [`SweepPlan::new`] would have returned.
    pub fn build_deferred(&self) -> Result<()> {
        match &self.route {
            PlanRoute::Orders(ctx) => match ctx.deferred {
                Some(n) => ctx.level(n).map(|_| ()),
                None => Ok(()),
            },
            PlanRoute::PerSpeed(_) => Ok(()),
        }
    }

    /// Builds the decompositions other than the deferred one that a parallel
    /// [`SweepPlan::new`] left to be built beside it (largest first, side by side; none
    /// left, or already built: nothing to do). A speed that needs one of them before
    /// builds it itself, so this only takes that work ahead of the speeds. Its errors
    /// are those [`SweepPlan::new`] returns when it builds them (a serial plan).
    pub fn build_others(&self) -> Result<()> {
        match &self.route {
            PlanRoute::Orders(ctx) => ctx
                .others
                .par_iter()
                .with_max_len(1)
                .try_for_each(|&n| ctx.level(n).map(|_| ())),
            PlanRoute::PerSpeed(_) => Ok(()),
        }
    }

    /// Every speed of `speeds`, in order (in parallel with [`SweepOptions::parallel`]:
    /// the deferred decomposition on one thread while the other threads build the other
    /// decompositions and take the speeds that do not need it). An error is that of the
    /// first speed in `speeds` that fails (after those of the other decompositions and
    /// of the deferred one, in that order), as in a serial run.
    pub fn points(&self, speeds: &[f64]) -> Result<Vec<SweepPoint>> {
        let run = |rpm: &f64| self.point(*rpm);
        if !self.parallel {
            // built whether or not a speed needs it, so that `orders` reports what a
            // parallel run reports
            self.build_deferred()?;
            return speeds.iter().map(run).collect();
        }
        // collected whole, so the error returned is the first in order, not whichever
        // thread failed first
        let each: Vec<Result<SweepPoint>> = if self.is_deferred() {
            let (built, early) = rayon::join(
                || self.build_deferred(),
                || {
                    self.build_others().map(|()| {
                        speeds
                            .par_iter()
                            .map(|rpm| self.try_point(*rpm))
                            .collect::<Vec<_>>()
                    })
                },
            );
            // a serial plan builds the others before the deferred one
            let early = early?;
            built?;
            early
                .into_par_iter()
                .zip(speeds)
                .map(|(p, rpm)| p.transpose().unwrap_or_else(|| self.point(*rpm)))
                .collect()
        } else {
            // the deferred one may have been built by the caller: the others still wait
            self.build_others()?;
            speeds.par_iter().map(run).collect()
        };
        each.into_iter().collect()
    }

    /// How each order was evaluated (the orders used so far, ascending; none for fixed
    /// and time).
    pub fn orders(&self) -> Vec<OrderReport> {
        match &self.route {
            PlanRoute::Orders(ctx) => ctx
                .levels
                .iter()
                .filter_map(|(_, cell)| match cell.get() {
                    Some(Ok(l)) => Some(l.report.clone()),
                    _ => None,
                })
                .collect(),
            PlanRoute::PerSpeed(_) => Vec::new(),
        }
    }
}

/// Solves `model` at every speed of `speeds` (rpm) with `options` (any method; Galerkin
/// and collocation by pole–residue sums, the automatic order included; fixed and time per
/// speed), returning `δ` and, with [`SweepOptions::loads`], the loads and friction forces
/// to harmonic `H`: [`SweepPlan::new`] and [`SweepPlan::points`].
pub fn sweep(
    model: &GearModel,
    options: &SolverOptions,
    speeds: &[f64],
    sweep: &SweepOptions,
) -> Result<Sweep> {
    let plan = SweepPlan::new(model, options, speeds, sweep)?;
    let points = plan.points(speeds)?;
    Ok(Sweep {
        points,
        orders: plan.orders(),
    })
}

/// The lowest, the middle and the highest speed.
fn check_speeds(speeds: &[f64]) -> Vec<f64> {
    let mut s: Vec<f64> = speeds.to_vec();
    s.sort_by(f64::total_cmp);
    let mut out: Vec<f64> = Vec::new();
    for i in [0, s.len() / 2, s.len().saturating_sub(1)] {
        if let Some(&v) = s.get(i)
            && out.last() != Some(&v)
        {
            out.push(v);
        }
    }
    out
}

impl Context<'_> {
    /// The prepared order `n` (built on first use, by one thread; others wait). Nothing
    /// under [`Context::build`] may use rayon: a building thread that work-stole a speed
    /// needing the same order would wait on its own lock.
    fn level(&self, n: usize) -> Result<Arc<Level>> {
        let slot =
            self.levels.iter().find(|(m, _)| *m == n).ok_or_else(|| {
                Error::invalid("solver.order", "an order outside the sweep's set")
            })?;
        slot.1
            .get_or_init(|| self.build(n).map(Arc::new).map_err(|e| e.to_string()))
            .clone()
            .map_err(|e| Error::invalid("sweep", e))
    }

    fn operator(&self, n: usize) -> Result<HarmonicOperator> {
        let nu = self.options.subharmonic;
        match (&self.exact, self.options.method) {
            (Some(ex), _) => ex.operator(n, nu),
            (None, Method::Collocation) => Ok(crate::hbm::collocation::collocation_operator(
                self.model,
                n,
                self.options.collocation_points(n),
                nu,
            )),
            (None, _) => galerkin_operator(self.model, self.options.variant, n, nu),
        }
    }

    /// Whether one decomposition of order `n` costs less than the `speeds` solves it
    /// replaces (the cost model above).
    fn worth_poles(&self, n: usize, speeds: usize) -> bool {
        match self.route {
            Route::Poles => return true,
            Route::PerSpeed => return false,
            Route::Cheapest => {}
        }
        let nf = n as f64;
        let m = 4.0 * nf;
        let decomposition = EIG_FIXED + EIG_SQUARE * m * m + EIG_CUBE * m.powi(3);
        let mut per_speed = LU_FIXED + LU_CUBE * (2.0 * nf + 1.0).powi(3);
        if self.exact.is_some() && n >= ITERATIVE_FROM {
            per_speed = per_speed.min(ITERATIVE_SECONDS_PER_ORDER * nf);
        }
        decomposition < speeds as f64 * per_speed
    }

    fn build(&self, n: usize) -> Result<Level> {
        let nu = self.options.subharmonic;
        let expected = self
            .levels
            .iter()
            .position(|(m, _)| *m == n)
            .map_or(0, |i| self.expected[i]);
        let worth_poles = self.worth_poles(n, expected);
        let op = if !worth_poles && n >= ITERATIVE_FROM && self.exact.is_some() {
            None
        } else {
            Some(self.operator(n)?)
        };
        let estimate = estimate_functional(n, nu);
        let outputs = if worth_poles || self.layout.spec.loads {
            LevelOutputs::Rows(functional(self.model, &self.layout, n, nu)?)
        } else {
            LevelOutputs::Unknowns(self.layout.dte_rows(n))
        };
        let mut level = Level {
            op,
            estimate,
            outputs,
            evaluation: Evaluation::Direct,
            report: OrderReport {
                order: n,
                poles: false,
                expected_speeds: expected,
                check_error: None,
            },
        };
        let (Some(op), Some(functional)) = (
            level.op.as_ref().filter(|_| worth_poles),
            level.outputs.functional(),
        ) else {
            return Ok(level);
        };
        let Ok(pencil) = Pencil::new(op) else {
            return Ok(level);
        };
        let (Ok(estimate), Ok(outputs)) = (
            pencil.residues(&level.estimate),
            pencil.residues(functional),
        ) else {
            return Ok(level);
        };
        level.evaluation = Evaluation::Poles(Box::new(Poles {
            pencil,
            estimate,
            outputs,
        }));
        let check = self.check(&level);
        level.report.check_error = check;
        if check.is_some_and(|e| e <= CHECK_TOLERANCE) {
            level.report.poles = true;
        } else {
            level.evaluation = Evaluation::Direct;
        }
        Ok(level)
    }

    /// Largest relative disagreement of the pole–residue outputs with direct solves at
    /// the check speeds (per output series, relative to its largest value); `None` when
    /// no check speed could be solved directly.
    fn check(&self, level: &Level) -> Option<f64> {
        let Evaluation::Poles(p) = &level.evaluation else {
            return None;
        };
        let (pencil, outputs) = (&p.pencil, &p.outputs);
        let op = level.op.as_ref()?;
        let mut worst: Option<f64> = None;
        let mut got = Vec::new();
        for &rpm in &self.checks {
            let (t_c, w) = self.periods(rpm);
            let Ok(delta) = direct(op, t_c) else {
                continue;
            };
            let want = level.outputs.apply(w, &delta);
            let Some(gamma) = pencil.weights(w) else {
                return Some(f64::INFINITY);
            };
            pencil.evaluate(outputs, w, &gamma, &mut got);
            for j in 0..self.layout.series() {
                let rows = self.layout.series_rows(level.report.order, j);
                let scale = rows.clone().map(|r| want[r].abs()).fold(0.0, f64::max);
                let diff = rows.map(|r| (got[r] - want[r]).abs()).fold(0.0, f64::max);
                let e = if scale > 0.0 { diff / scale } else { diff };
                let e = if e.is_finite() { e } else { f64::INFINITY };
                worst = Some(worst.map_or(e, |x: f64| x.max(e)));
            }
        }
        worst
    }

    /// `t_c` (s) and the fundamental `w = 2π/(ν t_c)` (rad/s) at `rpm`.
    fn periods(&self, rpm: f64) -> (f64, f64) {
        let t_c = self.model.mesh_period_rpm(rpm);
        let w = core::f64::consts::TAU / (self.options.subharmonic as f64 * t_c);
        (t_c, w)
    }

    /// The state of order `n` at `rpm`; `prev` is the state at the order tried before,
    /// the start of an iterative solve.
    fn at_speed(&self, n: usize, rpm: f64, prev: Option<&AtSpeed>) -> Result<AtSpeed> {
        let level = self.level(n)?;
        let (t_c, w) = self.periods(rpm);
        let state = match &level.evaluation {
            Evaluation::Poles(p) => {
                State::Poles(p.pencil.weights(w).ok_or_else(|| Error::Singular {
                    what: "K_h".into(),
                    rcond: 0.0,
                })?)
            }
            Evaluation::Direct => State::Direct(self.direct(level.op.as_ref(), n, t_c, w, prev)?),
        };
        Ok(AtSpeed { level, state })
    }

    /// Whether order `n` is the deferred one and not yet built.
    fn pending(&self, n: usize) -> bool {
        self.deferred == Some(n)
            && self
                .levels
                .iter()
                .any(|(m, slot)| *m == n && slot.get().is_none())
    }

    /// One speed; `None` when it needs the deferred decomposition, not yet built, and
    /// `wait` is false.
    fn point(&self, rpm: f64, wait: bool) -> Result<Option<SweepPoint>> {
        let (t_c, w) = self.periods(rpm);
        let postponed = core::cell::Cell::new(false);
        let at_speed = |n: usize, prev: Option<&AtSpeed>| {
            if !wait && self.pending(n) {
                postponed.set(true);
                return Err(Error::invalid("sweep", "postponed"));
            }
            self.at_speed(n, rpm, prev)
        };
        // the postponement travels as an error through the rule; here it becomes `None`
        let settle = |e: Error| if postponed.get() { Ok(None) } else { Err(e) };
        let nu = self.options.subharmonic;
        let (order, values, auto) = match self.options.order {
            Order::Given(n) => match at_speed(n, None) {
                Ok(at) => (n, at.outputs(w), None),
                Err(e) => return settle(e),
            },
            Order::Auto {
                tolerance,
                max_order,
            } => {
                let k_m = self.model.mean_mesh_stiffness();
                let h = natural_harmonic(k_m, self.model.m_e, t_c) * nu as f64;
                let list = orders(h, nu, max_order);
                let mut seen: Vec<(usize, AtSpeed)> = Vec::new();
                let a = solve_auto_with(&list, nu, tolerance, |n, _| {
                    let at = at_speed(n, seen.last().map(|(_, a)| a))?;
                    let s = at.estimate(w);
                    seen.push((n, at));
                    Ok(s)
                });
                let a: AutoOrder = match a {
                    Ok(a) => a,
                    Err(e) => return settle(e),
                };
                let find = |n: usize| seen.iter().find(|(m, _)| *m == n).map(|(_, a)| a);
                let top = find(a.order)
                    .ok_or_else(|| Error::invalid("solver.order", "order not evaluated"))?
                    .outputs(w);
                let values = match a.extrapolation {
                    None => top,
                    Some((prev, f)) => {
                        let low = find(prev)
                            .ok_or_else(|| Error::invalid("solver.order", "order not evaluated"))?
                            .outputs(w);
                        self.layout.extrapolate((a.order, &top), (prev, &low), f)
                    }
                };
                (a.order, values, Some(a))
            }
        };
        if values.iter().any(|v| !v.is_finite()) {
            return Err(Error::Singular {
                what: "K_h".into(),
                rcond: 0.0,
            });
        }
        let l = &self.layout;
        let series = |j: usize| l.series_at(order, &values, j);
        let pairs = if l.spec.loads { l.pairs } else { 0 };
        Ok(Some(SweepPoint {
            solution: Solution {
                speed_rpm: rpm,
                mesh_period: t_c,
                method: self.options.method,
                variant: Some(self.options.variant)
                    .filter(|_| self.options.method == Method::Galerkin),
                order,
                subharmonic: nu,
                dte: series(0),
                error_estimate: auto.as_ref().map(|a| a.error_estimate),
                converged: auto.as_ref().map(|a| a.converged),
                stability: None,
                orbit: None,
            },
            loads: (0..pairs).map(|i| series(1 + i)).collect(),
            friction: (0..pairs).map(|i| series(1 + pairs + i)).collect(),
        }))
    }
}

impl AtSpeed {
    /// `Δ`'s harmonics `0..=4ν` (the rows the automatic order compares).
    fn estimate(&self, w: f64) -> Series {
        let v = match (&self.state, &self.level.evaluation) {
            (State::Poles(g), Evaluation::Poles(p)) => {
                let mut out = Vec::new();
                p.pencil.evaluate(&p.estimate, w, g, &mut out);
                out
            }
            (State::Direct(delta), _) => self.level.estimate.apply(w, delta).as_slice().to_vec(),
            _ => Vec::new(),
        };
        Series::from_slice(&v)
    }

    /// The start this state gives an iterative solve of a higher order: its whole `Δ`
    /// when solved directly, the harmonics of its estimate from poles.
    fn start(&self, w: f64) -> alloc::borrow::Cow<'_, [f64]> {
        match &self.state {
            State::Direct(delta) => alloc::borrow::Cow::Borrowed(delta.as_slice()),
            State::Poles(_) => alloc::borrow::Cow::Owned(self.estimate(w).to_vec()),
        }
    }

    /// Every output row.
    fn outputs(&self, w: f64) -> Vec<f64> {
        match (&self.state, &self.level.evaluation) {
            (State::Poles(g), Evaluation::Poles(p)) => {
                let mut out = Vec::new();
                p.pencil.evaluate(&p.outputs, w, g, &mut out);
                out
            }
            (State::Direct(delta), _) => self.level.outputs.apply(w, delta),
            _ => Vec::new(),
        }
    }
}

#[cfg(test)]
mod tests;

impl Context<'_> {
    /// `Δ` by a solve at mesh period `t_c`: BiCGStab with FFT products from
    /// [`ITERATIVE_FROM`] on (automatic order), else or on failure a dense LU (of the
    /// kept operator, or of `K_h` assembled from the exact series where none is kept).
    fn direct(
        &self,
        op: Option<&HarmonicOperator>,
        n: usize,
        t_c: f64,
        w: f64,
        prev: Option<&AtSpeed>,
    ) -> Result<DVector<f64>> {
        if n >= ITERATIVE_FROM
            && let Some(ex) = &self.exact
            && let Some(d) = ex.solve_iterative(
                n,
                self.options.subharmonic,
                t_c,
                prev.map(|p| p.start(w)).as_deref(),
            )?
        {
            return Ok(DVector::from_vec(d));
        }
        match (op, &self.exact) {
            (Some(op), _) => direct(op, t_c),
            (None, Some(ex)) => {
                let s = ex.system(n, self.options.subharmonic, t_c)?;
                crate::hbm::linsolve::solve_checked(s.matrix, &s.rhs, "K_h")
            }
            (None, None) => Err(Error::invalid(
                "sweep",
                "an order without its operator or exact series",
            )),
        }
    }
}

/// `Δ` by a dense LU at mesh period `t_c`.
fn direct(op: &HarmonicOperator, t_c: f64) -> Result<DVector<f64>> {
    let s = op.at(t_c);
    crate::hbm::linsolve::solve_checked(s.matrix, &s.rhs, "K_h")
}

impl PerSpeed<'_> {
    /// One speed: the solve, and the loads from [`LoadSeries`], truncated to `H`.
    fn point(&self, rpm: f64) -> Result<SweepPoint> {
        let sol = self.solver.solve(rpm)?;
        let h = self.harmonics;
        let (l, f) = match &self.loads {
            Some(ls) => {
                // only the kept harmonics are formed; truncated(h) pads a shorter series
                let (l, f) = ls.forces_to(&sol, h, h);
                let keep = |v: Vec<Series>| v.iter().map(|s| s.truncated(h)).collect();
                (keep(l), keep(f))
            }
            None => (Vec::new(), Vec::new()),
        };
        let mut solution = sol;
        let keep = h.min(solution.dte.harmonics());
        solution.dte = solution.dte.truncated(keep);
        Ok(SweepPoint {
            solution,
            loads: l,
            friction: f,
        })
    }
}
