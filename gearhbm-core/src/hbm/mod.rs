//! Harmonic balance: the Galerkin form (docs/model.md §5) for any order and both
//! coefficient variants, the matrix-DFT collocation form (section 6), and the
//! automatic order.

pub mod auto;
#[cfg(feature = "std")]
mod banded;
#[cfg(feature = "std")]
pub mod collocation;
pub mod exact;
pub mod galerkin;
#[cfg(feature = "std")]
pub mod iterative;
pub mod linsolve;
mod memo;
pub mod operator;
pub mod options;
pub mod projection;

pub use operator::{HarmonicOperator, HarmonicSystem};
pub use options::{Method, Order, SolverOptions, Variant};
