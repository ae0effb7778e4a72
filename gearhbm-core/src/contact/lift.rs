//! A continued branch carried to a higher harmonic order point by point: every point is
//! corrected onto the order-`M` harmonic balance along the normal hyperplane of the
//! branch it came from, `t · (x − x_N) = 0` (scaled unknowns of [`super::branch`]),
//! which stays regular at the folds where a correction at fixed speed would not. The
//! branch's start, and its end where it reached a speed bound, are corrected at their
//! fixed speed instead, so that the branch still starts and ends at the speeds asked for.
//!
//! The corrections are independent, so they run on all cores, and each one is the same
//! on any thread. They serve twice: as the error estimate of an order-`N` point (the
//! change to order `2N`, [`PointError`]) and, where that estimate fails its tolerance, as
//! the point's order-`2N` counterpart, which replaces it on the branch — a second arclength
//! continuation (serial) is not needed.

use alloc::vec::Vec;
use nalgebra::DVector;

use super::branch::{FOLD_BAND, PointError, SpeedBranch, SpeedPoint, SpeedProblem};
use super::harmonic_balance::{BacklashHbm, resize, to_series};
use super::{ContactModel, ContactSummary};
use crate::continuation::{ContinuationOptions, StopReason, correct_on_hyperplane_from_lower};
use crate::error::{Error, Result};
use crate::series::Series;

/// Newton on the hyperplane stops at a last step below this (relative, scaled
/// unknowns) for an error estimate. Its first step is about the change being estimated
/// (1e-6 and up of the scaled deflection), and quadratic convergence leaves an error of
/// the order of the square of the last step, so the first step usually ends it. On
/// nasa-like-backlash the worst estimate moved by 5.5e-5 of itself against a stop at
/// 1e-7, far inside the factor 2 of [`PointError`].
pub const ESTIMATE_TOLERANCE: f64 = 1e-4;

/// The same for a point that is reported: after a last step below 1e-5 the error left is
/// of the order of its square, about 1e-10 of the scaled deflection (the continuation's
/// own points are converged to a last step of 1e-10).
pub const POINT_TOLERANCE: f64 = 1e-5;

/// A point within this many times its own [`PointError::speed_shift`] (relative speed,
/// which near a fold is the fold speed's estimated error) of a fold gets no
/// [`PointError::fixed_speed`]. With the fold's square-root shape,
/// `rpm − rpm_f ∝ (s − s_f)²`, the first-order slide along the tangent is then within
/// about 1 % of the distance at fixed speed between the orders; nearer, the finer
/// branch may have no point at that speed at all.
const FOLD_EDGE: f64 = 10.0;

/// One point corrected onto order `M`: `u = Δ/δ_s` (`2M + 1` entries) and `λ`.
#[derive(Clone, Debug, PartialEq)]
pub struct Lifted {
    /// Scaled harmonics `Δ/δ_s` at the new order.
    pub u: DVector<f64>,
    /// Scaled speed `λ = rpm/rpm_1`.
    pub lambda: f64,
}

/// The plane a point is corrected on.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Plane<'t> {
    /// Normal to the branch's unit tangent at the point (of the branch's own order,
    /// possibly lower than the order corrected onto).
    Normal(&'t DVector<f64>),
    /// At the point's own speed.
    FixedSpeed,
}

impl SpeedBranch {
    /// The plane point `i` is corrected on: its normal hyperplane, or its fixed speed for
    /// the start and for an end on a speed bound.
    pub(crate) fn plane(&self, i: usize) -> Plane<'_> {
        let end = i + 1 == self.points.len() && matches!(self.stop, StopReason::Bound { .. });
        if i == 0 || end {
            Plane::FixedSpeed
        } else {
            Plane::Normal(&self.points[i].tangent)
        }
    }

    /// Corrects every point onto the order-`m` harmonic balance of `hbm` (whose maximum
    /// order must be at least `m`, with this branch's `ν`) on its plane (module
    /// documentation), Newton stopping at a last relative step below `tolerance`. Newton
    /// starts from the point itself, or from `from[i]` (a previous correction onto the
    /// same order and plane, to refine it). `None` where Newton fails.
    pub fn lift(
        &self,
        hbm: &BacklashHbm<'_>,
        m: usize,
        from: Option<&[Lifted]>,
        tolerance: f64,
    ) -> Result<Vec<Option<Lifted>>> {
        let all: Vec<usize> = (0..self.points.len()).collect();
        self.lift_at(hbm, m, &all, from, tolerance)
    }

    /// [`SpeedBranch::lift`] for the points `indices` only (`from[k]`, when given, is
    /// the start for point `indices[k]`).
    pub(crate) fn lift_at(
        &self,
        hbm: &BacklashHbm<'_>,
        m: usize,
        indices: &[usize],
        from: Option<&[Lifted]>,
        tolerance: f64,
    ) -> Result<Vec<Option<Lifted>>> {
        if m == 0 || hbm.max_order() < m || hbm.subharmonic() != self.subharmonic {
            return Err(Error::invalid(
                "solver.max_order",
                alloc::format!(
                    "correcting an order-{} branch onto order {m} needs a harmonic balance of that order with ν = {}",
                    self.order,
                    self.subharmonic
                ),
            ));
        }
        let dim = 2 * m + 1;
        if from.is_some_and(|f| f.len() != indices.len() || f.iter().any(|l| l.u.len() != dim)) {
            return Err(Error::invalid(
                "continue",
                alloc::format!("one start of {dim} harmonics per point corrected is needed"),
            ));
        }
        if indices.iter().any(|&i| i >= self.points.len()) {
            return Err(Error::invalid(
                "continue",
                "a point index beyond the branch",
            ));
        }
        let lift =
            |problem: &mut SpeedProblem<'_, '_>, (k, &i): (usize, &usize)| -> Option<Lifted> {
                let p = &self.points[i];
                let plane = self.plane(i);
                // the point's own order's block preconditions also the refinement of a
                // previous correction
                let leading = 2 * p.dte.harmonics() + 1;
                match from {
                    Some(f) => lift_point(problem, &f[k].u, f[k].lambda, plane, tolerance, leading),
                    None => {
                        let u = resize(&DVector::from_vec(p.dte.to_vec()), m) / self.delta_scale;
                        let lambda = p.speed_rpm / self.rpm_scale;
                        lift_point(problem, &u, lambda, plane, tolerance, leading)
                    }
                }
            };
        let problem = || SpeedProblem::new(hbm, m, self.delta_scale, self.rpm_scale);
        #[cfg(feature = "std")]
        {
            use rayon::prelude::*;
            Ok(indices
                .par_iter()
                .enumerate()
                .map_init(problem, lift)
                .collect())
        }
        #[cfg(not(feature = "std"))]
        {
            let mut pr = problem();
            Ok(indices
                .iter()
                .enumerate()
                .map(|i| lift(&mut pr, i))
                .collect())
        }
    }

    /// The error estimate of every point against its correction `lifted[i]` (see
    /// [`PointError`]); `None` where the correction failed. An error when `lifted` has
    /// not one entry per point.
    pub fn estimates_against(&self, lifted: &[Option<Lifted>]) -> Result<Vec<Option<PointError>>> {
        self.check_count(lifted.len())?;
        let all: Vec<usize> = (0..self.points.len()).collect();
        self.estimates_at(&all, lifted)
    }

    /// [`SpeedBranch::estimates_against`] for the points `indices` only, `lifted[k]`
    /// being the correction of point `indices[k]`.
    pub(crate) fn estimates_at(
        &self,
        indices: &[usize],
        lifted: &[Option<Lifted>],
    ) -> Result<Vec<Option<PointError>>> {
        self.check_indices(indices, lifted.len())?;
        let nu = self.subharmonic;
        let shift = |i: usize, l: &Lifted| {
            let lambda = self.points[i].speed_rpm / self.rpm_scale;
            2.0 * (l.lambda - lambda).abs() / lambda
        };
        // walk far enough from each fold to see every point within its edge
        let extent = indices
            .iter()
            .zip(lifted)
            .filter_map(|(&i, l)| l.as_ref().map(|l| FOLD_EDGE * shift(i, l)))
            .filter(|x| x.is_finite())
            .fold(FOLD_BAND, f64::max);
        let near = self.near_folds(extent);
        Ok(indices
            .iter()
            .zip(lifted)
            .map(|(&i, l)| {
                let (p, l) = (&self.points[i], l.as_ref()?);
                let fine = to_series(&(&l.u * self.delta_scale));
                let speed_shift = shift(i, l);
                // within a few fold-speed errors of a fold the point may have no
                // counterpart at its speed on the finer branch (it may lie beyond that
                // branch's fold), and the first-order slide along the tangent understates
                // the distance there by up to 2× (the fold's square-root shape)
                let defined = near[i].is_none_or(|d| d > FOLD_EDGE * speed_shift);
                Some(PointError {
                    change: 2.0 * crate::hbm::auto::change_estimate(&p.dte, &fine, nu),
                    speed_shift,
                    fixed_speed: defined
                        .then(|| self.at_own_speed(p, l))
                        .flatten()
                        .map(|s| 2.0 * crate::hbm::auto::change_estimate(&p.dte, &s, nu)),
                    near_fold: near[i].is_some_and(|d| d <= FOLD_BAND),
                })
            })
            .collect())
    }

    /// The correction `l` of point `p` slid back along `p`'s tangent to `p`'s speed
    /// (first order: `u − (Δλ/t_λ) t_u`, the tangent's harmonics beyond `l`'s dropped);
    /// `None` at a fold, where `t_λ` vanishes.
    fn at_own_speed(&self, p: &SpeedPoint, l: &Lifted) -> Option<Series> {
        let dl = l.lambda - p.speed_rpm / self.rpm_scale;
        if dl == 0.0 {
            return Some(to_series(&(&l.u * self.delta_scale)));
        }
        if p.fold {
            return None;
        }
        let k = p.tangent.len().checked_sub(1)?;
        let t_lambda = p.tangent[k];
        if t_lambda == 0.0 {
            return None;
        }
        let rows = k.min(l.u.len());
        let mut u = l.u.clone();
        u.rows_mut(0, rows)
            .axpy(-dl / t_lambda, &p.tangent.rows(0, rows), 1.0);
        Some(to_series(&(u * self.delta_scale)))
    }

    /// Per point: its relative speed distance `|rpm − rpm_f|/rpm_f` from a fold when it
    /// lies within `extent` of it on the arcs next to that fold (walking from the fold
    /// both ways until the speed leaves that distance, so that a distant arc passing the
    /// same speed is not counted), the nearest such fold's where there are several.
    fn near_folds(&self, extent: f64) -> Vec<Option<f64>> {
        let n = self.points.len();
        let mut near: Vec<Option<f64>> = alloc::vec![None; n];
        let distance = |i: usize, f: f64| (self.points[i].speed_rpm - f).abs() / f;
        let mut mark = |i: usize, d: f64| {
            near[i] = Some(near[i].map_or(d, |e| e.min(d)));
        };
        for f in self.folds() {
            let rpm = self.points[f].speed_rpm;
            let within = |&i: &usize| distance(i, rpm) <= extent;
            let before = (0..f).rev().take_while(within);
            let after = (f + 1..n).take_while(within);
            for i in core::iter::once(f).chain(before).chain(after) {
                mark(i, distance(i, rpm));
            }
        }
        near
    }

    fn check_count(&self, n: usize) -> Result<()> {
        if n == self.points.len() {
            Ok(())
        } else {
            Err(Error::invalid(
                "continue",
                alloc::format!("{n} corrections for {} branch points", self.points.len()),
            ))
        }
    }

    fn check_indices(&self, indices: &[usize], n: usize) -> Result<()> {
        if indices.len() != n {
            return Err(Error::invalid(
                "continue",
                alloc::format!("{n} corrections for {} branch points", indices.len()),
            ));
        }
        if indices.iter().any(|&i| i >= self.points.len()) {
            return Err(Error::invalid(
                "continue",
                "a point index beyond the branch",
            ));
        }
        Ok(())
    }

    /// The branch of order `m` whose points are the corrections `lifted` of this one's
    /// (each with its contact metrics under the law of `hbm`, no stability yet; the
    /// folds, tangents — of this branch's order — and end of this branch). `Ok(None)`
    /// when a correction is missing or a point's contact metrics cannot be computed; an
    /// error when `lifted` has not one entry per point.
    pub fn with_lifted(
        &self,
        hbm: &BacklashHbm<'_>,
        m: usize,
        lifted: &[Option<Lifted>],
    ) -> Result<Option<SpeedBranch>> {
        self.check_count(lifted.len())?;
        let mut out = SpeedBranch {
            order: m,
            subharmonic: self.subharmonic,
            points: self.points.clone(),
            period_doublings: Vec::new(),
            stop: self.stop.clone(),
            branch_point: self.branch_point,
            delta_scale: self.delta_scale,
            rpm_scale: self.rpm_scale,
        };
        let all: Vec<usize> = (0..self.points.len()).collect();
        Ok(out.raise_at(hbm, m, &all, lifted)?.then_some(out))
    }

    /// Replaces the points `indices` by their corrections `lifted` onto order `m` (as
    /// [`SpeedBranch::with_lifted`] does for all), so that the branch's points may have
    /// different orders; [`SpeedBranch::order`] becomes the highest. `Ok(false)`, with
    /// the branch unchanged, when a correction is missing or a point's contact metrics
    /// cannot be computed.
    pub(crate) fn raise_at(
        &mut self,
        hbm: &BacklashHbm<'_>,
        m: usize,
        indices: &[usize],
        lifted: &[Option<Lifted>],
    ) -> Result<bool> {
        self.check_indices(indices, lifted.len())?;
        let model = hbm.model();
        let law = ContactModel::Backlash(*hbm.law());
        let point = |(&i, l): (&usize, &Option<Lifted>)| -> Option<SpeedPoint> {
            let (p, l) = (&self.points[i], l.as_ref()?);
            let dte = to_series(&(&l.u * self.delta_scale));
            let rpm = l.lambda * self.rpm_scale;
            let contact = ContactSummary::of(model, &law, &dte, self.subharmonic).ok()?;
            Some(SpeedPoint {
                speed_rpm: rpm,
                mesh_period: model.mesh_period_rpm(rpm),
                dte,
                contact,
                stability: None,
                fold: p.fold,
                drpm_ds: p.drpm_ds,
                tangent: p.tangent.clone(),
            })
        };
        let Some(points) = indices
            .iter()
            .zip(lifted)
            .map(point)
            .collect::<Option<Vec<_>>>()
        else {
            return Ok(false);
        };
        for (&i, p) in indices.iter().zip(points) {
            self.points[i] = p;
        }
        self.order = self.order.max(m);
        Ok(true)
    }
}

/// Newton for one point from `(u, λ)` (order `(problem.dim() − 1)/2`) on `plane` through
/// it, stopping at a last relative step below `tolerance`; `None` where it fails or the
/// inputs do not fit the order. `leading` is the number of harmonics entries `[A_0, A_1,
/// B_1, …]` of the order the point came from: below the order corrected onto, the Newton
/// systems are solved by GMRES preconditioned by that order's block
/// ([`correct_on_hyperplane_from_lower`]; the added harmonics of an order that has begun
/// to converge lie above the natural frequency), with the LU where that fails.
pub(crate) fn lift_point(
    problem: &mut SpeedProblem<'_, '_>,
    u: &DVector<f64>,
    lambda: f64,
    plane: Plane<'_>,
    tolerance: f64,
    leading: usize,
) -> Option<Lifted> {
    use crate::continuation::ContinuationProblem;
    let dim = problem.dim();
    if u.len() != dim {
        return None;
    }
    let mut border = DVector::zeros(dim + 1);
    match plane {
        Plane::FixedSpeed => border[dim] = 1.0,
        Plane::Normal(tangent) => {
            // the tangent's harmonics beyond the order corrected onto are dropped, those
            // it lacks are zero (Δ is [A_0, A_1, B_1, …], so truncation is at the end)
            let k = tangent.len().checked_sub(1).filter(|&k| k > 0)?;
            let rows = k.min(dim);
            border.rows_mut(0, rows).copy_from(&tangent.rows(0, rows));
            border[dim] = tangent[k];
        }
    }
    let opts = ContinuationOptions {
        max_iterations: 12,
        tolerance,
        ..Default::default()
    };
    // with `leading` not below `dim` there is no block to precondition by: the LU
    let (u, lambda, _) =
        correct_on_hyperplane_from_lower(problem, u, lambda, &border, leading, &opts).ok()?;
    Some(Lifted { u, lambda })
}
