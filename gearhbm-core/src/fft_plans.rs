//! FFT plans shared by the per-speed evaluations of a sweep (std only).
//!
//! Planning an FFT costs far more than running one of the sizes a response needs
//! (64–1024 points), and a sweep evaluates thousands of responses at a handful of sizes,
//! so each thread keeps one [`rustfft::FftPlanner`] and the plans it made, found again by
//! a scan of the few lengths a thread uses: the planner's own cache answers too, but
//! through its recipe and hash lookups, which cost about as much as a transform of 64
//! points (3 % of a sweep's time at `N = 5`, measured).

use std::cell::RefCell;
use std::sync::Arc;

use rustfft::{Fft, FftDirection, FftPlanner};

/// A thread's planner and the plans it made: (length, direction, plan).
struct Plans {
    planner: FftPlanner<f64>,
    made: Vec<(usize, FftDirection, Arc<dyn Fft<f64>>)>,
}

std::thread_local! {
    static PLANS: RefCell<Plans> = RefCell::new(Plans {
        planner: FftPlanner::new(),
        made: Vec::new(),
    });
}

fn plan(m: usize, direction: FftDirection) -> Arc<dyn Fft<f64>> {
    PLANS.with(|p| {
        let mut p = p.borrow_mut();
        if let Some((_, _, f)) = p.made.iter().find(|(n, d, _)| *n == m && *d == direction) {
            return Arc::clone(f);
        }
        let f = p.planner.plan_fft(m, direction);
        p.made.push((m, direction, Arc::clone(&f)));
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
