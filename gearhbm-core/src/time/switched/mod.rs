//! Periodic systems that switch between linear modes on the value of one scalar variable
//! (backlash, dead zones, one-sided springs): events, saltation matrices, the one-period
//! map with its monodromy, and Newton on periodic orbits (docs/model.md §11).
//!
//! A [`SwitchedSystem`] has modes `j = 0..=m`, each a [`PeriodicLinearSystem`]
//! `x′ = A_j(τ) x + f_j(τ)`, and a switching variable
//!
//! ```text
//! v(x, τ) = wᵀx − e(τ)
//! ```
//!
//! with sorted thresholds `θ_1 < … < θ_m`: the system is in mode `j` while
//! `θ_j < v ≤ θ_{j+1}` (`θ_0 = −∞`, `θ_{m+1} = +∞`). Within a mode the existing
//! Gauss–Legendre collocation of [`crate::time`] integrates step by step on the grid of
//! the coefficient breakpoints. After each step the collocation polynomial (dense output,
//! [`GaussLegendre::dense_weights`](super::GaussLegendre::dense_weights)) is scanned for
//! an exit from the mode's interval, including an excursion between samples (a sign
//! change of `dv/dθ`); the crossing is then located to round-off by Newton on the true
//! partial step (`G(θ) = v(x(θ), τ(θ)) − θ_k`, each `G` one Gauss–Legendre step of
//! length `θ`, so of order 2s), and the step restarts there in the new mode.
//!
//! Where the vector field jumps at an event (`f⁻ → f⁺` at state `x*`, time `τ*`) the
//! state is continuous but its sensitivity to the initial state is not: the monodromy
//! gets the saltation matrix ([`saltation`])
//!
//! ```text
//! S = I + (f⁺ − f⁻) nᵀ / (nᵀ f⁻ + ∂g/∂τ),   g = v − θ_k,  n = w,  ∂g/∂τ = −e′(τ*)
//! ```
//!
//! so the monodromy `Φ = ∂x(ν)/∂x(0)` is the product of the step matrices and the
//! saltation matrices in time order.

mod engine;
pub(crate) mod events;
mod flow;
mod orbit;

pub(crate) use engine::Engine;
pub use events::saltation;
pub use flow::{Extremum, SwitchedFlow, SwitchingEvent, switched_flow};
pub(crate) use orbit::orbit_with;
pub use orbit::{OrbitOptions, SwitchedOrbit, switched_periodic_orbit};

use super::PeriodicLinearSystem;
use alloc::vec::Vec;

/// A periodic piecewise-linear system switched by `v(x, τ) = wᵀx − e(τ)` (period 1 in τ).
///
/// Every mode must report the same breakpoints as [`SwitchedSystem::breakpoints`] (the
/// union over modes and `e`), because the integrator builds one step grid for all modes
/// and asks each mode for `sqrt_ends` by segment index of that grid.
pub trait SwitchedSystem {
    /// State dimension `n` (every mode has it).
    fn dim(&self) -> usize;

    /// Sorted thresholds `θ_1 < … < θ_m` of the switching variable; there are `m + 1`
    /// modes. A threshold may be `−∞` (never reached).
    fn thresholds(&self) -> &[f64];

    /// The linear system of mode `j` (`0..=m`).
    fn mode(&self, j: usize) -> &dyn PeriodicLinearSystem;

    /// `w` of `v = wᵀx − e(τ)` (length `n`).
    fn switching_weights(&self) -> &[f64];

    /// `(e(τ), e′(τ))`, smooth between the breakpoints.
    fn switching_offset(&self, tau: f64) -> (f64, f64);

    /// Sorted breakpoints strictly inside (0, 1), the union over every mode and `e`.
    fn breakpoints(&self) -> Vec<f64>;
}

/// The mode at switching-variable value `v`: the number of thresholds strictly below `v`.
pub fn mode_at(thresholds: &[f64], v: f64) -> usize {
    thresholds.iter().filter(|&&t| t < v).count()
}

#[cfg(test)]
mod tests;
