//! Automatic choice of the harmonic order (docs/performance.md "Automatic order").
//!
//! Orders double from a start that the natural frequency sets. With the changes
//! `c_N = max_{n=0..4} |Δ_N(A_n − iB_n) − Δ_{N/2}(A_n − iB_n)| / |δ_1|` of two
//! successive steps, the observed ratio `r = c_{N/2} / c_N` says how fast the solution
//! converges; the error of `Δ_N` is estimated as
//!
//! ```text
//! e_N = c_N / (min(r, R_MAX) − 1)   if 2 < r ≤ R_REGULAR (regular convergence),
//! e_N = AFTER_DROP_FACTOR · c_N      if r > R_REGULAR (a drop),
//! e_N = c_N                          otherwise,
//! ```
//!
//! with `R_MAX` lowered to `R_FIRST_MAX = 3` at the first ratio (three orders solved)
//! where the orders start at their smallest (the first power of two at or above `8ν`);
//! the order stops at the first `N` with `e_N` below the tolerance. With convergence
//! `N^{−p}` the error of `Δ_N` is `c_N / (2^p − 1)`; variant E converges as `N^{−3}`
//! (`r → 8`) once `N` is past the harmonic of the natural frequency, and `R_MAX = 4`
//! (that is, `p ≥ 2` credited at most) keeps `e_N` above the error where `r` is still
//! settling. Before the asymptotic regime (`r ≤ 2`), and at the first change, which has
//! no ratio to go by, the change itself is the estimate. After a drop far faster than it
//! (`r > R_REGULAR = 32`, faster than `N^{−5}`) the error may stall over the next
//! doubling, so that the change understates it: the estimate is three times the change
//! ([`AFTER_DROP_FACTOR`]). A first ratio that compares the order-`8ν` solution, which
//! may not resolve the stiffness steps, is credited at most `p = log₂ 3`. It is an
//! estimate, not a bound: near critical speeds the errors of successive doublings
//! alternate between fast and slow steps, and on 2,070 speeds of generated pairs it fell below the error at 0.39 % of
//! them, by at most 2.9× (at errors of at most 1.65e-5 but one), with every error within
//! the tolerance (docs/performance.md "Automatic order").
//!
//! When the ratio is stable over three steps (`|log₂ r − log₂ r_prev| < 1/2`), the
//! result is Richardson-extrapolated, `Δ_N + (Δ_N − Δ_{N/2})/(r̂ − 1)` with
//! `r̂ = min(r, r_prev, 8)` (`Δ_{N/2}` zero-padded); `e_N` (an estimate for `Δ_N`)
//! stays the reported estimate, an upper bound for the extrapolated value wherever the
//! extrapolation helps, as it did on every case measured.

use alloc::vec::Vec;

use crate::error::Result;
use crate::series::Series;

/// Mesh orders compared by the error estimate: 0..=4.
pub const COMPARED_ORDERS: usize = 4;
/// The smallest first order, in mesh orders. Not 4: an order-4 solution does not resolve
/// the stiffness steps of a pair whose contact ratio lies between 1 and 3 (its error is
/// that of the under-resolved mesh stiffness, often larger than at order 8), so the first
/// observed ratio from a start at 4 (`c_8 / c_16`) was often 20–90 while the next step
/// converged by 1.2–3.5, and the estimate fell below the error (measured on 800 speeds of
/// random pairs, `tests/random/auto_order.py`, docs/performance.md "Automatic order").
pub const MIN_FIRST_ORDER: usize = 8;
/// Largest convergence ratio credited to the error estimate (`p = 2`).
pub const R_MAX: f64 = 4.0;
/// Largest ratio credited at the first observed ratio `c_{2N₀}/c_{4N₀}` where the first
/// order `N₀` is the smallest [`orders`] gives, the first power of two at or above `8ν`
/// (the natural frequency's harmonic below `2N₀`; measured for `ν = 1`): the
/// ratio then compares a solution that may not resolve the stiffness steps (as
/// [`MIN_FIRST_ORDER`] says of order 4). A start set by the natural frequency is past
/// that, and its first ratio is credited as any other. On generated pairs first ratios
/// of 9.8 and 29 were followed by doublings that converged by 2.8 and 2.6, where
/// crediting 4 put the estimate below an error beyond the tolerance (docs/performance.md
/// "Automatic order").
pub const R_FIRST_MAX: f64 = 3.0;
/// Largest observed ratio taken as a sign of regular convergence: far above variant E's
/// asymptotic 8, a ratio says that the order before was not yet converging (a drop as
/// the order passes what the solution needs), not how fast the next doubling will; the
/// change times [`AFTER_DROP_FACTOR`] is then the estimate. On generated pairs a ratio
/// of 20–100 was followed by doublings that converged by 0.8–3 (docs/performance.md
/// "Automatic order").
pub const R_REGULAR: f64 = 32.0;
/// The factor on the change `c_N` that is the estimate after a drop faster than
/// [`R_REGULAR`]: there the order before the drop may have been accurate by chance (its
/// error at a node of the beat between the stiffness jumps' harmonics), so that `c_N`
/// understates the error of `Δ_N` when the error stalls over that doubling. On the 83
/// such doublings with an error above 1e-6 among 2,070 speeds of generated pairs the
/// error was above `c_N` at 13, by up to 2.33 times (all on one profile with a jump
/// inside the contact; at 777 rpm errors 1.7e-4 and 1.2e-4 at `N = 16, 32`, then 1.3e-5
/// at 64); 3 keeps the estimate above every one with a margin of 1.3 (docs/performance.md
/// "A stall after a drop").
pub const AFTER_DROP_FACTOR: f64 = 3.0;
/// Largest ratio used by the Richardson extrapolation (`p = 3`, variant E's rate).
pub const R_EXTRAPOLATION_MAX: f64 = 8.0;
/// Largest difference of `log₂ r` between two steps for the ratio to count as stable.
pub const STABLE_LOG2_RATIO: f64 = 0.5;

/// The result of the automatic order.
#[derive(Clone, Debug, PartialEq)]
pub struct AutoOrder {
    /// `δ` at the order used (Richardson-extrapolated when `extrapolation` is given).
    pub dte: Series,
    /// The order used (the highest tried).
    pub order: usize,
    /// The estimate `e_N` of the relative error of mesh orders 0..4 (module docs).
    pub error_estimate: f64,
    /// The observed ratio `r = c_{N/2}/c_N` at the order used, when three orders were
    /// compared.
    pub observed_ratio: Option<f64>,
    /// When `dte` is the Richardson extrapolation `(1 + f) Δ_N − f Δ_prev`: the previous
    /// order and `f`.
    pub extrapolation: Option<(usize, f64)>,
    /// Whether the estimate fell below the tolerance before the maximum order.
    pub converged: bool,
}

/// Harmonic `t_c f_n` of the natural frequency `f_n = sqrt(k_m/m_e)/(2π)` (Hz) in mesh
/// harmonics at mesh period `t_c` (s).
pub fn natural_harmonic(k_m: f64, m_e: f64, t_c: f64) -> f64 {
    libm::sqrt(k_m / m_e) / core::f64::consts::TAU * t_c
}

/// The smallest first order of [`orders`] (where `max_order` does not lower it): its
/// doubling from [`MIN_FIRST_ORDER`] stops at the first power of two at or above `8ν`.
fn smallest_first_order(nu: usize) -> usize {
    (MIN_FIRST_ORDER * nu.max(1)).next_power_of_two()
}

/// The orders tried for ϑ-harmonic `h = ν t_c f_n` of the natural frequency: powers of
/// two from the first `≥ max(8ν, h/2)` ([`MIN_FIRST_ORDER`]), then `max_order` if not a
/// power of two; the first is lowered so that at least two orders are compared.
pub fn orders(natural_theta_harmonic: f64, nu: usize, max_order: usize) -> Vec<usize> {
    let want = (0.5 * natural_theta_harmonic).max((MIN_FIRST_ORDER * nu.max(1)) as f64);
    let mut first = MIN_FIRST_ORDER;
    while (first as f64) < want && first <= max_order / 4 {
        first *= 2;
    }
    while first > 1 && first * 2 > max_order {
        first /= 2;
    }
    let mut v = Vec::new();
    let mut n = first.max(1);
    while n <= max_order {
        v.push(n);
        n *= 2;
    }
    if v.last() != Some(&max_order) {
        v.push(max_order);
    }
    v
}

/// `max_{n=0..4} |Δ(A_n − iB_n)|` relative to `|δ_1|` of `next` (or `|δ_0|` if `δ_1 = 0`),
/// in mesh orders (ϑ-harmonic `n ν`).
pub fn change_estimate(prev: &Series, next: &Series, nu: usize) -> f64 {
    let mut change: f64 = 0.0;
    for n in 0..=COMPARED_ORDERS {
        let q = n * nu;
        let (a0, b0) = prev.coef(q);
        let (a1, b1) = next.coef(q);
        change = change.max(libm::hypot(a1 - a0, b1 - b0));
    }
    let d1 = next.amplitude(nu);
    let scale = if d1 > 0.0 { d1 } else { next.mean.abs() };
    if scale > 0.0 { change / scale } else { change }
}

/// `(1 + f) Δ_N − f Δ_prev` with `Δ_prev` zero-padded to the harmonics of `Δ_N`: one
/// linear combination of the two solutions, so that every output linear in `Δ` (loads,
/// friction) is the same combination of its values at the two orders.
fn extrapolate(prev: &Series, next: &Series, f: f64) -> Series {
    next.scaled(1.0 + f).add_scaled(-f, prev)
}

/// Runs the rule over `orders` with `solve(n, prev)` giving `δ` at order `n` (`prev`: the
/// one at the order tried before, a start for iterative solvers), for subharmonic index
/// `nu`, until the estimate is below `tolerance`.
pub fn solve_auto_with(
    orders: &[usize],
    nu: usize,
    tolerance: f64,
    mut solve: impl FnMut(usize, Option<&Series>) -> Result<Series>,
) -> Result<AutoOrder> {
    let mut prev: Option<Series> = None;
    let mut change_prev: Option<f64> = None;
    let mut ratio_prev: Option<f64> = None;
    let mut prev_order = 0;
    let at_smallest_start = orders
        .first()
        .is_some_and(|&n| n <= smallest_first_order(nu));
    for &n in orders {
        let dte = solve(n, prev.as_ref())?;
        if let Some(p) = &prev {
            let c = change_estimate(p, &dte, nu);
            let ratio = change_prev.map(|cp| if c > 0.0 { cp / c } else { f64::INFINITY });
            let credit = if ratio_prev.is_none() && at_smallest_start {
                R_FIRST_MAX
            } else {
                R_MAX
            };
            let est = match ratio {
                Some(r) if r > 2.0 && r <= R_REGULAR => c / (r.min(credit) - 1.0),
                Some(r) if r > R_REGULAR => AFTER_DROP_FACTOR * c,
                _ => c,
            };
            let stable = match (ratio, ratio_prev) {
                (Some(r), Some(rp)) if r > 2.0 && rp > 2.0 && r.is_finite() && rp.is_finite() => {
                    (libm::log2(r) - libm::log2(rp)).abs() < STABLE_LOG2_RATIO
                }
                _ => false,
            };
            let converged = est < tolerance;
            if converged || n == *orders.last().unwrap_or(&n) {
                let (dte, extrapolation) = if stable {
                    let r = ratio.unwrap_or(R_EXTRAPOLATION_MAX);
                    let rp = ratio_prev.unwrap_or(R_EXTRAPOLATION_MAX);
                    let f = 1.0 / (r.min(rp).min(R_EXTRAPOLATION_MAX) - 1.0);
                    (extrapolate(p, &dte, f), Some((prev_order, f)))
                } else {
                    (dte, None)
                };
                return Ok(AutoOrder {
                    dte,
                    order: n,
                    error_estimate: est,
                    observed_ratio: ratio,
                    extrapolation,
                    converged,
                });
            }
            ratio_prev = ratio;
            change_prev = Some(c);
        }
        prev = Some(dte);
        prev_order = n;
    }
    // fewer than two orders: nothing compared
    let dte = prev.unwrap_or_else(|| Series::zeros(0));
    Ok(AutoOrder {
        order: dte.harmonics(),
        dte,
        error_estimate: f64::INFINITY,
        observed_ratio: None,
        extrapolation: None,
        converged: false,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orders_start_at_the_natural_harmonic() {
        assert_eq!(orders(0.5, 1, 256), [8, 16, 32, 64, 128, 256]);
        assert_eq!(orders(31.6, 1, 256), [16, 32, 64, 128, 256]);
        assert_eq!(orders(31.6, 1, 100), [16, 32, 64, 100]);
        // a start beyond the maximum still compares two orders
        assert_eq!(orders(1000.0, 1, 16), [8, 16]);
        assert_eq!(orders(0.5, 3, 256), [32, 64, 128, 256]);
        // a maximum below the smallest first order still compares two orders
        assert_eq!(orders(0.5, 1, 8), [4, 8]);
    }

    /// After a drop far faster than `N^{-3}` (ratio 165 > `R_REGULAR`) the next doubling
    /// converges by only 2.5 here, as it did on generated pairs near a critical speed: the
    /// estimate is three times the change, which bounds the error, where crediting the
    /// ratio (`c / 3`) would not.
    #[test]
    fn no_credit_after_a_drop_far_faster_than_regular() {
        let error = |n: usize| match n {
            8 => 1e-2,
            16 => 1e-4,
            _ => 4e-5,
        };
        let at = |n: usize| {
            let mut s = Series::zeros(n);
            s.cos[0] = 1.0 + error(n);
            s
        };
        let a = solve_auto_with(&[8, 16, 32], 1, 1e-9, |n, _| Ok(at(n))).unwrap();
        // relative to |δ_1| of the order-32 solution, as change_estimate takes it
        let change = (error(16) - error(32)) / (1.0 + error(32));
        assert_eq!(a.order, 32);
        assert!(a.observed_ratio.unwrap() > R_REGULAR, "{a:?}");
        assert!(
            (a.error_estimate - AFTER_DROP_FACTOR * change).abs() < 1e-15,
            "{a:?}"
        );
        assert!(a.error_estimate > error(32), "{a:?}");
        assert!(change / (R_MAX - 1.0) < error(32));
    }

    /// The stall measured on a generated pair (a stiffness profile with a jump inside the
    /// contact, at 1,067 rpm): after the drop from order 8 (ratio 61) the error does not
    /// fall from 16 to 32 (5.2e-5, 5.1e-5; 5.3e-6 at 64), and the change (2.2e-5) is less
    /// than half the error at 32. Here in one real harmonic: the error grows from 2.9e-5
    /// to 5.1e-5 by a change of 2.2e-5 after a ratio of 60. Three times the change stays
    /// above the error; the change alone would not.
    #[test]
    fn a_stall_after_a_drop_is_not_taken_for_convergence() {
        let errors = [1.35e-3, 2.9e-5, 5.1e-5];
        let at = model_sequence(errors);
        let a = solve_auto_with(&[8, 16, 32], 1, 1e-9, |n, _| Ok(at(n))).unwrap();
        let change = (errors[2] - errors[1]) / (1.0 + errors[2]);
        assert!(a.observed_ratio.unwrap() > R_REGULAR, "{a:?}");
        assert!(change < errors[2] / 2.0);
        assert!(a.error_estimate > errors[2], "{a:?}");
    }

    /// The errors of `Δ_N` at the orders `8, 16, 32` of a model sequence (mesh order 1
    /// only, `|δ_1| ≈ 1`).
    fn model_sequence(errors: [f64; 3]) -> impl Fn(usize) -> Series {
        move |n: usize| {
            let mut s = Series::zeros(n);
            s.cos[0] = 1.0 + errors[n.trailing_zeros() as usize - 3];
            s
        }
    }

    /// The first ratio (12.9 here) is credited at most 3: the doubling after it converges
    /// by 3.3, which `c / (R_MAX − 1)` would under-state.
    #[test]
    fn the_first_ratio_is_credited_at_most_three() {
        let errors = [4e-3, 4e-4, 1.2e-4];
        let at = model_sequence(errors);
        let a = solve_auto_with(&[8, 16, 32], 1, 1e-9, |n, _| Ok(at(n))).unwrap();
        let change = (errors[1] - errors[2]) / (1.0 + errors[2]);
        let r = a.observed_ratio.unwrap();
        assert!(r > R_MAX && r < R_REGULAR, "{a:?}");
        assert!((a.error_estimate * (R_FIRST_MAX - 1.0) / change - 1.0).abs() < 1e-9);
        assert!(a.error_estimate > errors[2], "{a:?}");
        assert!(change / (R_MAX - 1.0) < errors[2]);
    }

    /// A first ratio from a start set by the natural frequency (16, not the smallest 8)
    /// is credited as any other, at most 4.
    #[test]
    fn a_start_above_the_smallest_is_credited_four() {
        let errors = [4e-3, 4e-4, 1.2e-4];
        let from_8 = model_sequence(errors);
        let at = |n: usize| from_8(n / 2);
        let a = solve_auto_with(&[16, 32, 64], 1, 1e-9, |n, _| Ok(at(n))).unwrap();
        let change = (errors[1] - errors[2]) / (1.0 + errors[2]);
        assert!(
            (a.error_estimate * (R_MAX - 1.0) / change - 1.0).abs() < 1e-9,
            "{a:?}"
        );
        // with ν = 3 the smallest start is 32 (the first power of two at or above 24): its
        // first ratio is capped; harmonic 3 is mesh order 1 there
        let at_nu3 = |n: usize| {
            let mut s = Series::zeros(n);
            s.cos[2] = 1.0 + errors[n.trailing_zeros() as usize - 5];
            s
        };
        let b = solve_auto_with(&[32, 64, 128], 3, 1e-9, |n, _| Ok(at_nu3(n))).unwrap();
        assert!(
            (b.error_estimate * (R_FIRST_MAX - 1.0) / change - 1.0).abs() < 1e-9,
            "{b:?}"
        );
    }

    /// A sequence converging exactly as `N^{-3}` is extrapolated to its limit, and the
    /// estimate bounds the error of `Δ_N`.
    #[test]
    fn estimate_and_extrapolation_on_a_model_sequence() {
        let limit = 1.0;
        let at = |n: usize| {
            let mut s = Series::zeros(n);
            s.cos[0] = 1.0;
            s.cos[1] = limit + 0.5 / (n as f64).powi(3);
            s
        };
        let a = solve_auto_with(&[4, 8, 16, 32, 64], 1, 1e-5, |n, _| Ok(at(n))).unwrap();
        let err = (at(a.order).cos[1] - limit).abs();
        assert!(a.converged && a.error_estimate >= err, "{a:?} err {err}");
        assert!((a.observed_ratio.unwrap() - 8.0).abs() < 1e-9, "{a:?}");
        assert!(
            a.extrapolation.is_some() && (a.dte.cos[1] - limit).abs() < 1e-12,
            "{a:?}"
        );
    }
}
