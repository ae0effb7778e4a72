//! Errors of the time-domain solver ([`TimeError`]).

use num_complex::Complex;

/// Everything that can go wrong in the shooting / transient solvers of [`crate::time`].
///
/// Bad input never panics: it comes back as one of these variants. The crate-wide error
/// enum wraps this type.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TimeError {
    /// The system reported `dim() == 0`, or a vector/matrix handed in (or resized by
    /// [`PeriodicLinearSystem::eval`](super::PeriodicLinearSystem::eval)) has the wrong size.
    #[error("dimension mismatch in {what}: expected {expected}, got {got}")]
    Dimension {
        /// Which object had the wrong size.
        what: &'static str,
        /// The size that was expected.
        expected: usize,
        /// The size that was found.
        got: usize,
    },
    /// The breakpoints are not finite, not strictly increasing, or not strictly inside (0, 1).
    #[error(
        "breakpoint {index} = {value} is invalid (breakpoints must be finite, strictly increasing and strictly inside (0, 1))"
    )]
    Breakpoints {
        /// Position in the list returned by `breakpoints()`.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// `eval` returned a NaN or infinite entry of `A(τ)` or `f(τ)`.
    #[error("non-finite coefficient A(τ) or f(τ) at τ = {tau}")]
    NonFinite {
        /// Dimensionless time of the evaluation.
        tau: f64,
    },
    /// An option is out of range (stages 0 or too many, a non-positive step scale, …).
    #[error("invalid option `{name}`: {reason}")]
    InvalidOption {
        /// Field name of the option.
        name: &'static str,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// A sample time lies outside the period `[0, 1]` or is not finite.
    #[error("sample time τ = {tau} is outside [0, 1]")]
    SampleTime {
        /// The offending τ.
        tau: f64,
    },
    /// The step rule asks for more steps per period than `max_steps` allows.
    #[error("the step rule needs {needed} steps per period, more than max_steps = {max}")]
    TooManySteps {
        /// Steps the rule asked for.
        needed: usize,
        /// The limit.
        max: usize,
    },
    /// The implicit Runge–Kutta stage system is singular (a step far too large for a very
    /// stiff or growing system).
    #[error("singular Runge-Kutta stage system in the step starting at τ = {tau}")]
    SingularStage {
        /// Start of the failing step.
        tau: f64,
    },
    /// `I − Φ` is singular: a Floquet multiplier equals 1 (to round-off), so there is no
    /// unique periodic solution (resonance with the period, or an undamped free mode).
    #[error(
        "I - Phi is singular: Floquet multiplier {multiplier} is equal to 1 (no unique periodic solution)"
    )]
    SingularMonodromy {
        /// The multiplier closest to 1.
        multiplier: Complex<f64>,
    },
    /// The eigenvalue iteration for the Floquet multipliers did not converge.
    #[error("the eigenvalues of the monodromy matrix (Floquet multipliers) did not converge")]
    Eigenvalues,
    /// A switched system changed mode more often within one integration step than
    /// allowed (chattering on a switching surface, or a sliding motion along it, which
    /// the event-driven integrator does not model).
    #[error(
        "more than {max} switching events within one step at tau = {tau} (chattering on the switching surface)"
    )]
    TooManyEvents {
        /// Time of the last event.
        tau: f64,
        /// The limit.
        max: usize,
    },
    /// A trajectory reached a switching surface with zero normal velocity, where the
    /// saltation matrix is not defined.
    #[error("the trajectory touches the switching surface tangentially at tau = {tau}")]
    Tangency {
        /// Time of the event.
        tau: f64,
    },
    /// Newton on the periodic orbit of a switched system did not converge.
    #[error(
        "Newton on the periodic orbit did not converge in {iterations} iterations (relative residual {residual:.3e})"
    )]
    NoConvergence {
        /// Iterations done.
        iterations: usize,
        /// Last `‖x(ν) − x(0)‖∞ / ‖x(0)‖∞`.
        residual: f64,
    },
}
