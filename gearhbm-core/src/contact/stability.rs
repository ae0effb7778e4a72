//! Floquet stability of a periodic solution of the backlash model from its harmonic
//! balance orbit (docs/model.md §11).
//!
//! A perturbation `y` of `δ` obeys, between the switching instants, the linear periodic
//! equation of the contact state the orbit is in,
//!
//! ```text
//! (m_e/t_c²) y″ + (C_s(τ)/t_c) y′ + K_s(τ) y = 0,
//! (K_s, C_s) = (K, C) drive,  (0, a C₁) separated,  (K₁, C₁) back
//! ```
//!
//! and at a switching instant `τ_j`, where the damping coefficient jumps by `[C_s]_j`, the
//! saltation `y′ ← y′ − ([C_s]_j t_c/m_e) y` (the perturbed orbit switches
//! `−y/d′` later, carrying the damping force's jump `[C_s]_j d′/t_c` over that time; the
//! stiffness force is continuous). The monodromy matrix over the period `ν t_c` is the
//! product of the pieces' one-period maps, each integrated by the Gauss–Legendre shooting
//! of [`crate::time`], and of the saltation matrices; its eigenvalues are the Floquet
//! multipliers. They inherit the harmonic balance error of the orbit through the
//! switching instants.

use alloc::vec::Vec;
use nalgebra::{DMatrix, DVector};

use super::deflection::{ContactInterval, Deflection};
use super::{Backlash, ContactDamping, ContactState};
use crate::error::Result;
use crate::model::GearModel;
use crate::periodic::PeriodicFn;
use crate::series::Series;
use crate::solution::Stability;
use crate::time::{Floquet, PeriodicLinearSystem, ShootingOptions, monodromy};

/// Pieces shorter than this (in `τ`) are skipped: their map is the identity to round-off.
const MIN_PIECE: f64 = 1e-14;

/// The coefficient functions of the variational equation in each contact state.
#[derive(Clone, Debug, PartialEq)]
pub struct VariationalCoefficients {
    k1: PeriodicFn,
    c1: PeriodicFn,
    separated_damping: f64,
}

impl VariationalCoefficients {
    /// `K₁ = Σ k_i`, `C₁ = Σ c_i` of `model`, and `a` of the damping law.
    pub fn new(model: &GearModel, law: &Backlash) -> Self {
        let mut k1 = PeriodicFn::constant(0.0);
        let mut c1 = PeriodicFn::constant(0.0);
        for p in &model.pairs {
            k1 = k1.add(&p.k);
            c1 = c1.add(&p.c);
        }
        let separated_damping = match law.damping {
            ContactDamping::Always => 1.0,
            ContactDamping::Contact => 0.0,
        };
        VariationalCoefficients {
            k1,
            c1,
            separated_damping,
        }
    }

    /// `(K_s, C_s)` at `τ` (mod 1) in `state`.
    fn at(&self, model: &GearModel, state: ContactState, tau: f64) -> (f64, f64) {
        match state {
            ContactState::Drive => (model.k_total.eval(tau), model.c_total.eval(tau)),
            ContactState::Separated => (0.0, self.separated_damping * self.c1.eval(tau)),
            ContactState::Back => (self.k1.eval(tau), self.c1.eval(tau)),
        }
    }

    /// `C_s` at `τ`, the mean of its one-sided limits at a knot.
    fn damping_mid(&self, model: &GearModel, state: ContactState, tau: f64) -> f64 {
        match state {
            ContactState::Drive => model.c_total.eval_mid(tau),
            ContactState::Separated => self.separated_damping * self.c1.eval_mid(tau),
            ContactState::Back => self.c1.eval_mid(tau),
        }
    }

    fn damping_fn<'a>(
        &'a self,
        model: &'a GearModel,
        state: ContactState,
    ) -> Option<&'a PeriodicFn> {
        match state {
            ContactState::Drive => Some(&model.c_total),
            ContactState::Separated if self.separated_damping > 0.0 => Some(&self.c1),
            ContactState::Separated => None,
            ContactState::Back => Some(&self.c1),
        }
    }
}

/// One piece `[a, a + len]` (in `τ`, over `ν` mesh cycles) of constant contact state as a
/// [`PeriodicLinearSystem`] in `u ∈ [0, 1]`, `τ = a + len u`: `x_u = len A(τ) x`.
struct Piece<'a> {
    model: &'a GearModel,
    coef: &'a VariationalCoefficients,
    state: ContactState,
    t_c: f64,
    a: f64,
    len: f64,
    /// Knots of the coefficients inside the piece, in `u`.
    breaks: Vec<f64>,
}

impl Piece<'_> {
    fn tau(&self, u: f64) -> f64 {
        self.a + self.len * u
    }
}

impl PeriodicLinearSystem for Piece<'_> {
    fn dim(&self) -> usize {
        2
    }

    fn breakpoints(&self) -> Vec<f64> {
        self.breaks.clone()
    }

    fn eval(&self, u: f64, a: &mut DMatrix<f64>, f: &mut DVector<f64>) {
        let tau = crate::periodic::wrap(self.tau(u));
        let (k, c) = self.coef.at(self.model, self.state, tau);
        let s = self.t_c * self.t_c / self.model.m_e;
        a[(0, 0)] = 0.0;
        a[(0, 1)] = self.len;
        a[(1, 0)] = -self.len * s * k;
        a[(1, 1)] = -self.len * s * c / self.t_c;
        f[0] = 0.0;
        f[1] = 0.0;
    }

    fn sqrt_ends(&self, segment: usize) -> (bool, bool) {
        let Some(c) = self.coef.damping_fn(self.model, self.state) else {
            return (false, false);
        };
        let u0 = if segment == 0 {
            0.0
        } else {
            self.breaks[segment - 1]
        };
        let u1 = self.breaks.get(segment).copied().unwrap_or(1.0);
        let (t0, t1) = (self.tau(u0), self.tau(u1));
        let cycle = libm::floor(0.5 * (t0 + t1));
        c.sqrt_zero_ends(t0 - cycle, t1 - cycle)
    }
}

/// The integrator settings for the pieces: 4 Gauss–Legendre stages (order 8) at half the
/// default step of [`ShootingOptions`], at least one step per piece and per unit of `u`.
/// Along the nasa-like branch 12,000–19,000 rpm (order 16) the largest multiplier moves
/// by at most 4e-9 from order 16 at the default step — far below the harmonic balance
/// orbit's own error — at less than half the cost.
pub fn orbit_shooting_options() -> ShootingOptions {
    ShootingOptions {
        stages: 4,
        step_scale: 0.5,
        harmonics: 0,
        min_steps_per_segment: 1,
        max_step: 1.0,
        ..Default::default()
    }
}

/// The monodromy matrix (2 × 2, state `(δ, dδ/dτ)`) over the period `ν t_c` of the
/// orbit `dte` (harmonics of that period) of `model` under `law`, at mesh period `t_c`.
pub fn orbit_monodromy(
    model: &GearModel,
    law: &Backlash,
    coef: &VariationalCoefficients,
    dte: &Series,
    nu: usize,
    t_c: f64,
    opts: &ShootingOptions,
) -> Result<DMatrix<f64>> {
    let nu = nu.max(1);
    let defl = Deflection::new(dte, nu, model.static_error.as_ref());
    let intervals: Vec<ContactInterval> = defl.intervals(law.backlash);
    let knots = model.knots();
    let nuf = nu as f64;
    let mut phi = DMatrix::<f64>::identity(2, 2);
    let m = intervals.len();
    for (j, iv) in intervals.iter().enumerate() {
        let prev = intervals[(j + m - 1) % m];
        if prev.state != iv.state {
            let tau = crate::periodic::wrap(nuf * iv.start);
            let jump =
                coef.damping_mid(model, iv.state, tau) - coef.damping_mid(model, prev.state, tau);
            let mut s = DMatrix::<f64>::identity(2, 2);
            s[(1, 0)] = -jump * t_c / model.m_e;
            phi = s * phi;
        }
        let (a, b) = (nuf * iv.start, nuf * iv.end);
        let len = b - a;
        if len < MIN_PIECE {
            continue;
        }
        let mut breaks = Vec::new();
        let first = libm::floor(a) as i64;
        for r in first..=(libm::ceil(b) as i64) {
            for &k in &knots {
                let t = r as f64 + k;
                let u = (t - a) / len;
                if u > 1e-12 && u < 1.0 - 1e-12 {
                    breaks.push(u);
                }
            }
        }
        breaks.sort_by(f64::total_cmp);
        breaks.dedup_by(|x, y| (*x - *y).abs() <= 1e-12);
        let piece = Piece {
            model,
            coef,
            state: iv.state,
            t_c,
            a,
            len,
            breaks,
        };
        let mono = monodromy(&piece, opts)?;
        phi = mono.phi * phi;
    }
    Ok(phi)
}

/// Floquet multipliers and stability of the orbit (see [`orbit_monodromy`]).
pub fn orbit_stability(
    model: &GearModel,
    law: &Backlash,
    coef: &VariationalCoefficients,
    dte: &Series,
    nu: usize,
    t_c: f64,
    opts: &ShootingOptions,
) -> Result<Stability> {
    let phi = orbit_monodromy(model, law, coef, dte, nu, t_c, opts)?;
    let f = Floquet::of(&phi)?;
    Ok(Stability {
        max_multiplier: f.max_modulus,
        stable: f.stable,
        multipliers: f.multipliers,
    })
}
