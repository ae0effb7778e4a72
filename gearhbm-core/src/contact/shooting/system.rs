//! The backlash SDOF equation of docs/model.md §11 as a [`SwitchedSystem`]: one linear
//! periodic system per contact state, switched by the mesh deflection `d = δ − ε(τ)`.

use alloc::vec;
use alloc::vec::Vec;
use nalgebra::{DMatrix, DVector};

use super::BacklashReference;
use crate::contact::{Backlash, ContactState};
use crate::periodic::PeriodicFn;
use crate::time::PeriodicLinearSystem;
use crate::time::switched::SwitchedSystem;

/// The equation in one contact state, state `x = (δ, δ′)` in `τ`:
///
/// ```text
/// δ″ = (t_c²/m_e) [F_e − k(τ) (d + o) − c(τ) d′/t_c],   d = δ − ε(τ)
/// ```
///
/// drive: `k = K = Σ k_i g_i`, `c = C = Σ c_i g_i`, `o = 0`; back: `k = Σ k_i`,
/// `c = Σ c_i`, `o = b_l`; separated: `k = 0`, `c = Σ c_i` with `damping = "always"`,
/// else 0.
pub(crate) struct ContactMode<'r> {
    k: Option<&'r PeriodicFn>,
    c: Option<&'r PeriodicFn>,
    offset: f64,
    /// `t_c²/m_e`.
    scale: f64,
    t_c: f64,
    f_e: f64,
    static_error: Option<&'r (PeriodicFn, PeriodicFn)>,
    knots: &'r [f64],
}

impl PeriodicLinearSystem for ContactMode<'_> {
    fn dim(&self) -> usize {
        2
    }

    fn breakpoints(&self) -> Vec<f64> {
        self.knots[1..self.knots.len() - 1].to_vec()
    }

    fn eval(&self, tau: f64, a: &mut DMatrix<f64>, f: &mut DVector<f64>) {
        let k = self.k.map_or(0.0, |k| k.eval(tau));
        let c = self.c.map_or(0.0, |c| c.eval(tau));
        let (e, de) = self
            .static_error
            .map_or((0.0, 0.0), |(e, de)| (e.eval(tau), de.eval(tau)));
        a[(0, 0)] = 0.0;
        a[(0, 1)] = 1.0;
        a[(1, 0)] = -self.scale * k;
        a[(1, 1)] = -self.scale * c / self.t_c;
        f[0] = 0.0;
        let spring = if k == 0.0 { 0.0 } else { k * (e - self.offset) };
        f[1] = self.scale * (self.f_e + spring + c * de / self.t_c);
    }

    fn sqrt_ends(&self, segment: usize) -> (bool, bool) {
        match (self.c, self.knots.get(segment), self.knots.get(segment + 1)) {
            (Some(c), Some(&t0), Some(&t1)) => c.sqrt_zero_ends(t0, t1),
            _ => (false, false),
        }
    }
}

/// The backlash gear pair at one speed: modes in the order of the thresholds
/// `[−b_l, 0]` (back, separated, drive), or `[0]` (separated, drive) when `b_l = ∞`.
pub struct BacklashSystem<'r> {
    modes: Vec<ContactMode<'r>>,
    states: Vec<ContactState>,
    thresholds: Vec<f64>,
    static_error: Option<&'r (PeriodicFn, PeriodicFn)>,
    knots: &'r [f64],
    weights: [f64; 2],
}

impl<'r> BacklashSystem<'r> {
    pub(crate) fn new(r: &'r BacklashReference<'_>, t_c: f64) -> Self {
        let model = r.model;
        let law: Backlash = r.law;
        let mut states = Vec::with_capacity(3);
        let mut thresholds = Vec::with_capacity(2);
        if law.backlash.is_finite() {
            states.push(ContactState::Back);
            thresholds.push(-law.backlash);
        }
        states.push(ContactState::Separated);
        thresholds.push(0.0);
        states.push(ContactState::Drive);
        let static_error = model.static_error.as_ref();
        let modes = states
            .iter()
            .map(|&st| {
                let friction = Backlash::friction_applies(st);
                let k = match st {
                    ContactState::Separated => None,
                    _ if friction => Some(&model.k_total),
                    _ => Some(&r.k_sum),
                };
                let c = if law.damping_weight(st) == 0.0 {
                    None
                } else if friction {
                    Some(&model.c_total)
                } else {
                    Some(&r.c_sum)
                };
                ContactMode {
                    k,
                    c,
                    offset: if st == ContactState::Back {
                        law.backlash
                    } else {
                        0.0
                    },
                    scale: t_c * t_c / model.m_e,
                    t_c,
                    f_e: model.f_e,
                    static_error,
                    knots: &r.knots,
                }
            })
            .collect();
        BacklashSystem {
            modes,
            states,
            thresholds,
            static_error,
            knots: &r.knots,
            weights: [1.0, 0.0],
        }
    }

    /// The contact state of mode `j`.
    pub fn state(&self, mode: usize) -> ContactState {
        self.states
            .get(mode)
            .copied()
            .unwrap_or(ContactState::Drive)
    }

    /// The mode index of a contact state (`None`: the back flank with `b_l = ∞`).
    pub fn mode_of(&self, state: ContactState) -> Option<usize> {
        self.states.iter().position(|&s| s == state)
    }
}

impl SwitchedSystem for BacklashSystem<'_> {
    fn dim(&self) -> usize {
        2
    }
    fn thresholds(&self) -> &[f64] {
        &self.thresholds
    }
    fn mode(&self, j: usize) -> &dyn PeriodicLinearSystem {
        &self.modes[j.min(self.modes.len() - 1)]
    }
    fn switching_weights(&self) -> &[f64] {
        &self.weights
    }
    fn switching_offset(&self, tau: f64) -> (f64, f64) {
        self.static_error
            .map_or((0.0, 0.0), |(e, de)| (e.eval(tau), de.eval(tau)))
    }
    fn breakpoints(&self) -> Vec<f64> {
        self.knots[1..self.knots.len() - 1].to_vec()
    }
}

/// `Σ_i x_i` of per-pair functions.
pub(crate) fn sum(fs: impl Iterator<Item = PeriodicFn>) -> PeriodicFn {
    fs.fold(PeriodicFn::constant(0.0), |acc, f| acc.add(&f))
}

/// Union of the knots of the model's coefficients and of `Σ k_i`, `Σ c_i`.
pub(crate) fn union_knots(model_knots: &[f64], extra: &[&PeriodicFn]) -> Vec<f64> {
    let mut k = model_knots.to_vec();
    for f in extra {
        k = crate::periodic::merge_knots(&k, f.knots());
    }
    if k.len() < 2 {
        k = vec![0.0, 1.0];
    }
    k
}
