//! The one error type of the run-time library.

use alloc::string::String;

/// Everything the run-time library refuses or cannot compute.
///
/// Variants carry the name of the offending input (a case-file key where there is one)
/// so a front end can report it without guessing.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// An input value is out of its domain; `key` names it, `reason` says what is wrong.
    #[error("{key}: {reason}")]
    Invalid {
        /// The input (case-file key) that is wrong.
        key: String,
        /// What is wrong with it and what is expected instead.
        reason: String,
    },
    /// The harmonic matrix (or another linear system) is singular or too ill-conditioned
    /// for the solution to mean anything.
    #[error(
        "{what} is singular or nearly so (reciprocal condition number {rcond:.3e}): the speed is at or too close to an undamped resonance"
    )]
    Singular {
        /// Which matrix.
        what: String,
        /// Estimated reciprocal 1-norm condition number.
        rcond: f64,
    },
    /// A result is not a finite number although every input was in range: `quantity`
    /// names what overflowed, `reason` why and what to change.
    #[error("{quantity} is not finite: {reason}")]
    Overflow {
        /// The output quantity (e.g. `dte`, `mesh_load[1]`, `xp`).
        quantity: String,
        /// Why, and which input to change.
        reason: String,
    },
    /// An iterative solver (Newton on a nonlinear harmonic balance residual, a
    /// continuation corrector) did not converge; `what` names the solver, `reason` says
    /// how far it got.
    #[error("{what} did not converge: {reason}")]
    Convergence {
        /// Which solver.
        what: String,
        /// What happened (iterations, last residual or step).
        reason: String,
    },
    /// The time-domain reference failed.
    #[error("time-domain reference: {0}")]
    Time(#[from] crate::time::TimeError),
}

/// Shorthand for results of this crate.
pub type Result<T> = core::result::Result<T, Error>;

impl Error {
    /// An [`Error::Invalid`] for input `key`.
    pub fn invalid(key: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::Invalid {
            key: key.into(),
            reason: reason.into(),
        }
    }

    /// An [`Error::Convergence`] of solver `what`.
    pub fn convergence(what: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::Convergence {
            what: what.into(),
            reason: reason.into(),
        }
    }
}
