//! Time-domain reference: periodic steady state of a linear periodic ODE by shooting
//! (docs/model.md §7), for a system of any size (the SDOF model and the 6DOF model of
//! section 9 share it).
//!
//! The system is `x'(τ) = A(τ) x + f(τ)`, `x ∈ Rⁿ`, with period 1 in the dimensionless
//! time `τ = t/t_c` (one mesh cycle), smooth between known breakpoints
//! ([`PeriodicLinearSystem`]). It is integrated segment by segment with the s-stage
//! Gauss–Legendre collocation method (order 2s, default s = 8: [`GaussLegendre`]). Over one
//! period `x(1) = Φ x(0) + ψ`, so the periodic solution is `x(0) = (I − Φ)⁻¹ ψ`
//! ([`periodic_steady_state`]); the eigenvalues of Φ are the Floquet multipliers
//! ([`Floquet`]). A second pass gives the Fourier coefficients of chosen outputs to the
//! same order, and [`sample`] gives the states at any τ. [`transient_fft`] is the paper's
//! slower way (from rest through the transient, then a DFT of the last period).

// Dense linear-algebra kernels index several arrays with one loop variable.
#![allow(clippy::needless_range_loop)]

mod error;
mod floquet;
mod gauss;
mod grid;
mod integrate;
mod lu;
mod options;
mod second_order;
mod shooting;
pub mod switched;
mod system;
mod transient;
mod watch;

#[cfg(test)]
mod tests;

pub use error::TimeError;
pub use floquet::Floquet;
pub use gauss::{GaussLegendre, MAX_STAGES};
pub use options::ShootingOptions;
pub use second_order::monodromy_second_order;
pub use shooting::{
    Harmonics, Monodromy, OrbitNodes, PeriodicSolution, monodromy, periodic_steady_state,
    periodic_steady_state_recorded, periodic_steady_state_watched, sample,
};
pub use system::{Output, PeriodicLinearSystem};
pub use transient::{TransientSolution, transient_fft};
pub use watch::{Watch, Watched};
