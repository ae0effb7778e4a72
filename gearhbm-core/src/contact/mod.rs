//! Contact loss and backlash (docs/model.md §11): the mesh deflection `d = δ − ε` can
//! leave the drive flank, cross the backlash and strike the back flank.
//!
//! With total backlash `b_l > 0` along the line of action (`∞`: drive flank only) the
//! contact state is
//!
//! ```text
//! drive      d > 0            h(d) = d        h′(d) = 1
//! separated  −b_l < d ≤ 0     h(d) = 0        h′(d) = 0
//! back       d ≤ −b_l         h(d) = d + b_l  h′(d) = 1
//! ```
//!
//! and the equation of motion in `τ = t/t_c` is
//!
//! ```text
//! (m_e/t_c²) δ″ + Σ_i G_i(τ, d) [ k_i(τ) h(d) + (c_i(τ)/t_c) w(d) d′ ] = F_e
//! ```
//!
//! with `G_i = g_i(τ)` (the drive flank's friction factor) on the drive flank, `G_i = 1`
//! on the back flank (frictionless back contact with the drive flank's `k_i(τ)`, a stated
//! simplification) and `G_i = 1` while separated (no contact, so no friction; the term
//! matters only with [`ContactDamping::Always`]). The damping weight is `w = h′(d)`
//! with [`ContactDamping::Contact`] and `w ≡ 1` with [`ContactDamping::Always`]. Where
//! `d > 0` over the whole period this is the linear equation of docs/model.md §3.
//!
//! The modules (docs/contact.md describes the methods and their measured accuracy):
//! [`summary`] the contact metrics of any periodic solution, [`deflection`] the mesh
//! deflection's switching instants and minimum, [`correction`] the harmonics of the
//! contact force, [`harmonic_balance`] the nonlinear Galerkin residual, Jacobian and
//! Newton, [`solve`] one speed (Newton, homotopy, automatic order), [`stability`] the
//! Floquet multipliers along an orbit, [`branch`] the continuation in speed, [`lift`] a branch corrected onto a higher
//! order point by point, [`auto_branch`] the automatic order of a branch.

pub mod auto_branch;
pub mod branch;
pub mod correction;
pub mod deflection;
pub mod harmonic_balance;
pub mod lift;
pub mod solve;
pub mod stability;
pub mod summary;

pub use solve::{BacklashSolution, BacklashSolver, Start};
pub use summary::{ContactSummary, Impact};

pub mod shooting;

use alloc::format;

use crate::error::{Error, Result};

/// How mesh damping acts when the teeth separate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactDamping {
    /// Mesh damping only while a flank is in contact (`w = h′(d)`), the default.
    Contact,
    /// Mesh damping always (`w ≡ 1`), as Kahraman & Singh (J. Sound Vib. 142, 1990).
    Always,
}

impl ContactDamping {
    /// The case-file spelling.
    pub fn name(self) -> &'static str {
        match self {
            ContactDamping::Contact => "contact",
            ContactDamping::Always => "always",
        }
    }
}

/// The contact law of the mesh (`[contact]` of the case file).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ContactModel {
    /// The paper's linear model: the teeth never separate (`h(d) = d` for every `d`).
    Linear,
    /// Drive flank, separation and back flank.
    Backlash(Backlash),
}

impl ContactModel {
    /// The case-file spelling of the model.
    pub fn name(&self) -> &'static str {
        match self {
            ContactModel::Linear => "linear",
            ContactModel::Backlash(_) => "backlash",
        }
    }
}

/// The backlash contact law: total backlash `b_l` (m) along the line of action and the
/// damping law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Backlash {
    /// Total backlash `b_l` along the line of action, m; `f64::INFINITY` means the back
    /// flank is never reached.
    pub backlash: f64,
    /// How damping acts while separated.
    pub damping: ContactDamping,
}

/// Where the mesh is at one instant.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactState {
    /// `d > 0`: the drive flanks are in contact.
    Drive,
    /// `−b_l < d ≤ 0`: no flank in contact.
    Separated,
    /// `d ≤ −b_l`: the back flanks are in contact.
    Back,
}

impl Backlash {
    /// Checks `b_l > 0` (finite or `+∞`), naming the case-file key.
    pub fn new(backlash: f64, damping: ContactDamping) -> Result<Self> {
        if backlash.is_nan() || backlash <= 0.0 {
            return Err(Error::invalid(
                "contact.backlash",
                format!(
                    "must be a positive length in m (inf for the drive flank only), got {backlash}"
                ),
            ));
        }
        Ok(Backlash { backlash, damping })
    }

    /// The contact state at mesh deflection `d` (m).
    pub fn state(&self, d: f64) -> ContactState {
        if d > 0.0 {
            ContactState::Drive
        } else if d > -self.backlash {
            ContactState::Separated
        } else {
            ContactState::Back
        }
    }

    /// `h(d)`: the deflection the mesh spring carries, m.
    pub fn h(&self, d: f64) -> f64 {
        match self.state(d) {
            ContactState::Drive => d,
            ContactState::Separated => 0.0,
            ContactState::Back => d + self.backlash,
        }
    }

    /// `h′(d)`: 1 in contact, 0 apart.
    pub fn h_slope(&self, d: f64) -> f64 {
        match self.state(d) {
            ContactState::Separated => 0.0,
            _ => 1.0,
        }
    }

    /// The weight `w` of the damping term `c_i d′/t_c` in state `state`.
    pub fn damping_weight(&self, state: ContactState) -> f64 {
        match (self.damping, state) {
            (ContactDamping::Always, _) => 1.0,
            (ContactDamping::Contact, ContactState::Separated) => 0.0,
            (ContactDamping::Contact, _) => 1.0,
        }
    }

    /// Whether the friction factor `g_i(τ)` multiplies the mesh force in `state`
    /// (drive flank only; elsewhere `G_i = 1`).
    pub fn friction_applies(state: ContactState) -> bool {
        state == ContactState::Drive
    }
}

#[cfg(test)]
mod tests;

#[cfg(test)]
mod law_tests {
    use super::*;
    use alloc::string::ToString;

    #[test]
    fn states_and_force_law() {
        let b = Backlash::new(1e-4, ContactDamping::Contact).unwrap();
        assert_eq!(b.state(1e-6), ContactState::Drive);
        assert_eq!(b.state(0.0), ContactState::Separated);
        assert_eq!(b.state(-1e-4), ContactState::Back);
        assert_eq!(b.h(2e-6), 2e-6);
        assert_eq!(b.h(-5e-5), 0.0);
        // a few ulps of 1.5e-4 (2.7e-20 each)
        assert!((b.h(-1.5e-4) + 5e-5).abs() < 1e-19);
        assert_eq!(b.h_slope(-5e-5), 0.0);
        assert_eq!(b.damping_weight(ContactState::Separated), 0.0);
        let a = Backlash::new(f64::INFINITY, ContactDamping::Always).unwrap();
        assert_eq!(a.state(-1.0), ContactState::Separated);
        assert_eq!(a.damping_weight(ContactState::Separated), 1.0);
    }

    #[test]
    fn refuses_non_positive_backlash() {
        for b in [0.0, -1e-4, f64::NAN, f64::NEG_INFINITY] {
            let e = Backlash::new(b, ContactDamping::Contact).unwrap_err();
            assert!(e.to_string().starts_with("contact.backlash"), "{e}");
        }
    }
}
