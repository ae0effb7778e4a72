//! FFT plans shared by the per-speed evaluations of a sweep (std only).
//!
//! Planning an FFT costs far more than running one of the sizes a response needs
//! (64–1024 points), and a sweep evaluates thousands of responses at a handful of sizes,
//! so each thread keeps the plans it made, found again by a scan of the few lengths a
//! thread uses (a planner's own cache answers too, but through its recipe and hash
//! lookups, which cost about as much as a transform of 64 points: 3 % of a sweep's time
//! at `N = 5`, measured).
//!
//! Each plan comes from a planner of its own. A [`rustfft::FftPlanner`] builds a new
//! length from the sub-transforms it already holds, so the same length planned after
//! others can be a different algorithm, with different round-off (seen at 1,152 points
//! after 36…576: `tests::a_plan_does_not_depend_on_the_plans_before_it`). With one
//! planner per thread, the loads of a response then depended on which speeds that
//! thread had answered before, and a backlash sweep's bearing columns differed between
//! one and two threads, and from run to run, in the last digits.
//!
//! The transforms run with a scratch buffer the thread keeps ([`run`],
//! [`inverse_in_place`]): `Fft::process` allocates and zeroes a new one at every call,
//! which perf put at 7 % of a one-thread sweep over 500–6,000 rpm (2026-12-24); the
//! sweep then took 1–2 % less time (fastest of 10, six alternating runs: 174.9–186.2
//! against 176.5–189.8 ms), the CSV byte for byte the same.

use std::cell::RefCell;
use std::sync::Arc;

use num_complex::Complex64;
use rustfft::{Fft, FftDirection, FftPlanner};

/// The plans a thread made: (length, direction, plan).
type Plans = Vec<(usize, FftDirection, Arc<dyn Fft<f64>>)>;

std::thread_local! {
    static PLANS: RefCell<Plans> = const { RefCell::new(Vec::new()) };
    /// The scratch of this thread's transforms (grown to the largest needed).
    static SCRATCH: RefCell<Vec<Complex64>> = const { RefCell::new(Vec::new()) };
}

fn plan(m: usize, direction: FftDirection) -> Arc<dyn Fft<f64>> {
    PLANS.with(|p| {
        let mut p = p.borrow_mut();
        if let Some((_, _, f)) = p.iter().find(|(n, d, _)| *n == m && *d == direction) {
            return Arc::clone(f);
        }
        // a fresh planner: the plan, and so the round-off, is a function of the length
        // and the machine alone
        let f = FftPlanner::new().plan_fft(m, direction);
        p.push((m, direction, Arc::clone(&f)));
        f
    })
}

/// The inverse transform `x_j = Σ_k X_k e^{+2πi jk/m}` (unnormalised) of length `m`.
pub(crate) fn inverse(m: usize) -> Arc<dyn Fft<f64>> {
    plan(m, FftDirection::Inverse)
}

/// The forward transform `X_k = Σ_j x_j e^{−2πi jk/m}` (unnormalised) of length `m`.
pub(crate) fn forward(m: usize) -> Arc<dyn Fft<f64>> {
    plan(m, FftDirection::Forward)
}

/// `plan` applied to `buf` in place (its length must be the plan's), with this thread's
/// scratch buffer instead of one allocated per call.
pub(crate) fn run(plan: &dyn Fft<f64>, buf: &mut [Complex64]) {
    SCRATCH.with(|s| {
        // a transform never calls back into this module, so the scratch is free here;
        // should it not be, a buffer of its own does the same work
        match s.try_borrow_mut() {
            Ok(mut scratch) => {
                let need = plan.get_inplace_scratch_len();
                if scratch.len() < need {
                    scratch.resize(need, Complex64::new(0.0, 0.0));
                }
                plan.process_with_scratch(buf, &mut scratch[..need]);
            }
            Err(_) => plan.process(buf),
        }
    })
}

/// [`inverse`] of `buf.len()` points applied to `buf` in place ([`run`]).
pub(crate) fn inverse_in_place(buf: &mut [Complex64]) {
    run(&*inverse(buf.len()), buf);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn transform(l: usize) -> Vec<u64> {
        let mut x: Vec<Complex64> = (0..l)
            .map(|j| Complex64::new(libm::sin(0.37 * j as f64), libm::cos(1.1 * j as f64)))
            .collect();
        inverse_in_place(&mut x);
        x.iter()
            .flat_map(|c| [c.re.to_bits(), c.im.to_bits()])
            .collect()
    }

    /// The same length gives the same transform, bit for bit, on a thread that planned
    /// nothing before and on one that planned its divisors first (with one planner per
    /// thread, 1,152 points after 36, 72, 144, 288, 576 took another algorithm).
    #[test]
    fn a_plan_does_not_depend_on_the_plans_before_it() {
        for (l, before) in [
            (1152, vec![36, 72, 144, 288, 576]),
            (1152, vec![576, 2304]),
            (1152, vec![288, 768, 3456]),
            (768, vec![96, 192, 384]),
        ] {
            let fresh = std::thread::spawn(move || transform(l)).join().unwrap();
            let after = std::thread::spawn(move || {
                for m in before {
                    transform(m);
                    let mut y = vec![Complex64::new(1.0, 0.0); m];
                    run(&*forward(m), &mut y);
                }
                transform(l)
            })
            .join()
            .unwrap();
            assert!(fresh == after, "{l} points");
        }
    }
}
