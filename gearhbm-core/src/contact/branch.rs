//! Continuation of the nonlinear harmonic balance in speed (docs/model.md §11): from the
//! solution at one speed, through the folds of the resonance, to another speed; every
//! point with its Floquet stability, folds and period doubling reported.
//!
//! The unknowns are `u = Δ/δ_s` and `λ = f/f_1` (`f = 1/t_c` the mesh frequency, `f_1`
//! its value at the start, `δ_s` the larger of `|A_0|` and `|δ_1|` there), so that both
//! are of order one in the arclength metric of [`crate::continuation`].

use alloc::vec::Vec;
use nalgebra::DVector;

pub use super::auto_branch::{AutoBranch, continue_speed_auto, continue_speed_lifted};
use super::harmonic_balance::{BacklashHbm, to_series};
use super::lift::ESTIMATE_TOLERANCE;
use super::stability::{VariationalCoefficients, orbit_shooting_options, orbit_stability};
use super::{ContactModel, ContactSummary};
use crate::continuation::{
    Branch, BranchPoint, ContinuationOptions, ContinuationProblem, Linearization, StopReason,
    continue_branch,
};
use crate::error::{Error, Result};
use crate::model::check_speed;
use crate::series::Series;
use crate::solution::Stability;
use crate::time::ShootingOptions;

/// Two consecutive folds closer than this (relative speed) are a branch point.
const BRANCH_POINT_TOLERANCE: f64 = 1e-7;

/// Maps a periodic solution to its Floquet stability: `(δ, ν, pinion rpm) → Stability`.
/// [`OrbitStability`] is the harmonic balance one; a shooting-based monodromy (with
/// saltation matrices) plugs in the same way.
pub trait StabilityOracle {
    /// The stability of the orbit `dte` (harmonics of the period `ν t_c`) at `rpm`.
    fn stability(&mut self, dte: &Series, nu: usize, rpm: f64) -> Result<Stability>;

    /// The stabilities of the orbits `(dte, rpm)`, each as [`StabilityOracle::stability`]
    /// gives it; one after the other unless the oracle can do better.
    fn stabilities(&mut self, orbits: &[(&Series, f64)], nu: usize) -> Vec<Result<Stability>> {
        orbits
            .iter()
            .map(|&(dte, rpm)| self.stability(dte, nu, rpm))
            .collect()
    }
}

impl<F: FnMut(&Series, usize, f64) -> Result<Stability>> StabilityOracle for F {
    fn stability(&mut self, dte: &Series, nu: usize, rpm: f64) -> Result<Stability> {
        self(dte, nu, rpm)
    }
}

/// Stability from the variational equation along the harmonic balance orbit
/// ([`orbit_stability`]).
pub struct OrbitStability<'h, 'a> {
    hbm: &'h BacklashHbm<'a>,
    coef: VariationalCoefficients,
    /// Integrator settings of the pieces.
    pub shooting: ShootingOptions,
}

impl<'h, 'a> OrbitStability<'h, 'a> {
    /// For the model and contact law of `hbm`.
    pub fn new(hbm: &'h BacklashHbm<'a>) -> Self {
        OrbitStability {
            hbm,
            coef: VariationalCoefficients::new(hbm.model(), hbm.law()),
            shooting: orbit_shooting_options(),
        }
    }
}

impl OrbitStability<'_, '_> {
    fn of(&self, dte: &Series, nu: usize, rpm: f64) -> Result<Stability> {
        let m = self.hbm.model();
        orbit_stability(
            m,
            self.hbm.law(),
            &self.coef,
            dte,
            nu,
            m.mesh_period_rpm(rpm),
            &self.shooting,
        )
    }
}

impl StabilityOracle for OrbitStability<'_, '_> {
    fn stability(&mut self, dte: &Series, nu: usize, rpm: f64) -> Result<Stability> {
        self.of(dte, nu, rpm)
    }

    /// On all cores with feature `std` (each orbit's multipliers are the same on any
    /// thread).
    fn stabilities(&mut self, orbits: &[(&Series, f64)], nu: usize) -> Vec<Result<Stability>> {
        #[cfg(feature = "std")]
        {
            use rayon::prelude::*;
            let this = &*self;
            orbits
                .par_iter()
                .map(|&(dte, rpm)| this.of(dte, nu, rpm))
                .collect()
        }
        #[cfg(not(feature = "std"))]
        {
            orbits
                .iter()
                .map(|&(dte, rpm)| self.of(dte, nu, rpm))
                .collect()
        }
    }
}

/// The harmonic balance residual at order `n` in the scaled unknowns of the module
/// documentation, as a [`ContinuationProblem`] (also usable for a single corrected solve).
pub struct SpeedProblem<'h, 'a> {
    hbm: &'h BacklashHbm<'a>,
    order: usize,
    /// `δ_s`, m.
    pub delta_scale: f64,
    /// `f_1`, Hz.
    pub frequency_scale: f64,
    /// The pinion speed at `λ = 1`, rpm (`t_c ∝ 1/rpm`, so `λ = rpm/rpm_1`).
    rpm_scale: f64,
    force_scale: f64,
}

impl<'h, 'a> SpeedProblem<'h, 'a> {
    /// At order `n` with deflection scale `δ_s` (m) and `λ = 1` at pinion speed `rpm_1`.
    pub fn new(hbm: &'h BacklashHbm<'a>, order: usize, delta_scale: f64, rpm_1: f64) -> Self {
        SpeedProblem {
            hbm,
            order,
            delta_scale,
            frequency_scale: 1.0 / hbm.model().mesh_period_rpm(rpm_1),
            rpm_scale: rpm_1,
            force_scale: hbm.model().f_e,
        }
    }

    /// Pinion speed (rpm) of `λ`.
    pub fn rpm(&self, lambda: f64) -> f64 {
        lambda * self.rpm_scale
    }

    /// `λ` of a pinion speed.
    pub fn lambda(&self, rpm: f64) -> f64 {
        rpm / self.rpm_scale
    }
}

impl ContinuationProblem for SpeedProblem<'_, '_> {
    fn dim(&self) -> usize {
        2 * self.order + 1
    }

    fn residual(&mut self, u: &DVector<f64>, lambda: f64) -> Result<DVector<f64>> {
        Ok(self.linearize(u, lambda)?.residual)
    }

    fn linearize(&mut self, u: &DVector<f64>, lambda: f64) -> Result<Linearization> {
        if !(lambda.is_finite() && lambda > 0.0) {
            return Err(Error::invalid(
                "speed_rpm",
                "the continuation reached a non-positive speed",
            ));
        }
        let t_c = 1.0 / (lambda * self.frequency_scale);
        let delta = u * self.delta_scale;
        let lin = self.hbm.linearize(self.order, t_c, &delta)?;
        let fs = 1.0 / self.force_scale;
        let mut du = lin.jacobian;
        du *= self.delta_scale * fs;
        Ok(Linearization {
            residual: lin.residual * fs,
            du,
            dlambda: lin.d_frequency * (self.frequency_scale * fs),
        })
    }
}

/// One point of a speed branch.
#[derive(Clone, Debug, PartialEq)]
pub struct SpeedPoint {
    /// Pinion speed, rpm.
    pub speed_rpm: f64,
    /// Mesh period `t_c`, s.
    pub mesh_period: f64,
    /// `δ`, harmonics of the period `ν t_c`, m.
    pub dte: Series,
    /// Contact metrics.
    pub contact: ContactSummary,
    /// Floquet stability (when an oracle was given and it succeeded).
    pub stability: Option<Stability>,
    /// A located fold (turning point in speed).
    pub fold: bool,
    /// `d(rpm)/ds` along the branch (sign: the direction the branch travels in speed).
    pub drpm_ds: f64,
    /// The unit tangent in the scaled unknowns `(Δ/δ_s, rpm/rpm_1)` of the module
    /// documentation (for [`SpeedBranch::error_estimates`]). On a branch carried to a
    /// higher order ([`SpeedBranch::with_lifted`]) it is the tangent of the branch that
    /// was continued, of that branch's order, as is `drpm_ds`.
    pub tangent: DVector<f64>,
}

/// The error estimate of one branch point of order `N` against order `2N` (see
/// [`SpeedBranch::error_estimates`]). Every number is twice a change between the
/// orders: the branch reported is the order-`N` one, and where its error falls at least
/// as `1/N` (here it falls about as `N⁻³`), `e_N ≤ 2 |x_N − x_2N|`.
///
/// The correction onto order `2N` runs on the branch's normal hyperplane, so the raw
/// change `(Δu, Δλ)` between the orders is a distance across the branch. A user compares
/// a point with another solution at the same speed, and where the branch is steep in
/// speed that distance is larger, by up to the inverse slope: sliding the order-`2N`
/// point back along the tangent `t = (t_u, t_λ)` to the point's speed gives
/// `Δu − (Δλ/t_λ) t_u` to first order, which is [`PointError::fixed_speed`]. It grows
/// without bound towards a fold (as `1/√` of the speed distance to it), where the error
/// that means something is the fold speed's, [`PointError::speed_shift`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointError {
    /// `2 max_{n=0..4} |Δ(A_n − iB_n)| / |δ₁|` between the point and its order-`2N`
    /// counterpart on the normal hyperplane.
    pub change: f64,
    /// `2 |rpm_2N − rpm_N| / rpm_N`: at a fold, the estimate of the fold speed's
    /// relative error.
    pub speed_shift: f64,
    /// The same as `change` at the point's own speed (type documentation): the estimate
    /// of the error of the mesh orders 0..4 against the solution at that speed. `None`
    /// at a fold and within ten times `speed_shift` (in relative speed) of one, where
    /// the order-`2N` branch need have no point at that speed.
    pub fixed_speed: Option<f64>,
    /// Whether the point lies within [`FOLD_BAND`] (relative speed) of a fold on the
    /// arcs next to it. There `fixed_speed` is reported but not held to the tolerance
    /// (see [`PointError::bound`]).
    pub near_fold: bool,
}

/// Relative speed distance from a fold within which a branch point's fixed-speed error
/// is not held to the automatic order's tolerance: `1e-3`, the accuracy a fold speed is
/// asked for. Within it the fixed-speed error grows as `e_f/√(|rpm − rpm_f|/rpm_f)`
/// (`e_f`: the fold speed's error), so no order bounds it at every point, and a speed
/// that close to a fold cannot be told to lie before or after it at that accuracy.
pub const FOLD_BAND: f64 = 1e-3;

impl PointError {
    /// What the automatic order holds to its tolerance for this point: the largest of
    /// `change`, `speed_shift` and (outside the fold band) `fixed_speed`; infinite where
    /// one of them is not finite.
    pub fn bound(&self) -> f64 {
        let fixed = if self.near_fold {
            None
        } else {
            self.fixed_speed
        };
        let parts = [self.change, self.speed_shift, fixed.unwrap_or(0.0)];
        if parts.iter().all(|x| x.is_finite()) {
            parts.into_iter().fold(0.0, f64::max)
        } else {
            f64::INFINITY
        }
    }

    /// The error estimate of this point as reported with it: the largest of `change`,
    /// `speed_shift` and `fixed_speed` (the last also within the fold band).
    pub fn reported(&self) -> f64 {
        self.change
            .max(self.speed_shift)
            .max(self.fixed_speed.unwrap_or(0.0))
    }
}

/// A bifurcation found from the multipliers between two consecutive points.
#[derive(Clone, Debug, PartialEq)]
pub struct Bifurcation {
    /// Index of the point before it.
    pub after_point: usize,
    /// Speed by linear interpolation of `Π_k (1 + μ_k)` (period doubling) between the
    /// two points, rpm.
    pub speed_rpm: f64,
}

/// A continued branch in speed.
#[derive(Clone, Debug, PartialEq)]
pub struct SpeedBranch {
    /// Order `N`: that of every point or, where the automatic order raised some points
    /// ([`continue_speed_auto`]), the highest (a point's own order is the number of
    /// harmonics of its `dte`).
    pub order: usize,
    /// Subharmonic index `ν`.
    pub subharmonic: usize,
    /// The points along the branch.
    pub points: Vec<SpeedPoint>,
    /// Period-doubling points: a real multiplier through −1 (`Π (1 + μ_k)` changes sign).
    pub period_doublings: Vec<Bifurcation>,
    /// Why the continuation ended.
    pub stop: StopReason,
    /// Where the branch met another one, rpm: two folds in a row at the same speed
    /// mean a vertical segment, which a period-`ν` branch (`ν ≥ 2`) follows where it
    /// grows out of a period doubling of the shorter orbit while that orbit keeps contact
    /// (the system is linear there, so a whole segment of orbits exists at that speed).
    /// The continuation stops there (`stop` is then [`StopReason::Cancelled`]).
    pub branch_point: Option<f64>,
    /// `δ_s` of the scaled unknowns, m.
    pub delta_scale: f64,
    /// `rpm_1` of the scaled unknowns (the start speed), rpm.
    pub rpm_scale: f64,
}

impl SpeedBranch {
    /// Indices of the folds.
    pub fn folds(&self) -> Vec<usize> {
        (0..self.points.len())
            .filter(|&i| self.points[i].fold)
            .collect()
    }

    /// Error estimates of every point against order `2N` (`N` = [`SpeedBranch::order`],
    /// the highest where the points' orders differ): the point is corrected onto the
    /// order-`2N` harmonic balance of `hbm` (whose maximum order must be at least `2N`)
    /// along the normal hyperplane of the branch ([`SpeedBranch::lift`]). `None` where
    /// that Newton fails.
    pub fn error_estimates(&self, hbm: &BacklashHbm<'_>) -> Result<Vec<Option<PointError>>> {
        let lifted = self.lift(hbm, 2 * self.order, None, ESTIMATE_TOLERANCE)?;
        self.estimates_against(&lifted)
    }
}

/// Settings of [`continue_speed`].
#[derive(Clone, Debug, PartialEq)]
pub struct SpeedBranchOptions {
    /// Order `N` along the whole branch.
    pub order: usize,
    /// The branch ends where the speed leaves `[min_rpm, max_rpm]`; one of them is the
    /// target `to_rpm`, the other is this far beyond the start (default: the start speed
    /// divided or multiplied by 4), so that the branch may turn back past its start.
    pub beyond_start: f64,
    /// The arclength and Newton settings (`lambda_min`, `lambda_max`, `direction` are set
    /// from the speeds).
    pub continuation: ContinuationOptions,
}

impl Default for SpeedBranchOptions {
    fn default() -> Self {
        SpeedBranchOptions {
            order: 16,
            beyond_start: 4.0,
            continuation: ContinuationOptions {
                step: 0.01,
                max_step: 0.05,
                min_step: 1e-7,
                max_points: 2000,
                tolerance: 1e-10,
                max_iterations: 8,
                max_turn: 0.2,
                ..Default::default()
            },
        }
    }
}

/// Follows the periodic solution of `hbm` from `from_rpm` (the solution Newton reaches
/// there from the linear one; where Newton does not converge, the one the homotopy from
/// the linear model reaches, [`super::solve::homotopy`]) until the speed reaches `to_rpm`, through its folds, at
/// order `options.order`. Every point gets its contact metrics and, when `stability` is
/// given, its multipliers; `progress` sees every accepted point (return `false` to stop).
pub fn continue_speed(
    hbm: &BacklashHbm<'_>,
    from_rpm: f64,
    to_rpm: f64,
    options: &SpeedBranchOptions,
    stability: Option<&mut dyn StabilityOracle>,
    progress: &mut dyn FnMut(&SpeedPoint) -> bool,
) -> Result<SpeedBranch> {
    continue_speed_from(hbm, None, from_rpm, to_rpm, options, stability, progress)
}

/// [`continue_speed`] from the solution Newton reaches at `from_rpm` from `start`
/// (harmonics of the period `ν t_c`, padded or truncated to the order) instead of from
/// the linear solution: a branch found otherwise, e.g. a period-2 orbit (`ν = 2`) seeded
/// by a transient.
pub fn continue_speed_from(
    hbm: &BacklashHbm<'_>,
    start: Option<&Series>,
    from_rpm: f64,
    to_rpm: f64,
    options: &SpeedBranchOptions,
    stability: Option<&mut dyn StabilityOracle>,
    progress: &mut dyn FnMut(&SpeedPoint) -> bool,
) -> Result<SpeedBranch> {
    let mut out = continue_speed_scaled(hbm, start, from_rpm, to_rpm, options, &mut |p, _| {
        progress(p)
    })?;
    if let Some(oracle) = stability {
        out.attach_stability(hbm, oracle);
    }
    Ok(out)
}

/// [`continue_speed_from`] without stability, `progress` also given the branch's
/// deflection scale `δ_s` (m), which its points' tangents are in.
pub(crate) fn continue_speed_scaled(
    hbm: &BacklashHbm<'_>,
    start: Option<&Series>,
    from_rpm: f64,
    to_rpm: f64,
    options: &SpeedBranchOptions,
    progress: &mut dyn FnMut(&SpeedPoint, f64) -> bool,
) -> Result<SpeedBranch> {
    check_speed("continue.from", from_rpm)?;
    check_speed("continue.to", to_rpm)?;
    if from_rpm == to_rpm {
        return Err(Error::invalid(
            "continue.to",
            "must differ from the start speed",
        ));
    }
    let n = options.order;
    if n == 0 || n > hbm.max_order() {
        return Err(Error::invalid(
            "solver.order",
            alloc::format!("order {n} is outside 1..={}", hbm.max_order()),
        ));
    }
    if !(options.beyond_start.is_finite() && options.beyond_start > 1.0) {
        return Err(Error::invalid(
            "continue.beyond_start",
            "must be a finite factor above 1",
        ));
    }
    let model = hbm.model();
    let t_c = model.mesh_period_rpm(from_rpm);
    let start = match start {
        // inside the speed range a resonance leans over, Newton from the linear solution
        // may not converge; the homotopy from the linear model then reaches an orbit
        None => match hbm.solve(n, t_c) {
            Err(e @ Error::Convergence { .. }) => {
                super::solve::homotopy(hbm, n, t_c).map_err(|_| e)?
            }
            found => found?,
        },
        Some(s) => {
            let guess = super::harmonic_balance::resize(&DVector::from_vec(s.to_vec()), n);
            hbm.solve_from(n, t_c, &guess)?
        }
    };
    let s0 = to_series(&start.delta);
    let delta_scale = s0
        .mean
        .abs()
        .max(s0.amplitude(hbm.subharmonic()))
        .max(f64::MIN_POSITIVE);
    let mut problem = SpeedProblem::new(hbm, n, delta_scale, from_rpm);
    let (lo, hi) = if to_rpm > from_rpm {
        (from_rpm / options.beyond_start, to_rpm)
    } else {
        (to_rpm, from_rpm * options.beyond_start)
    };
    let mut copts = options.continuation.clone();
    copts.lambda_min = problem.lambda(lo);
    copts.lambda_max = problem.lambda(hi);
    copts.direction = if to_rpm > from_rpm { 1.0 } else { -1.0 };
    let law = ContactModel::Backlash(*hbm.law());
    let nu = hbm.subharmonic();
    let to_point = |problem: &SpeedProblem<'_, '_>, p: &BranchPoint| -> Result<SpeedPoint> {
        let delta = &p.u * problem.delta_scale;
        let dte = to_series(&delta);
        let rpm = problem.rpm(p.lambda);
        let contact = ContactSummary::of(model, &law, &dte, nu)?;
        Ok(SpeedPoint {
            speed_rpm: rpm,
            mesh_period: model.mesh_period_rpm(rpm),
            dte,
            contact,
            stability: None,
            fold: p.fold,
            drpm_ds: p.dlambda_ds() * rpm / p.lambda,
            tangent: p.tangent.clone(),
        })
    };
    let mut branch_point = None;
    // the points as `progress` saw them, so that each point's contact metrics are
    // computed once
    let mut seen: Vec<SpeedPoint> = Vec::new();
    let mut all_seen = true;
    let branch: Branch = {
        let shadow = SpeedProblem::new(hbm, n, delta_scale, from_rpm);
        let mut last_fold: Option<f64> = None;
        let mut wrapped = |p: &BranchPoint| -> bool {
            if p.fold {
                if let Some(l) = last_fold
                    && (p.lambda - l).abs() <= BRANCH_POINT_TOLERANCE * l
                {
                    branch_point = Some(shadow.rpm(p.lambda));
                    return false;
                }
                last_fold = Some(p.lambda);
            }
            match to_point(&shadow, p) {
                Ok(sp) => {
                    let go = progress(&sp, delta_scale);
                    seen.push(sp);
                    go
                }
                Err(_) => {
                    all_seen = false;
                    true
                }
            }
        };
        continue_branch(
            &mut problem,
            &(start.delta / delta_scale),
            1.0,
            &copts,
            &mut wrapped,
        )?
    };
    let points = if all_seen && seen.len() == branch.points.len() {
        seen
    } else {
        branch
            .points
            .iter()
            .map(|p| to_point(&problem, p))
            .collect::<Result<Vec<_>>>()?
    };
    Ok(SpeedBranch {
        order: n,
        subharmonic: nu,
        points,
        period_doublings: Vec::new(),
        stop: branch.stop,
        branch_point,
        delta_scale,
        rpm_scale: from_rpm,
    })
}

impl SpeedBranch {
    /// Computes every point's stability with `oracle` (a failure leaves it `None`), then
    /// finds the period doublings between consecutive points and refines their speeds
    /// with `hbm` (of this branch's order and `ν`).
    pub fn attach_stability(&mut self, hbm: &BacklashHbm<'_>, oracle: &mut dyn StabilityOracle) {
        let nu = self.subharmonic;
        let orbits: Vec<(&Series, f64)> =
            self.points.iter().map(|p| (&p.dte, p.speed_rpm)).collect();
        let found = oracle.stabilities(&orbits, nu);
        for (p, s) in self.points.iter_mut().zip(found) {
            p.stability = s.ok();
        }
        let mut pds = crossings(&self.points, -1.0);
        for pd in &mut pds {
            let (a, b) = (
                &self.points[pd.after_point],
                &self.points[pd.after_point + 1],
            );
            if let Some(rpm) = refine_crossing(hbm, self.order, a, b, -1.0, oracle) {
                pd.speed_rpm = rpm;
            }
        }
        self.period_doublings = pds;
    }
}

/// `Π_k (z − μ_k)` (real for conjugate pairs): its sign changes where a real multiplier
/// passes through `z`.
fn characteristic(st: &Stability, z: f64) -> f64 {
    let mut p = num_complex::Complex64::new(1.0, 0.0);
    for m in &st.multipliers {
        p *= num_complex::Complex64::new(z, 0.0) - m;
    }
    p.re
}

/// Locates the speed between the points `a` and `b` of a branch where a real multiplier
/// passes through `z`, by the Illinois method on `Π (z − μ_k)` at fixed speeds (each
/// solved by Newton from the interpolated `Δ`). `None` when a solve or a stability fails
/// (e.g. at a fold between the points), so that the caller keeps the interpolation.
fn refine_crossing(
    hbm: &BacklashHbm<'_>,
    n: usize,
    a: &SpeedPoint,
    b: &SpeedPoint,
    z: f64,
    oracle: &mut dyn StabilityOracle,
) -> Option<f64> {
    if a.fold || b.fold {
        return None;
    }
    let nu = hbm.subharmonic();
    let model = hbm.model();
    let (da, db) = (
        DVector::from_vec(a.dte.to_vec()),
        DVector::from_vec(b.dte.to_vec()),
    );
    let (da, db) = (
        super::harmonic_balance::resize(&da, n),
        super::harmonic_balance::resize(&db, n),
    );
    let mut eval = |rpm: f64| -> Option<f64> {
        let f = (rpm - a.speed_rpm) / (b.speed_rpm - a.speed_rpm);
        let guess = &da + (&db - &da) * f;
        let s = hbm.solve_from(n, model.mesh_period_rpm(rpm), &guess).ok()?;
        let st = oracle.stability(&to_series(&s.delta), nu, rpm).ok()?;
        Some(characteristic(&st, z))
    };
    let (mut lo, mut hi) = (a.speed_rpm, b.speed_rpm);
    let (mut flo, mut fhi) = (
        characteristic(a.stability.as_ref()?, z),
        characteristic(b.stability.as_ref()?, z),
    );
    if flo * fhi >= 0.0 {
        return None;
    }
    let mut side = 0i8;
    for _ in 0..60 {
        let mut c = hi - fhi * (hi - lo) / (fhi - flo);
        if (c - lo) * (c - hi) >= 0.0 || c.is_nan() {
            c = 0.5 * (lo + hi);
        }
        let fc = eval(c)?;
        if fc == 0.0 || (hi - lo).abs() <= 1e-10 * c.abs() {
            return Some(c);
        }
        if (fc > 0.0) == (flo > 0.0) {
            lo = c;
            flo = fc;
            if side == -1 {
                fhi *= 0.5;
            }
            side = -1;
        } else {
            hi = c;
            fhi = fc;
            if side == 1 {
                flo *= 0.5;
            }
            side = 1;
        }
    }
    Some(0.5 * (lo + hi))
}

/// Where a real multiplier passes through `z` between consecutive points.
fn crossings(points: &[SpeedPoint], z: f64) -> Vec<Bifurcation> {
    let mut out = Vec::new();
    for (i, w) in points.windows(2).enumerate() {
        let (Some(a), Some(b)) = (&w[0].stability, &w[1].stability) else {
            continue;
        };
        let (pa, pb) = (characteristic(a, z), characteristic(b, z));
        if pa * pb < 0.0 {
            let f = pa / (pa - pb);
            out.push(Bifurcation {
                after_point: i,
                speed_rpm: w[0].speed_rpm + f * (w[1].speed_rpm - w[0].speed_rpm),
            });
        }
    }
    out
}
