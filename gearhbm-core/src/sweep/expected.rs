//! How many speeds of a sweep are expected to use each harmonic order: the input of the
//! cost model that decides, per order, between one decomposition and a solve per speed.
//!
//! A given order is used by every speed. The automatic order runs its rule per speed, and
//! where a speed stops is known only once it has run: the sequence of orders starts at
//! the natural-frequency harmonic, which the speed gives, but how many doublings past it
//! the tolerance needs depends on the case (convergence as `N^{-3}` sets in past that
//! harmonic, so the count varies slowly with the speed, away from resonances). So the
//! rule is run first, by direct solves, at [`SAMPLES`] speeds spread geometrically over
//! the sweep's range (the natural-frequency harmonic is inversely proportional to the
//! speed); each speed is then expected to run its own sequence for as many orders as
//! the larger of the counts of the sampled speeds on either side of it took (and at
//! least its first three, the fewest the rule compares). The samples only size the plan:
//! every speed is still solved by the plan itself, so the result depends on the speeds,
//! never on the samples' arithmetic.

use alloc::vec::Vec;

use rayon::prelude::*;

use super::Context;
use crate::error::Result;
use crate::hbm::auto::{natural_harmonic, orders, solve_auto_with};
use crate::hbm::linsolve::solve_checked;
use crate::hbm::{Order, SolverOptions};
use crate::series::Series;

use super::outputs::estimate_functional;

/// Orders a sample solves (dense LUs of at most 129 unknowns, a fraction of a
/// millisecond each); a sample whose rule would go on past them is counted as taking the
/// next order too.
pub const SAMPLED_BELOW: usize = 128;

/// Speeds at which the automatic order is run before the plan is sized.
pub const SAMPLES: usize = 9;

/// Sweeps of fewer speeds than this are sized without samples (each speed expected to
/// take the first three orders of its sequence): the samples would cost a noticeable part
/// of the sweep, whose orders are then mostly solved per speed anyway.
pub const SAMPLE_FROM: usize = 8 * SAMPLES;

/// Every order the options can use: the given one, or powers of two up to the maximum
/// and the maximum.
pub(super) fn possible_orders(options: &SolverOptions) -> Vec<usize> {
    match options.order {
        Order::Given(n) => alloc::vec![n],
        Order::Auto { max_order, .. } => {
            let mut v = Vec::new();
            let mut n = 1;
            while n < max_order {
                v.push(n);
                n *= 2;
            }
            v.push(max_order);
            v
        }
    }
}

/// How many of `speeds` (rpm) are expected to use each order of `ctx.levels`.
pub(super) fn expected_speeds(ctx: &Context<'_>, speeds: &[f64], parallel: bool) -> Vec<usize> {
    let possible: Vec<usize> = ctx.levels.iter().map(|(n, _)| *n).collect();
    let mut count = alloc::vec![0usize; possible.len()];
    let Order::Auto {
        tolerance,
        max_order,
    } = ctx.options.order
    else {
        count.iter_mut().for_each(|c| *c = speeds.len());
        return count;
    };
    // low speeds start their sequence near the natural-frequency harmonic and stop
    // within three orders; the samples are for the speeds whose fourth order is still
    // cheap to solve directly (high speeds start at the lowest order and need more
    // doublings), which keeps the samples a small part of the sweep
    let lists: Vec<Vec<usize>> = speeds
        .iter()
        .map(|&rpm| sequence(ctx, rpm, max_order))
        .collect();
    let cheap: Vec<f64> = speeds
        .iter()
        .zip(&lists)
        .filter(|(_, list)| list.get(3).is_none_or(|&n| n < SAMPLED_BELOW))
        .map(|(&rpm, _)| rpm)
        .collect();
    let samples = if speeds.len() >= SAMPLE_FROM && !cheap.is_empty() {
        sample_speeds(&cheap)
    } else {
        Vec::new()
    };
    let run = |rpm: &f64| orders_taken(ctx, *rpm, tolerance, max_order).ok();
    let taken: Vec<Option<usize>> = if parallel {
        samples.par_iter().map(run).collect()
    } else {
        samples.iter().map(run).collect()
    };
    for (&rpm, list) in speeds.iter().zip(&lists) {
        let used = match samples.first() {
            Some(&low) if rpm >= low => bracket(&samples, &taken, rpm).map_or(3, |k| k.max(3)),
            _ => 3,
        };
        for &n in list.iter().take(used) {
            if let Some(i) = possible.iter().position(|&m| m == n) {
                count[i] += 1;
            }
        }
    }
    count
}

/// The orders the automatic rule tries at `rpm`.
fn sequence(ctx: &Context<'_>, rpm: f64, max_order: usize) -> Vec<usize> {
    let nu = ctx.options.subharmonic;
    let t_c = ctx.model.mesh_period_rpm(rpm);
    let h = natural_harmonic(ctx.model.mean_mesh_stiffness(), ctx.model.m_e, t_c) * nu as f64;
    orders(h, nu, max_order)
}

/// [`SAMPLES`] speeds from the lowest to the highest of `speeds`, in geometric
/// progression (fewer when the speeds are fewer distinct values).
fn sample_speeds(speeds: &[f64]) -> Vec<f64> {
    let lo = speeds.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = speeds.iter().copied().fold(0.0, f64::max);
    if !(lo > 0.0 && hi >= lo) {
        return Vec::new();
    }
    if hi == lo {
        return alloc::vec![lo];
    }
    let ratio = libm::log(hi / lo) / (SAMPLES - 1) as f64;
    (0..SAMPLES)
        .map(|i| match i {
            0 => lo,
            i if i == SAMPLES - 1 => hi,
            i => lo * libm::exp(ratio * i as f64),
        })
        .collect()
}

/// The larger of the counts of orders the samples on either side of `rpm` took (the one
/// sample at or beyond an end of the samples); `None` when neither is known.
fn bracket(samples: &[f64], taken: &[Option<usize>], rpm: f64) -> Option<usize> {
    let above = samples.partition_point(|&s| s < rpm);
    let below = if samples.get(above) == Some(&rpm) {
        above
    } else {
        above.saturating_sub(1)
    };
    let at = |i: usize| taken.get(i).copied().flatten();
    match (at(below), at(above)) {
        (Some(a), Some(b)) => Some(a.max(b)),
        (a, b) => a.or(b),
    }
}

/// How many orders of its sequence the automatic rule takes at `rpm`, each solved
/// directly by a dense LU; where the rule would go on to an order from
/// [`SAMPLED_BELOW`] on, it is counted as taking that order too.
fn orders_taken(ctx: &Context<'_>, rpm: f64, tolerance: f64, max_order: usize) -> Result<usize> {
    let nu = ctx.options.subharmonic;
    let (t_c, w) = ctx.periods(rpm);
    let whole = sequence(ctx, rpm, max_order);
    // the higher orders cost a sweep's worth of the cheap ones: a sample that gets
    // there is taken to use the first of them
    let list: Vec<usize> = whole
        .iter()
        .copied()
        .take_while(|&n| n < SAMPLED_BELOW)
        .collect();
    if list.len() < whole.len() && list.len() < 3 {
        return Ok(list.len() + 1);
    }
    let auto = solve_auto_with(&list, nu, tolerance, |n, _| {
        // the exact series keep the operators of these orders, so the samples share them
        let system = match &ctx.exact {
            Some(ex) => ex.system(n, nu, t_c)?,
            None => ctx.operator(n)?.at(t_c),
        };
        let delta = solve_checked(system.matrix, &system.rhs, "K_h")?;
        Ok(Series::from_slice(
            estimate_functional(n, nu).apply(w, &delta).as_slice(),
        ))
    })?;
    if !auto.converged && list.len() < whole.len() {
        return Ok(list.len() + 1);
    }
    Ok(list
        .iter()
        .position(|&n| n == auto.order)
        .map_or(list.len(), |i| i + 1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_span_the_speeds_geometrically_and_bracket_them() {
        let speeds: Vec<f64> = (0..=100).map(|i| 100.0 + 199.0 * i as f64).collect();
        let s = sample_speeds(&speeds);
        assert_eq!(s.len(), SAMPLES);
        assert_eq!((s[0], s[SAMPLES - 1]), (100.0, 20000.0));
        let q = s[1] / s[0];
        assert!(s.windows(2).all(|w| (w[1] / w[0] - q).abs() < 1e-12 * q));
        assert_eq!(sample_speeds(&[500.0; 3]), [500.0]);
        let taken: Vec<Option<usize>> = (0..SAMPLES).map(|i| Some(2 + i % 3)).collect();
        // between samples 1 (3) and 2 (4): the larger; at a sample, its own
        let mid = 0.5 * (s[1] + s[2]);
        assert_eq!(bracket(&s, &taken, mid), Some(4));
        assert_eq!(bracket(&s, &taken, s[0]), Some(2));
        assert_eq!(bracket(&s, &taken, 10.0), Some(2));
        assert_eq!(bracket(&s, &taken, 5e4), taken[SAMPLES - 1]);
        let mut unknown = alloc::vec![None; SAMPLES];
        assert_eq!(bracket(&s, &unknown, mid), None);
        unknown[2] = Some(5);
        assert_eq!(bracket(&s, &unknown, mid), Some(5));
    }
}
