//! A continued branch carried to a higher harmonic order point by point: every point is
//! corrected onto the order-`M` harmonic balance along the normal hyperplane of the
//! branch it came from, `t · (x − x_N) = 0` (scaled unknowns of [`super::branch`]),
//! which stays regular at the folds where a correction at fixed speed would not. The
//! branch's start, and its end where it reached a speed bound, are corrected at their
//! fixed speed instead, so that the branch still starts and ends at the speeds asked for.
//!
//! The corrections are independent, so they run on all cores, and each one is the same
//! on any thread. They serve twice: as the error estimate of the order-`N` branch
//! (the change to order `2N`, [`SpeedBranch::error_estimates`]) and, where that estimate
//! fails its tolerance, as the order-`2N` branch itself — a second arclength
//! continuation (serial) is not needed.

use alloc::vec::Vec;
use nalgebra::DVector;

use super::branch::{PointError, SpeedBranch, SpeedPoint, SpeedProblem};
use super::harmonic_balance::{BacklashHbm, resize, to_series};
use super::{ContactModel, ContactSummary};
use crate::continuation::{ContinuationOptions, StopReason, correct_on_hyperplane};
use crate::error::{Error, Result};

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

    /// [`SpeedBranch::lift`] for the points `indices` only (`from` still has one entry per
    /// point of the branch).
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
        if from.is_some_and(|f| f.len() != self.points.len() || f.iter().any(|l| l.u.len() != dim))
        {
            return Err(Error::invalid(
                "continue",
                alloc::format!("one start of {dim} harmonics per branch point is needed"),
            ));
        }
        if indices.iter().any(|&i| i >= self.points.len()) {
            return Err(Error::invalid(
                "continue",
                "a point index beyond the branch",
            ));
        }
        let lift = |problem: &mut SpeedProblem<'_, '_>, &i: &usize| -> Option<Lifted> {
            let p = &self.points[i];
            let plane = self.plane(i);
            match from {
                Some(f) => lift_point(problem, &f[i].u, f[i].lambda, plane, tolerance),
                None => {
                    let u = resize(&DVector::from_vec(p.dte.to_vec()), m) / self.delta_scale;
                    let lambda = p.speed_rpm / self.rpm_scale;
                    lift_point(problem, &u, lambda, plane, tolerance)
                }
            }
        };
        let problem = || SpeedProblem::new(hbm, m, self.delta_scale, self.rpm_scale);
        #[cfg(feature = "std")]
        {
            use rayon::prelude::*;
            Ok(indices.par_iter().map_init(problem, lift).collect())
        }
        #[cfg(not(feature = "std"))]
        {
            let mut pr = problem();
            Ok(indices.iter().map(|i| lift(&mut pr, i)).collect())
        }
    }

    /// The error estimate of every point against its correction `lifted[i]` (see
    /// [`PointError`]); `None` where the correction failed. An error when `lifted` has
    /// not one entry per point.
    pub fn estimates_against(&self, lifted: &[Option<Lifted>]) -> Result<Vec<Option<PointError>>> {
        self.check_count(lifted.len())?;
        let nu = self.subharmonic;
        Ok(self
            .points
            .iter()
            .zip(lifted)
            .map(|(p, l)| {
                let l = l.as_ref()?;
                let fine = to_series(&(&l.u * self.delta_scale));
                let lambda = p.speed_rpm / self.rpm_scale;
                Some(PointError {
                    change: 2.0 * crate::hbm::auto::change_estimate(&p.dte, &fine, nu),
                    speed_shift: 2.0 * (l.lambda - lambda).abs() / lambda,
                })
            })
            .collect())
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
        let Some(lifted) = lifted
            .iter()
            .map(Option::as_ref)
            .collect::<Option<Vec<&Lifted>>>()
        else {
            return Ok(None);
        };
        let model = hbm.model();
        let law = ContactModel::Backlash(*hbm.law());
        let point = |(p, l): (&SpeedPoint, &&Lifted)| -> Option<SpeedPoint> {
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
        let Some(points) = self
            .points
            .iter()
            .zip(&lifted)
            .map(point)
            .collect::<Option<Vec<_>>>()
        else {
            return Ok(None);
        };
        Ok(Some(SpeedBranch {
            order: m,
            subharmonic: self.subharmonic,
            points,
            period_doublings: Vec::new(),
            stop: self.stop.clone(),
            branch_point: self.branch_point,
            delta_scale: self.delta_scale,
            rpm_scale: self.rpm_scale,
        }))
    }
}

/// Newton for one point from `(u, λ)` (order `(problem.dim() − 1)/2`) on `plane` through
/// it, stopping at a last relative step below `tolerance`; `None` where it fails or the
/// inputs do not fit the order.
pub(crate) fn lift_point(
    problem: &mut SpeedProblem<'_, '_>,
    u: &DVector<f64>,
    lambda: f64,
    plane: Plane<'_>,
    tolerance: f64,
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
    let (u, lambda, _) = correct_on_hyperplane(problem, u, lambda, &border, &opts).ok()?;
    Some(Lifted { u, lambda })
}
