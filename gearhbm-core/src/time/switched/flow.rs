//! The flow of a switched system over whole periods from a given state
//! ([`switched_flow`]): end state, monodromy with saltation, events, time per mode,
//! harmonics of chosen outputs and the minimum of the switching variable.

use super::super::shooting::{Harmonics, output_weights};
use super::super::{Output, ShootingOptions, TimeError};
use super::{Engine, SwitchedSystem};
use alloc::vec::Vec;
use nalgebra::{DMatrix, DVector};

/// One mode switch on a trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwitchingEvent {
    /// Time of the switch, `τ ∈ [0, ν)` measured from the start of the flow.
    pub tau: f64,
    /// Mode before.
    pub from: usize,
    /// Mode after.
    pub to: usize,
    /// `dv/dτ` at the switch (the crossing rate of the switching variable).
    pub rate: f64,
}

/// Where a scalar takes its extreme value on a trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extremum {
    /// `τ ∈ [0, ν]` from the start of the flow.
    pub tau: f64,
    /// The value.
    pub value: f64,
}

/// The flow of a [`SwitchedSystem`] over `ν` periods from `x(0)`.
#[derive(Debug, Clone, PartialEq)]
pub struct SwitchedFlow {
    /// Number of periods `ν` integrated.
    pub periods: usize,
    /// `x(ν)`.
    pub x_end: DVector<f64>,
    /// `Φ = ∂x(ν)/∂x(0)`: the step matrices and the saltation matrices of every event in
    /// time order (the monodromy matrix when `x(0)` is on a periodic orbit).
    pub phi: DMatrix<f64>,
    /// Every mode switch in time order.
    pub events: Vec<SwitchingEvent>,
    /// Time spent in each mode (sums to `ν`).
    pub mode_time: Vec<f64>,
    /// Fourier coefficients of each output over `[0, ν)`, in harmonics of the
    /// fundamental `1/ν`: `v(τ) = A_0 + Σ_q (A_q cos(2πqτ/ν) + B_q sin(2πqτ/ν))`,
    /// `q = 0..=H`. Gauss–Legendre quadrature on every (sub)step between events, so of
    /// order 2s although `v″` jumps at the events.
    pub harmonics: Vec<Harmonics>,
    /// Minimum of the switching variable `v = wᵀx − e(τ)` over the flow, located on the
    /// collocation polynomial and evaluated by a full-order partial step.
    pub min_switching: Extremum,
    /// Runge–Kutta steps taken, partial steps at events included.
    pub steps: usize,
}

/// The flow of `sys` over `periods` periods from `x0`, with events and saltation
/// matrices (see the module documentation), harmonics of `outputs` up to
/// `opts.harmonics` of the fundamental `1/periods`.
pub fn switched_flow<S: SwitchedSystem + ?Sized>(
    sys: &S,
    opts: &ShootingOptions,
    x0: &DVector<f64>,
    periods: usize,
    outputs: &[Output],
) -> Result<SwitchedFlow, TimeError> {
    let weights = output_weights(outputs, sys.dim())?;
    let mut engine = Engine::new(sys, opts)?;
    engine.run(x0.as_slice(), periods, &weights, opts.harmonics)
}
