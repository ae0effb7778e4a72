//! Pseudo-arclength continuation of a branch of solutions of `R(u, λ) = 0`,
//! `u ∈ Rⁿ`, `λ ∈ R` (docs/model.md §11: a periodic response followed in speed through
//! its folds; the same solver serves harmonic balance and shooting).
//!
//! The branch is parametrised by its arclength `s` in `x = (u, λ)`. From an accepted
//! point `x_k` with unit tangent `t_k` (`R_u t_u + R_λ t_λ = 0`, `|t| = 1`):
//!
//! ```text
//! predictor   x_p = x_k + Δs t_k
//! corrector   R(x) = 0,  t_k · (x − x_p) = 0        (Newton on the bordered system
//!                                                     [R_u R_λ; t_kᵀ], regular at folds)
//! tangent     [R_u R_λ; t_kᵀ] t = [0; 1],  t ← t/|t|  (same orientation as t_k)
//! ```
//!
//! The step `Δs` grows after easy corrections and shrinks after hard or failed ones, or
//! when the tangent turns by more than [`ContinuationOptions::max_turn`]. A fold (turning
//! point in `λ`) is where `dλ/ds = t_λ` changes sign; it is located by a secant/bisection
//! (Illinois) search on `t_λ` along the hyperplanes `t_k · (x − x_k) = σ` and inserted
//! into the branch as a point with `fold = true`.
//!
//! The metric is Euclidean in `(u, λ)`: an implementation of [`ContinuationProblem`]
//! should scale its unknowns and its parameter so that both are of order one (the
//! harmonic balance instance divides `Δ` by a deflection scale and the speed by the
//! start speed).

mod arclength;
mod branch;
mod factor;
pub(crate) mod leading_block;
mod options;

#[cfg(test)]
mod tests;

pub use arclength::{
    continue_branch, correct_fixed, correct_on_hyperplane, correct_on_hyperplane_from_lower,
};
pub use branch::{Branch, BranchPoint, StopReason};
pub use options::ContinuationOptions;

use nalgebra::{DMatrix, DVector};

use crate::error::Result;

/// `R`, `∂R/∂u` and `∂R/∂λ` at one point.
#[derive(Clone, Debug, PartialEq)]
pub struct Linearization {
    /// `R(u, λ)` (length `n`).
    pub residual: DVector<f64>,
    /// `∂R/∂u` (`n × n`).
    pub du: DMatrix<f64>,
    /// `∂R/∂λ` (length `n`).
    pub dlambda: DVector<f64>,
}

/// A problem `R(u, λ) = 0` to continue in `λ`.
///
/// Both methods may fail (return an error) where the problem cannot be evaluated; the
/// continuation then shortens its step. `&mut self` lets an implementation keep caches
/// (the last factorisation, the last switching instants).
pub trait ContinuationProblem {
    /// `n`, the length of `u`.
    fn dim(&self) -> usize;

    /// `R(u, λ)`.
    fn residual(&mut self, u: &DVector<f64>, lambda: f64) -> Result<DVector<f64>>;

    /// `R(u, λ)` with its derivatives.
    fn linearize(&mut self, u: &DVector<f64>, lambda: f64) -> Result<Linearization>;
}
