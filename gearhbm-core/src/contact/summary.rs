//! Contact metrics of any periodic solution (docs/model.md §11): the smallest mesh
//! deflection, the shares of the period on the drive flank, separated and on the back
//! flank, and the impact class.

use alloc::format;

use super::deflection::Deflection;
use super::{ContactModel, ContactState};
use crate::error::{Error, Result};
use crate::model::GearModel;
use crate::series::Series;

/// Which flanks a periodic solution strikes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Impact {
    /// Always on the drive flank (`d > 0` throughout).
    None,
    /// The teeth separate but never reach the back flank.
    SingleSided,
    /// The teeth separate and strike the back flank.
    DoubleSided,
}

impl Impact {
    /// The output spelling: `none`, `single-sided`, `double-sided`.
    pub fn name(self) -> &'static str {
        match self {
            Impact::None => "none",
            Impact::SingleSided => "single-sided",
            Impact::DoubleSided => "double-sided",
        }
    }
}

/// Contact metrics of one periodic solution (the JSON `contact` object).
///
/// For the linear model the states are those of its `d(τ)` against the drive flank alone
/// (`b_l = ∞`): `separated_fraction` is then the share of the period over which the
/// linear model has the teeth pulling on each other, and `contact_loss` says that the
/// linear answer does not hold. For the backlash model they are the states the solution
/// actually goes through.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactSummary {
    /// The contact law the solution was computed with.
    pub model: ContactModel,
    /// `min_τ d(τ)`, `d = δ − ε`, m (exact to the round-off of the root finding).
    pub min_deflection: f64,
    /// `min_deflection < 0`: the teeth separate somewhere in the period (for the linear
    /// model: the linear solution is not valid at this speed).
    pub contact_loss: bool,
    /// Share of the period with `d > 0`.
    pub drive_fraction: f64,
    /// Share with `−b_l < d ≤ 0`.
    pub separated_fraction: f64,
    /// Share with `d ≤ −b_l`.
    pub back_fraction: f64,
    /// `none`, `single-sided` or `double-sided`.
    pub impact: Impact,
}

impl ContactSummary {
    /// The metrics of a linear model's periodic orbit from its minimum deflection
    /// `min_τ d(τ)` (m) and the share of the period with `d ≤ 0` (where the linear model
    /// has the teeth pulling on each other), as the shooting reference finds them on its
    /// orbit ([`crate::solver::Solver::solve_with_contact`]).
    pub fn of_linear_orbit(min_deflection: f64, separated_fraction: f64) -> Self {
        ContactSummary {
            model: ContactModel::Linear,
            min_deflection,
            contact_loss: min_deflection < 0.0,
            drive_fraction: 1.0 - separated_fraction,
            separated_fraction,
            back_fraction: 0.0,
            impact: if min_deflection <= 0.0 {
                Impact::SingleSided
            } else {
                Impact::None
            },
        }
    }

    /// The metrics of the solution `dte` (harmonics of the period `ν t_c`, `ν =
    /// subharmonic`) of `model` under the contact law `contact`. Refuses a series with
    /// non-finite coefficients.
    pub fn of(
        model: &GearModel,
        contact: &ContactModel,
        dte: &Series,
        subharmonic: usize,
    ) -> Result<Self> {
        Ok(Self::located(model, contact, dte, subharmonic)?.0)
    }

    /// [`ContactSummary::of`] and `τ*`, the fraction of the period `ν t_c` where the
    /// minimum deflection is.
    pub fn located(
        model: &GearModel,
        contact: &ContactModel,
        dte: &Series,
        subharmonic: usize,
    ) -> Result<(Self, f64)> {
        if !dte.is_finite() {
            return Err(Error::invalid(
                "dte",
                format!("the series has non-finite coefficients (mean {})", dte.mean),
            ));
        }
        let d = Deflection::new(dte, subharmonic, model.static_error.as_ref());
        let backlash = match contact {
            ContactModel::Linear => f64::INFINITY,
            ContactModel::Backlash(b) => b.backlash,
        };
        let scanned = d.scanned();
        let (at, min_deflection) = d.minimum_on(&scanned);
        let (mut drive, mut sep, mut back) = (0.0, 0.0, 0.0);
        // above zero everywhere there is no switching instant to look for: the whole
        // period is on the drive flank (what the root search would also find, at the
        // cost of refining every interior minimum again)
        let intervals = if min_deflection > 0.0 {
            alloc::vec![super::deflection::ContactInterval {
                start: 0.0,
                end: 1.0,
                state: ContactState::Drive,
            }]
        } else {
            d.intervals_on(&scanned, backlash)
        };
        for iv in intervals {
            let len = iv.end - iv.start;
            match iv.state {
                ContactState::Drive => drive += len,
                ContactState::Separated => sep += len,
                ContactState::Back => back += len,
            }
        }
        let impact = if back > 0.0 || min_deflection <= -backlash {
            Impact::DoubleSided
        } else if min_deflection <= 0.0 {
            Impact::SingleSided
        } else {
            Impact::None
        };
        let summary = ContactSummary {
            model: *contact,
            min_deflection,
            contact_loss: min_deflection < 0.0,
            drive_fraction: drive,
            separated_fraction: sep,
            back_fraction: back,
            impact,
        };
        Ok((summary, at))
    }
}

/// `|Σ_{N/2 < q ≤ N} (a_q − i b_q) e^{2πi q τ*}|`, m: the envelope at `τ*` (a fraction
/// of the period) of what the upper half of the `N` harmonics of `dte` contribute there,
/// the size of the truncated tail's effect on the minimum. A series whose harmonics fall
/// off only algebraically (a mesh stiffness with jumps makes `δ″` jump, and the harmonics
/// fall as `q⁻³`) has its minimum off by less than this: on 1,395 speeds of 45 pairs at
/// 250–2,000 rpm the envelope was at least 1.46 times the minimum's true error wherever
/// that error exceeded 3e-4 of the mean deflection, and 3.7 times on 1,845 speeds at
/// 2,000–30,000 rpm (docs/contact.md, "When the series is too short for its minimum").
///
/// The envelope rather than the value: the upper half's own value at `τ*`,
/// `Σ δ_q(τ*)`, is the real part of this sum and passes through zero with the phase of
/// its carrier, while the tail beyond `N` (other frequencies) does not. As the indicator
/// it fell to 0.004 of the true error, and let two minima off by 1.2e-3 and 2.8e-3 of
/// the mean through.
pub fn upper_half_envelope_at(dte: &Series, at: f64) -> f64 {
    let n = dte.harmonics();
    let first = n / 2 + 1;
    // every speed of a sweep takes this: one rotation per harmonic instead of a sincos
    // (its round-off, about N ulps, is far below what the indicator resolves)
    let angle = |q: usize| libm::sincos(core::f64::consts::TAU * q as f64 * at);
    let (s1, c1) = angle(1);
    let (mut s, mut c) = angle(first);
    let (mut re, mut im) = (0.0, 0.0);
    for q in first..=n {
        let (a, b) = (dte.cos[q - 1], dte.sin[q - 1]);
        re += a * c + b * s;
        im += a * s - b * c;
        (s, c) = (s * c1 + c * s1, c * c1 - s * s1);
    }
    libm::hypot(re, im)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rotated sum equals the modulus of the sum of each harmonic's own phasor, for
    /// odd and even `N` and a point of no symmetry, and bounds the upper half's value at
    /// every point of a period.
    #[test]
    fn upper_half_envelope_is_the_modulus_of_the_upper_harmonics() {
        for n in [7, 64, 257] {
            let mut s = Series::zeros(n);
            for q in 1..=n {
                s.cos[q - 1] = 1.0 / (q as f64).powi(2);
                s.sin[q - 1] = (-1.0f64).powi(q as i32) / (q as f64).powi(3);
            }
            let value = |at: f64| -> (f64, f64) {
                (n / 2 + 1..=n).fold((0.0, 0.0), |(re, im), q| {
                    let th = core::f64::consts::TAU * q as f64 * at;
                    let (a, b) = (s.cos[q - 1], s.sin[q - 1]);
                    (
                        re + a * libm::cos(th) + b * libm::sin(th),
                        im + a * libm::sin(th) - b * libm::cos(th),
                    )
                })
            };
            let at = 0.2917;
            let (re, im) = value(at);
            // N rotations: about N ulps of the largest term
            assert!(
                (upper_half_envelope_at(&s, at) - libm::hypot(re, im)).abs() < 1e-14,
                "N = {n}"
            );
            for j in 0..200 {
                let at = j as f64 / 200.0;
                let (re, _) = value(at);
                assert!(re.abs() <= upper_half_envelope_at(&s, at) * (1.0 + 1e-12) + 1e-15);
            }
        }
    }
}
