//! Settings of the pseudo-arclength continuation ([`ContinuationOptions`]).

use alloc::format;

use crate::error::{Error, Result};

/// Step control, stopping rules and Newton settings of [`super::continue_branch`].
///
/// Lengths are in the (scaled) units of `(u, λ)` of the problem.
#[derive(Clone, Debug, PartialEq)]
pub struct ContinuationOptions {
    /// The branch ends where `λ` leaves `[lambda_min, lambda_max]`; the last point is then
    /// corrected onto the bound.
    pub lambda_min: f64,
    /// Upper bound of `λ`.
    pub lambda_max: f64,
    /// Initial direction: the sign of `dλ/ds` at the start (`+1` or `−1`).
    pub direction: f64,
    /// First arclength step `Δs`.
    pub step: f64,
    /// Smallest step; a corrector that fails at this step ends the branch.
    pub min_step: f64,
    /// Largest step.
    pub max_step: f64,
    /// Most points on the branch (start and located folds included).
    pub max_points: usize,
    /// Newton stops when `‖δx‖_∞ ≤ tolerance (1 + ‖x‖_∞)`.
    pub tolerance: f64,
    /// Newton iterations per corrector before the step is shortened.
    pub max_iterations: usize,
    /// Largest angle (rad) between successive tangents; a longer step is retried shorter.
    pub max_turn: f64,
    /// Corrections that converge in at most this many iterations let the step grow by
    /// [`ContinuationOptions::growth`].
    pub easy_iterations: usize,
    /// Step growth factor after an easy correction (shrinking halves the step).
    pub growth: f64,
    /// Whether folds are located and inserted into the branch.
    pub locate_folds: bool,
}

impl Default for ContinuationOptions {
    fn default() -> Self {
        ContinuationOptions {
            lambda_min: f64::NEG_INFINITY,
            lambda_max: f64::INFINITY,
            direction: 1.0,
            step: 1e-2,
            min_step: 1e-8,
            max_step: 0.1,
            max_points: 1000,
            tolerance: 1e-10,
            max_iterations: 8,
            max_turn: 0.3,
            easy_iterations: 3,
            growth: 1.5,
            locate_folds: true,
        }
    }
}

impl ContinuationOptions {
    /// Refuses settings that cannot work, naming the field.
    pub fn validate(&self) -> Result<()> {
        let bad = |key: &str, why: alloc::string::String| Err(Error::invalid(key, why));
        if self.lambda_min.is_nan()
            || self.lambda_max.is_nan()
            || self.lambda_min >= self.lambda_max
        {
            return bad(
                "continuation.lambda",
                format!(
                    "the interval [{}, {}] is empty",
                    self.lambda_min, self.lambda_max
                ),
            );
        }
        if !(self.direction == 1.0 || self.direction == -1.0) {
            return bad(
                "continuation.direction",
                format!("must be +1 or -1, got {}", self.direction),
            );
        }
        let positive = |v: f64| v.is_finite() && v > 0.0;
        if !(positive(self.min_step)
            && positive(self.max_step)
            && positive(self.step)
            && self.min_step <= self.step
            && self.step <= self.max_step)
        {
            return bad(
                "continuation.step",
                format!(
                    "need 0 < min_step <= step <= max_step, got {} <= {} <= {}",
                    self.min_step, self.step, self.max_step
                ),
            );
        }
        if self.max_points < 2 {
            return bad(
                "continuation.max_points",
                format!("must be at least 2, got {}", self.max_points),
            );
        }
        if !positive(self.tolerance) {
            return bad(
                "continuation.tolerance",
                format!("must be positive, got {}", self.tolerance),
            );
        }
        if self.max_iterations == 0 {
            return bad("continuation.max_iterations", "must be at least 1".into());
        }
        if !(positive(self.max_turn) && self.max_turn < core::f64::consts::PI) {
            return bad(
                "continuation.max_turn",
                format!("must be in (0, π), got {}", self.max_turn),
            );
        }
        if !(self.growth.is_finite() && self.growth >= 1.0) {
            return bad(
                "continuation.growth",
                format!("must be at least 1, got {}", self.growth),
            );
        }
        Ok(())
    }
}
