//! The automatic order of a continued branch (docs/contact.md, "Continuation in speed"),
//! point by point: every point starts at order 16, and a point whose error estimate
//! against twice its order ([`PointError::bound`]) is not below the tolerance is raised to
//! that order, until every point's is.
//!
//! Only the first order is continued by arclength (serial, the branch's adaptive
//! steps, folds and end). A raised point is its correction onto the higher order
//! ([`SpeedBranch::lift`], all cores): the corrections that estimate the error of an
//! order-`N` point are, converged further (at the first order they are converged from the
//! start), its order-`2N` counterpart, whose own estimate comes from order `4N`. Where a
//! correction fails, the whole branch is continued afresh at the next order instead.

use super::Backlash;
use super::branch::{
    PointError, SpeedBranch, SpeedBranchOptions, SpeedPoint, StabilityOracle, continue_speed_from,
    continue_speed_scaled,
};
use super::harmonic_balance::BacklashHbm;
use super::lift::{ESTIMATE_TOLERANCE, Lifted, POINT_TOLERANCE};
use crate::continuation::StopReason;
use crate::error::{Error, Result};
use crate::model::GearModel;
use crate::series::Series;
use crate::side_by_side::both;
use alloc::vec::Vec;

/// The first order of the automatic order.
pub const FIRST_ORDER: usize = 16;

/// A branch at the automatic order with its per-point error estimates.
#[derive(Clone, Debug, PartialEq)]
pub struct AutoBranch {
    /// The branch, each point at the order it was accepted at (or raised to last).
    pub branch: SpeedBranch,
    /// Per point: the estimate against twice its own order (see [`PointError`]).
    pub estimates: Vec<Option<PointError>>,
    /// Whether every point's [`PointError::bound`] is below the tolerance; `false` when
    /// the maximum order was reached first.
    pub converged: bool,
}

impl AutoBranch {
    /// The branch's error estimate: the largest [`PointError::bound`] of every point
    /// (infinite where a point has none).
    pub fn worst_estimate(&self) -> f64 {
        worst(&self.estimates)
    }
}

/// The largest [`PointError::bound`] (infinite where a point has no estimate).
fn worst(estimates: &[Option<PointError>]) -> f64 {
    estimates
        .iter()
        .map(|e| e.map_or(f64::INFINITY, |e| e.bound()))
        .fold(0.0, f64::max)
}

/// [`continue_speed_from`] at the automatic order: the branch with each point at
/// `N = 16, 32, …` (while `4N ≤ max_order` allows raising it) until every point's
/// [`PointError::bound`] against order `2N` — the
/// change of the mesh orders 0..4 relative to `|δ₁|` across the branch and at the
/// point's speed (outside the fold band), and the relative speed shift, which is the
/// fold-speed error at a fold — is below `tolerance`. The order-16 branch is
/// continued, and a point is raised by its correction onto the higher order (module
/// documentation); [`SpeedBranch::order`] is then the highest order of its points.
/// Stability (when asked for) is computed for the accepted branch only; `progress` sees the points of every continued branch, and when it stops one, that
/// branch is reported with its estimates as it is (`converged` then says whether they
/// are within the tolerance).
#[allow(clippy::too_many_arguments)]
pub fn continue_speed_auto(
    model: &GearModel,
    law: Backlash,
    nu: usize,
    start: Option<&Series>,
    from_rpm: f64,
    to_rpm: f64,
    tolerance: f64,
    max_order: usize,
    options: &SpeedBranchOptions,
    stability: Option<&mut dyn StabilityOracle>,
    progress: &mut dyn FnMut(&SpeedPoint) -> bool,
) -> Result<AutoBranch> {
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(Error::invalid(
            "solver.tolerance",
            "must be a positive finite number",
        ));
    }
    if max_order < 2 * FIRST_ORDER {
        return Err(Error::invalid(
            "solver.max_order",
            "the automatic order of a branch compares N = 16 with 32: at least 32",
        ));
    }
    let opts_at = |n: usize| SpeedBranchOptions {
        order: n,
        ..options.clone()
    };
    let mut n = FIRST_ORDER;
    let prepare = |n: usize| BacklashHbm::new(model, law, n, nu);
    let (hbm, fine) = both(|| prepare(n), || prepare(2 * n));
    let (mut hbm, mut fine) = (hbm?, fine?);
    // the first order's branch, its points corrected onto twice the order (tight:
    // they are that order's points wherever the first order is not accepted) as they come
    let (mut branch, lifted) =
        continue_and_lift(&hbm, &fine, start, from_rpm, to_rpm, &opts_at(n), progress)?;
    let mut estimates = branch.estimates_against(&lifted)?;
    // the points still above the tolerance (all of them at order `n`) and their
    // corrections onto `2n`, tight at the first order and loose after it
    let all = (0..branch.points.len()).collect();
    let (mut active, mut lifted) = failing(&estimates, tolerance, all, lifted);
    // a branch whose continuation `progress` stopped is reported as it is (it asked for
    // no more work), and so is the last order's
    let cancelled =
        |b: &SpeedBranch| matches!(b.stop, StopReason::Cancelled) && b.branch_point.is_none();
    while !active.is_empty() && !cancelled(&branch) && 4 * n <= max_order {
        let m = 2 * n;
        // the next order's harmonic balance is needed whatever the raise gives: prepared
        // beside it
        let raise = || -> Result<bool> {
            if lifted.iter().any(Option::is_none) {
                Ok(false)
            } else if n == FIRST_ORDER {
                branch.raise_at(&fine, m, &active, &lifted)
            } else {
                let from: Vec<Lifted> = lifted.into_iter().flatten().collect();
                let refined = branch.lift_at(&fine, m, &active, Some(&from), POINT_TOLERANCE)?;
                branch.raise_at(&fine, m, &active, &refined)
            }
        };
        let (raised, next) = both(raise, || prepare(2 * m));
        if !raised? {
            // a correction failed: the whole branch is continued afresh at order m
            branch =
                continue_speed_from(&fine, start, from_rpm, to_rpm, &opts_at(m), None, progress)?;
            active = (0..branch.points.len()).collect();
            estimates = alloc::vec![None; branch.points.len()];
        }
        hbm = fine;
        n = m;
        fine = next?;
        let lifts = branch.lift_at(&fine, 2 * n, &active, None, ESTIMATE_TOLERANCE)?;
        for (e, &i) in branch
            .estimates_at(&active, &lifts)?
            .into_iter()
            .zip(&active)
        {
            estimates[i] = e;
        }
        (active, lifted) = failing(&estimates, tolerance, active, lifts);
    }
    if let Some(oracle) = stability {
        branch.attach_stability(&hbm, oracle);
    }
    let converged = worst(&estimates) < tolerance;
    Ok(AutoBranch {
        branch,
        estimates,
        converged,
    })
}

/// Of the points `indices` and their corrections `lifted` (one each), those whose
/// estimate is missing or whose [`PointError::bound`] (never NaN: infinite where a part
/// is not finite) is not below `tolerance`.
fn failing(
    estimates: &[Option<PointError>],
    tolerance: f64,
    indices: Vec<usize>,
    lifted: Vec<Option<Lifted>>,
) -> (Vec<usize>, Vec<Option<Lifted>>) {
    indices
        .into_iter()
        .zip(lifted)
        .filter(|&(i, _)| estimates[i].is_none_or(|e| e.bound() >= tolerance))
        .unzip()
}

/// [`continue_speed_from`] at order `N = options.order` computed as the order-`N/2`
/// branch (continued by arclength) carried up to order `N` point by point, the
/// corrections running on the other cores while the continuation goes on (module
/// documentation): the same branch — every point a converged order-`N` solution, its
/// start and its end on the target speed at their speeds — for about the cost of the
/// order-`N/2` continuation on a 2-core machine. A fold is the order-`N/2` fold
/// corrected on its hyperplane, so its speed is the order-`N` fold speed to second order
/// in the change of the branch between the orders. Below `N = 32` (an order-16 start),
/// for odd `N`, or where a correction fails, it is [`continue_speed_from`] at order `N`.
/// `hbm` must reach order `N`.
pub fn continue_speed_lifted(
    hbm: &BacklashHbm<'_>,
    start: Option<&Series>,
    from_rpm: f64,
    to_rpm: f64,
    options: &SpeedBranchOptions,
    stability: Option<&mut dyn StabilityOracle>,
    progress: &mut dyn FnMut(&SpeedPoint) -> bool,
) -> Result<SpeedBranch> {
    let n = options.order;
    if n < 2 * FIRST_ORDER || !n.is_multiple_of(2) || n > hbm.max_order() {
        return continue_speed_from(hbm, start, from_rpm, to_rpm, options, stability, progress);
    }
    let coarse = BacklashHbm::new(hbm.model(), *hbm.law(), n / 2, hbm.subharmonic())?;
    let half = SpeedBranchOptions {
        order: n / 2,
        ..options.clone()
    };
    let (branch, lifted) =
        continue_and_lift(&coarse, hbm, start, from_rpm, to_rpm, &half, progress)?;
    let mut out = match branch.with_lifted(hbm, n, &lifted)? {
        Some(b) => b,
        None => {
            return continue_speed_from(hbm, start, from_rpm, to_rpm, options, stability, progress);
        }
    };
    if let Some(oracle) = stability {
        out.attach_stability(hbm, oracle);
    }
    Ok(out)
}

/// The branch at order `n` by [`continue_speed_scaled`] from `hbm`, and each of its
/// points corrected onto order `2n` of `fine` to [`POINT_TOLERANCE`], as
/// [`SpeedBranch::lift`] does it. With `std`, each point's correction is started on the
/// pool as soon as the (serial) continuation accepts the point; the end's, which is on a
/// fixed speed only if the branch ends on a speed bound, and any point `progress` did not
/// see, are done afterwards. Each is the same whichever thread runs it.
pub(crate) fn continue_and_lift(
    hbm: &BacklashHbm<'_>,
    fine: &BacklashHbm<'_>,
    start: Option<&Series>,
    from_rpm: f64,
    to_rpm: f64,
    options: &SpeedBranchOptions,
    progress: &mut dyn FnMut(&SpeedPoint) -> bool,
) -> Result<(SpeedBranch, Vec<Option<Lifted>>)> {
    let m = 2 * options.order;
    #[cfg(feature = "std")]
    {
        use super::branch::SpeedProblem;
        use super::harmonic_balance::resize;
        use super::lift::{Plane, lift_point};
        use nalgebra::DVector;
        use std::sync::Mutex;
        // (speed, deflection) of the point each correction came from, to match them to
        // the branch's points
        let early: Mutex<Vec<(f64, Series, Option<Lifted>)>> = Mutex::new(Vec::new());
        let mut seen = 0usize;
        let branch = rayon::in_place_scope(|s| {
            continue_speed_scaled(hbm, start, from_rpm, to_rpm, options, &mut |p, ds| {
                // the branch's speed scale is its start speed
                let u = resize(&DVector::from_vec(p.dte.to_vec()), m) / ds;
                let lambda = p.speed_rpm / from_rpm;
                // the first point seen is the start (a point whose metrics fail ends the
                // continuation with an error), corrected at its fixed speed
                let tangent = (seen > 0).then(|| p.tangent.clone());
                seen += 1;
                let (rpm, dte) = (p.speed_rpm, p.dte.clone());
                let leading = 2 * dte.harmonics() + 1;
                let early = &early;
                s.spawn(move |_| {
                    let mut problem = SpeedProblem::new(fine, m, ds, from_rpm);
                    let plane = tangent.as_ref().map_or(Plane::FixedSpeed, Plane::Normal);
                    let l = lift_point(&mut problem, &u, lambda, plane, POINT_TOLERANCE, leading);
                    if let Ok(mut e) = early.lock() {
                        e.push((rpm, dte, l));
                    }
                });
                progress(p)
            })
        })?;
        let mut early = early.into_inner().unwrap_or_default();
        // the tasks finish in any order; the branch's points are in order
        let mut lifted: Vec<Option<Option<Lifted>>> = branch
            .points
            .iter()
            .map(|p| {
                let k = early
                    .iter()
                    .position(|(rpm, dte, _)| *rpm == p.speed_rpm && *dte == p.dte)?;
                Some(early.swap_remove(k).2)
            })
            .collect();
        let last = branch.points.len().saturating_sub(1);
        if matches!(branch.plane(last), Plane::FixedSpeed)
            && let Some(l) = lifted.last_mut()
        {
            *l = None;
        }
        let missing: Vec<usize> = (0..lifted.len()).filter(|&i| lifted[i].is_none()).collect();
        let redone = branch.lift_at(fine, m, &missing, None, POINT_TOLERANCE)?;
        for (i, l) in missing.into_iter().zip(redone) {
            lifted[i] = Some(l);
        }
        let lifted = lifted.into_iter().map(Option::flatten).collect();
        Ok((branch, lifted))
    }
    #[cfg(not(feature = "std"))]
    {
        let branch = continue_speed_scaled(hbm, start, from_rpm, to_rpm, options, &mut |p, _| {
            progress(p)
        })?;
        let lifted = branch.lift(fine, m, None, POINT_TOLERANCE)?;
        Ok((branch, lifted))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::ContactDamping;

    /// A branch whose `progress` asked to stop is reported at the order it was stopped
    /// at, with the estimates of its points, instead of being carried to the orders the
    /// tolerance would need.
    #[test]
    fn a_stopped_branch_is_reported_as_it_is() {
        let m = crate::contact::tests::nasa();
        let law = Backlash::new(1e-4, ContactDamping::Contact).unwrap();
        let mut seen = 0;
        let a = continue_speed_auto(
            &m,
            law,
            1,
            None,
            17000.0,
            18000.0,
            1e-12,
            256,
            &SpeedBranchOptions::default(),
            None,
            &mut |_| {
                seen += 1;
                seen < 3
            },
        )
        .unwrap();
        assert_eq!(seen, 3);
        assert_eq!((a.branch.order, a.branch.points.len()), (FIRST_ORDER, 3));
        assert_eq!(a.branch.stop, StopReason::Cancelled);
        assert_eq!(a.estimates.len(), 3);
        assert!(a.estimates.iter().all(Option::is_some) && !a.converged);
    }

    /// The corrections started while the continuation runs are those of the branch's
    /// points corrected afterwards, bit for bit, with one thread or two.
    #[cfg(feature = "std")]
    #[test]
    fn corrections_during_the_continuation_are_those_after_it() {
        let m = crate::contact::tests::nasa();
        let (hbm, fine, opts) = crate::contact::tests::orders_8_and_16(&m);
        let mut seen = 0;
        let run = |threads: usize, seen: &mut usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| {
                continue_and_lift(&hbm, &fine, None, 17000.0, 18000.0, &opts, &mut |_| {
                    *seen += 1;
                    true
                })
                .unwrap()
            })
        };
        let (b, lifted) = run(2, &mut seen);
        assert_eq!(seen, b.points.len());
        assert!(lifted.iter().all(Option::is_some));
        assert_eq!(lifted, b.lift(&fine, 16, None, POINT_TOLERANCE).unwrap());
        assert_eq!(run(1, &mut seen), (b, lifted));
    }
}
