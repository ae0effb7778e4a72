//! A continued branch carried to a higher harmonic order point by point: every point is
//! corrected onto the order-`M` harmonic balance along the normal hyperplane of the
//! branch it came from, `t · (x − x_N) = 0` (scaled unknowns of [`super::branch`]),
//! which stays regular at the folds where a correction at fixed speed would not.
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
use crate::continuation::{ContinuationOptions, correct_on_hyperplane};
use crate::error::{Error, Result};

/// Newton on the hyperplane stops at a last step below this (relative, scaled
/// unknowns) for an error estimate. Its first step is about the change being estimated
/// (1e-6 and up of the scaled deflection), and quadratic convergence leaves an error of
/// the order of the square of the last step, so the first step usually ends it. On
/// nasa-like-backlash the worst estimate moved by 5.5e-5 of itself against a stop at
/// 1e-7, far inside the factor 2 of [`PointError`].
pub const ESTIMATE_TOLERANCE: f64 = 1e-4;

/// The same for a point that is reported: after a last step below 1e-5 the error is of
/// the order of its square, below the 1e-10 to which the continuation converges its own
/// points.
pub const POINT_TOLERANCE: f64 = 1e-5;

/// One point corrected onto order `M`: `u = Δ/δ_s` (`2M + 1` entries) and `λ`.
#[derive(Clone, Debug, PartialEq)]
pub struct Lifted {
    /// Scaled harmonics `Δ/δ_s` at the new order.
    pub u: DVector<f64>,
    /// Scaled speed `λ = rpm/rpm_1`.
    pub lambda: f64,
}

impl SpeedBranch {
    /// Corrects every point onto the order-`m` harmonic balance of `hbm` (whose maximum
    /// order must be at least `m`, with this branch's `ν`) along the normal hyperplane of
    /// the branch, Newton stopping at a last relative step below `tolerance`. Newton
    /// starts from the point itself, or from `from[i]` (a previous correction onto the
    /// same order and hyperplane, to refine it). `None` where Newton fails.
    pub fn lift(
        &self,
        hbm: &BacklashHbm<'_>,
        m: usize,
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
        if from.is_some_and(|f| f.len() != self.points.len()) {
            return Err(Error::invalid(
                "continue",
                "one start per branch point is needed",
            ));
        }
        let lift = |problem: &mut SpeedProblem<'_, '_>, i: usize| -> Option<Lifted> {
            let p = &self.points[i];
            match from {
                Some(f) => lift_point(problem, &f[i].u, f[i].lambda, &p.tangent, tolerance),
                None => {
                    let u = resize(&DVector::from_vec(p.dte.to_vec()), m) / self.delta_scale;
                    let lambda = p.speed_rpm / self.rpm_scale;
                    lift_point(problem, &u, lambda, &p.tangent, tolerance)
                }
            }
        };
        let problem = || SpeedProblem::new(hbm, m, self.delta_scale, self.rpm_scale);
        #[cfg(feature = "std")]
        {
            use rayon::prelude::*;
            Ok((0..self.points.len())
                .into_par_iter()
                .map_init(problem, lift)
                .collect())
        }
        #[cfg(not(feature = "std"))]
        {
            let mut pr = problem();
            Ok((0..self.points.len()).map(|i| lift(&mut pr, i)).collect())
        }
    }

    /// The error estimate of every point against its correction `lifted[i]` (see
    /// [`PointError`]); `None` where the correction failed.
    pub fn estimates_against(&self, lifted: &[Option<Lifted>]) -> Vec<Option<PointError>> {
        let nu = self.subharmonic;
        self.points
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
            .collect()
    }

    /// The branch of order `m` whose points are the corrections `lifted` of this one's
    /// (each with its contact metrics under the law of `hbm`, no stability yet; the
    /// folds, tangents and end of this branch). `Ok(None)` when a correction is missing.
    pub fn with_lifted(
        &self,
        hbm: &BacklashHbm<'_>,
        m: usize,
        lifted: &[Option<Lifted>],
    ) -> Result<Option<SpeedBranch>> {
        let Some(lifted) = lifted
            .iter()
            .map(Option::as_ref)
            .collect::<Option<Vec<&Lifted>>>()
        else {
            return Ok(None);
        };
        let model = hbm.model();
        let law = ContactModel::Backlash(*hbm.law());
        let point = |(p, l): (&SpeedPoint, &&Lifted)| -> Result<SpeedPoint> {
            let dte = to_series(&(&l.u * self.delta_scale));
            let rpm = l.lambda * self.rpm_scale;
            let contact = ContactSummary::of(model, &law, &dte, self.subharmonic)?;
            Ok(SpeedPoint {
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
        let points = self
            .points
            .iter()
            .zip(&lifted)
            .map(point)
            .collect::<Result<Vec<_>>>()?;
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

/// Newton for one point on the hyperplane through `(u, λ)` (order `problem.dim()`)
/// normal to `tangent` (of that order or lower), stopping at a last relative step below
/// `tolerance`; `None` where it fails.
pub(crate) fn lift_point(
    problem: &mut SpeedProblem<'_, '_>,
    u: &DVector<f64>,
    lambda: f64,
    tangent: &DVector<f64>,
    tolerance: f64,
) -> Option<Lifted> {
    let opts = ContinuationOptions {
        max_iterations: 12,
        tolerance,
        ..Default::default()
    };
    let m = (u.len() - 1) / 2;
    let (u, lambda, _) =
        correct_on_hyperplane(problem, u, lambda, &border(tangent, m), &opts).ok()?;
    Some(Lifted { u, lambda })
}

/// The hyperplane normal of a point for order `m`: the point's unit tangent (of the
/// branch's own order, possibly lower), zero on the harmonics it does not have.
fn border(tangent: &DVector<f64>, m: usize) -> DVector<f64> {
    let k = tangent.len() - 1;
    let rows = k.min(2 * m + 1);
    let mut b = DVector::zeros(2 * m + 2);
    b.rows_mut(0, rows).copy_from(&tangent.rows(0, rows));
    b[2 * m + 1] = tangent[k];
    b
}
