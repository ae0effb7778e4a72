//! Periodic orbits of the backlash model and their monodromy: the results of
//! [`BacklashReference::orbit`] and [`BacklashReference::monodromy`].

use alloc::vec::Vec;
use core::f64::consts::TAU;
use nalgebra::DVector;

use super::{BacklashReference, BacklashSystem};
use crate::contact::{Backlash, ContactModel, ContactState, ContactSummary, Impact};
use crate::error::{Error, Result};
use crate::series::Series;
use crate::solution::Stability;
use crate::time::switched::{SwitchedFlow, SwitchedOrbit};
use crate::time::{Floquet, Output};

/// Where Newton starts.
#[derive(Clone, Debug, PartialEq)]
pub enum OrbitGuess {
    /// The state `x(0) = (δ, δ′)` of the linear model's periodic solution at this speed
    /// (docs/model.md §7).
    Linear,
    /// A state `(δ(0), δ′(0))`: m and m per unit `τ` (`δ′ = t_c dδ/dt`).
    State([f64; 2]),
    /// A DTE series in harmonics of the fundamental `1/(ν t_c)` (`ν` the period asked
    /// for), e.g. a harmonic balance solution: `x(0) = (A_0 + Σ A_q, Σ (2πq/ν) B_q)`.
    Series(Series),
}

/// A switch of the contact state on an orbit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactSwitch {
    /// `τ ∈ [0, ν)` of the switch (mesh periods from `τ = 0`).
    pub tau: f64,
    /// State before.
    pub from: ContactState,
    /// State after.
    pub to: ContactState,
    /// `d′ = dd/dτ` at the switch, m per mesh period (negative leaving the drive flank).
    pub rate: f64,
}

/// A periodic orbit of the backlash model (docs/model.md §11) by shooting.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactOrbit {
    /// Pinion speed, rpm.
    pub speed_rpm: f64,
    /// Mesh period `t_c`, s.
    pub mesh_period: f64,
    /// Period `ν` of the orbit in mesh periods.
    pub subharmonic: usize,
    /// `x(0) = x(ν) = (δ, δ′)`: m, and m per unit `τ`.
    pub x0: [f64; 2],
    /// The dynamic transmission error `δ(τ)`, m: mean and harmonics `q = 1..=H` of the
    /// fundamental `1/(ν t_c)` (mesh order `q/ν`), `H` = `ShootingOptions::harmonics`.
    pub dte: Series,
    /// Floquet multipliers of the monodromy over `ν` mesh periods (with the saltation
    /// matrices of every contact switch).
    pub stability: Stability,
    /// The monodromy matrix `∂x(ν)/∂x(0)`, row-major.
    pub monodromy: [[f64; 2]; 2],
    /// Every contact switch over the `ν` periods, in time order.
    pub switches: Vec<ContactSwitch>,
    /// `min_τ d(τ)`, m (`d = δ − ε`).
    pub min_deflection: f64,
    /// Where the minimum is, `τ ∈ [0, ν]`.
    pub min_deflection_tau: f64,
    /// Fraction of the period on the drive flank (`d > 0`).
    pub drive_fraction: f64,
    /// Fraction of the period separated (`−b_l < d ≤ 0`).
    pub separated_fraction: f64,
    /// Fraction of the period on the back flank (`d ≤ −b_l`).
    pub back_fraction: f64,
    /// Newton iterations.
    pub iterations: usize,
    /// `‖x(ν) − x(0)‖∞ / ‖x(0)‖∞` of the returned orbit.
    pub residual: f64,
}

impl ContactOrbit {
    /// The orbit's contact metrics under `law` (the law it was computed with), exact:
    /// its switching instants were located as events. The impact class is
    /// `double-sided` where it reaches the back flank, `single-sided` where it only
    /// separates.
    pub fn contact(&self, law: Backlash) -> ContactSummary {
        let impact = if self.back_fraction > 0.0 {
            Impact::DoubleSided
        } else if self.separated_fraction > 0.0 {
            Impact::SingleSided
        } else {
            Impact::None
        };
        ContactSummary {
            model: ContactModel::Backlash(law),
            min_deflection: self.min_deflection,
            contact_loss: self.min_deflection < 0.0,
            drive_fraction: self.drive_fraction,
            separated_fraction: self.separated_fraction,
            back_fraction: self.back_fraction,
            impact,
        }
    }
}

/// The flow of the backlash model over `ν` mesh periods from a given state
/// ([`BacklashReference::monodromy`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ContactFlow {
    /// `x(ν)` from the given `x(0)`.
    pub x_end: [f64; 2],
    /// `∂x(ν)/∂x(0)` with saltation matrices, row-major.
    pub monodromy: [[f64; 2]; 2],
    /// Eigenvalues of `monodromy` and the stability verdict (meaningful when `x(0)` is
    /// on, or very near, a periodic orbit).
    pub stability: Stability,
    /// Contact switches on the way.
    pub switches: Vec<ContactSwitch>,
    /// `‖x(ν) − x(0)‖∞ / ‖x(0)‖∞`: how far the given state is from periodic.
    pub closure: f64,
}

pub(crate) fn stability(f: Floquet) -> Stability {
    Stability {
        max_multiplier: f.max_modulus,
        stable: f.stable,
        multipliers: f.multipliers,
    }
}

pub(crate) fn matrix(flow: &SwitchedFlow) -> [[f64; 2]; 2] {
    let p = &flow.phi;
    [[p[(0, 0)], p[(0, 1)]], [p[(1, 0)], p[(1, 1)]]]
}

pub(crate) fn switches(sys: &BacklashSystem<'_>, flow: &SwitchedFlow) -> Vec<ContactSwitch> {
    flow.events
        .iter()
        .map(|e| ContactSwitch {
            tau: e.tau,
            from: sys.state(e.from),
            to: sys.state(e.to),
            rate: e.rate,
        })
        .collect()
}

/// `x(0)` of a DTE series in harmonics of `1/ν`.
pub(crate) fn state_of_series(s: &Series, periods: usize) -> [f64; 2] {
    let mut d = s.mean;
    let mut v = 0.0;
    for q in 1..=s.harmonics() {
        let (a, b) = s.coef(q);
        d += a;
        v += TAU * q as f64 / periods as f64 * b;
    }
    [d, v]
}

impl BacklashReference<'_> {
    pub(crate) fn guess_state(
        &self,
        rpm: f64,
        guess: &OrbitGuess,
        periods: usize,
    ) -> Result<[f64; 2]> {
        let x = match guess {
            OrbitGuess::Linear => self.linear_state(rpm)?,
            OrbitGuess::State(x) => *x,
            OrbitGuess::Series(s) => state_of_series(s, periods),
        };
        if x.iter().any(|v| !v.is_finite()) {
            return Err(Error::invalid(
                "initial guess",
                "the initial state must be finite",
            ));
        }
        Ok(x)
    }

    pub(crate) fn orbit_result(
        &self,
        rpm: f64,
        t_c: f64,
        sys: &BacklashSystem<'_>,
        orbit: SwitchedOrbit,
    ) -> ContactOrbit {
        let flow = &orbit.flow;
        let nu = flow.periods as f64;
        let h = &flow.harmonics[0];
        let dte = Series {
            mean: h.a[0],
            cos: h.a[1..].to_vec(),
            sin: h.b[1..].to_vec(),
        };
        let frac = |st: ContactState| {
            sys.mode_of(st)
                .and_then(|j| flow.mode_time.get(j))
                .map_or(0.0, |t| t / nu)
        };
        ContactOrbit {
            speed_rpm: rpm,
            mesh_period: t_c,
            subharmonic: flow.periods,
            x0: [orbit.x0[0], orbit.x0[1]],
            dte,
            monodromy: matrix(flow),
            switches: switches(sys, flow),
            min_deflection: flow.min_switching.value,
            min_deflection_tau: flow.min_switching.tau,
            drive_fraction: frac(ContactState::Drive),
            separated_fraction: frac(ContactState::Separated),
            back_fraction: frac(ContactState::Back),
            iterations: orbit.iterations,
            residual: orbit.residual,
            stability: stability(orbit.floquet),
        }
    }
}

pub(crate) fn dte_output() -> [Output; 1] {
    [Output::State(0)]
}

pub(crate) fn to_vector(x: [f64; 2]) -> DVector<f64> {
    DVector::from_column_slice(&x)
}
