//! FFT plans shared by the per-speed evaluations of a sweep (std only).
//!
//! Planning an FFT costs far more than running one of the sizes a response needs
//! (64–1024 points), and a sweep evaluates thousands of responses at a handful of sizes,
//! so each thread keeps one [`rustfft::FftPlanner`], whose plans it caches by length.

use std::cell::RefCell;
use std::sync::Arc;

use rustfft::{Fft, FftPlanner};

std::thread_local! {
    static PLANNER: RefCell<FftPlanner<f64>> = RefCell::new(FftPlanner::new());
}

/// The inverse transform `x_j = Σ_k X_k e^{+2πi jk/m}` (unnormalised) of length `m`.
pub(crate) fn inverse(m: usize) -> Arc<dyn Fft<f64>> {
    PLANNER.with(|p| p.borrow_mut().plan_fft_inverse(m))
}

/// The forward transform `X_k = Σ_j x_j e^{−2πi jk/m}` (unnormalised) of length `m`.
pub(crate) fn forward(m: usize) -> Arc<dyn Fft<f64>> {
    PLANNER.with(|p| p.borrow_mut().plan_fft_forward(m))
}
