//! Resonances of the parametrically excited pair from the poles of the harmonic pencil
//! ([`super::pencil`]).
//!
//! A pole `λ` of `K_h(w)` (a complex fundamental `w` where `K_h` is singular) with mode
//! `φ` is a free periodic vibration of the pair: where `w` comes near `λ` the response
//! grows as `1/(w − λ)`. For a time-invariant pair (constant `K`, `C`) harmonic `q` has
//! the poles `w = (±ω_d + iζω)/q` and `(±ω_d − iζω)/q`, `ω_d = ω sqrt(1 − ζ²)`, so
//!
//! - the speed of a resonance is where the fundamental equals `|λ|` (`q|λ| = ω`, the
//!   critical speed of [`crate::modes::critical_speeds`] for the SDOF frequency),
//! - its mesh harmonic is the ϑ-harmonic `q` on which `φ` is largest, divided by `ν`,
//! - its modal damping ratio is `Im λ / |λ|`.
//!
//! With a periodic stiffness the poles move and new ones appear: with `ν = 2` the odd
//! ϑ-harmonics are the half-order (principal parametric) resonances near twice the
//! natural frequency, where two real poles (`ζ = 0`) bound a band of parametric
//! instability (no stable periodic response between them). A pole is reported only when
//! its harmonic is at most `N/2` (the truncation at `N` moves the poles of the highest
//! harmonics).

use alloc::vec::Vec;
use num_complex::Complex64;

use super::pencil::Pencil;
use crate::error::{Error, Result};
use crate::hbm::auto::natural_harmonic;
use crate::hbm::exact::ExactSeries;
use crate::model::{GearModel, check_speed};

/// Largest order [`resonances`] decomposes (a pencil of `4N = 1024` unknowns).
pub const MAX_RESONANCE_ORDER: usize = 256;

/// One resonance.
#[derive(Clone, Debug, PartialEq)]
pub struct Resonance {
    /// Pinion speed where the fundamental equals `|λ|`, rpm.
    pub speed_rpm: f64,
    /// Mesh harmonic `q/ν` of the resonance (`0.5`: half the mesh frequency).
    pub mesh_harmonic: f64,
    /// ϑ-harmonic `q` on which the mode is largest.
    pub harmonic: usize,
    /// Subharmonic index `ν` of the pencil.
    pub subharmonic: usize,
    /// Modal damping ratio `Im λ / |λ|` (`0`: a boundary of parametric instability, or
    /// an undamped mode).
    pub damping_ratio: f64,
    /// The pole `λ`, rad/s of the fundamental `2π/(ν t_c)`.
    pub pole: Complex64,
}

/// The resonances of a decomposed pencil with fundamental in `[w_lo, w_hi]` (rad/s), as
/// `(pole index, harmonic)`, harmonic at most `N/2`; `omega` is the natural frequency of
/// the mean stiffness, rad/s (the harmonic of a pole is the one nearest `omega/|λ|`).
pub fn resolved_poles(pencil: &Pencil, w_lo: f64, w_hi: f64, omega: f64) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    for k in pencil.kept() {
        let l = pencil.poles[k];
        if l.re <= 0.0 || l.norm() < w_lo || l.norm() > w_hi {
            continue;
        }
        let q = harmonic_of(
            pencil.mode(k),
            pencil.order,
            pencil.subharmonic.max(1),
            omega / l.norm(),
        );
        if q >= 1 && 2 * q <= pencil.order {
            out.push((k, q));
        }
    }
    out
}

/// The ϑ-harmonic `q` of pole `λ` with mode `φ` (cos/sin pairs of harmonics
/// `1..=order`): among the harmonics the mode holds, the one nearest `ω/|λ|`, `ω` the
/// natural frequency of the mean stiffness (rad/s).
///
/// The periodic stiffness couples harmonic `q` only to `q ± kν` (mesh harmonics), so a
/// mode holds one class of harmonics mod `ν`, that of its largest one. Which of them is
/// "the" harmonic is not told by the largest one alone: at low speeds the sidebands
/// `q ± ν` are themselves near resonance (`(q ± 1)/q` close to 1) and exceed harmonic
/// `q` (measured on nasa-like: at 1,573 rpm the 10th harmonic's resonance is largest on
/// harmonic 9, below 400 rpm the energy centroid is one harmonic low). `q|λ|` is the
/// natural frequency shifted by the stiffness variation (measured −0.5 % on nasa-like), so
/// the nearest `q` is right while that shift is below `1/(2q)`: up to `q ≈ 100` there.
fn harmonic_of(phi: &[Complex64], order: usize, nu: usize, omega_over_pole: f64) -> usize {
    let energy = |q: usize| phi[2 * q - 2].norm_sqr() + phi[2 * q - 1].norm_sqr();
    let mut best = (0usize, -1.0f64);
    for q in 1..=order {
        let e = energy(q);
        if e > best.1 {
            best = (q, e);
        }
    }
    if best.0 == 0 {
        return 0;
    }
    let class = best.0 % nu;
    (1..=order)
        .filter(|q| q % nu == class)
        .min_by(|a, b| {
            (*a as f64 - omega_over_pole)
                .abs()
                .total_cmp(&(*b as f64 - omega_over_pole).abs())
        })
        .unwrap_or(best.0)
}

/// The lowest speed (rpm) from which [`resonances`] resolves every resonance: where twice
/// the natural-frequency harmonic, plus two, reaches [`MAX_RESONANCE_ORDER`].
pub fn lowest_rpm(model: &GearModel, nu: usize) -> f64 {
    // h = ν t_c f_n with t_c ∝ 1/rpm; 2h + 2 = MAX at the lowest speed
    let h_at_1 = natural_harmonic(
        model.mean_mesh_stiffness(),
        model.m_e,
        model.mesh_period_rpm(1.0),
    ) * nu as f64;
    2.0 * h_at_1 / (MAX_RESONANCE_ORDER as f64 - 2.0)
}

/// The order of the pencil that resolves every harmonic whose resonance lies at or above
/// `from_rpm`: twice the natural-frequency harmonic there, plus two, at least `8ν`, as a
/// power of two; refused (naming `from`) above [`MAX_RESONANCE_ORDER`].
fn resonance_order(model: &GearModel, from_rpm: f64, nu: usize) -> Result<usize> {
    let t_lo = model.mesh_period_rpm(from_rpm);
    let h = natural_harmonic(model.mean_mesh_stiffness(), model.m_e, t_lo) * nu as f64;
    let need = (2.0 * h).ceil() + 2.0;
    if need > MAX_RESONANCE_ORDER as f64 {
        // below this speed the harmonic of the natural frequency exceeds N/2 at the
        // largest order, so its resonances would be missed, not reported
        return Err(Error::invalid(
            "from",
            alloc::format!(
                "{from_rpm} rpm needs harmonic {h:.2} of the fundamental, more than the {} an order of {MAX_RESONANCE_ORDER} resolves; give at least {} rpm",
                MAX_RESONANCE_ORDER / 2 - 1,
                lowest_named_rpm(model, nu)
            ),
        ));
    }
    Ok((need as usize)
        .max(8 * nu)
        .next_power_of_two()
        .min(MAX_RESONANCE_ORDER))
}

/// [`lowest_rpm`] as a refusal names it: rounded up to 0.1 rpm, so that the speed it
/// names is accepted.
fn lowest_named_rpm(model: &GearModel, nu: usize) -> f64 {
    libm::ceil(lowest_rpm(model, nu) * 10.0) / 10.0
}

/// The resonances of `model` between `from_rpm` and `to_rpm` from the Galerkin pencil
/// (variant E) with subharmonic index `nu` (1: mesh harmonics; 2: also the half-order
/// ones), at an order that resolves every harmonic whose resonance lies at or above
/// `from_rpm` (twice the natural-frequency harmonic there), at most
/// [`MAX_RESONANCE_ORDER`] (a lower `from_rpm` is refused, naming `from`). Sorted by
/// speed.
pub fn resonances(
    model: &GearModel,
    from_rpm: f64,
    to_rpm: f64,
    nu: usize,
) -> Result<Vec<Resonance>> {
    check_speed("from", from_rpm)?;
    check_speed("to", to_rpm)?;
    if to_rpm < from_rpm {
        return Err(Error::invalid("to", "must be at least --from"));
    }
    if nu == 0 {
        return Err(Error::invalid("solver.subharmonic", "must be at least 1"));
    }
    let order = resonance_order(model, from_rpm, nu)?;
    let omega = libm::sqrt(model.mean_mesh_stiffness() / model.m_e);
    let op = ExactSeries::new(model)?.operator(order, nu)?;
    let pencil = Pencil::new(&op)?;
    // fundamental w = 2π/(ν t_c), t_c ∝ 1/rpm
    let w_of = |rpm: f64| core::f64::consts::TAU / (nu as f64 * model.mesh_period_rpm(rpm));
    let rpm_of = |w: f64| {
        let t_c = core::f64::consts::TAU / (nu as f64 * w);
        model.mesh_period_rpm(1.0) / t_c
    };
    let mut out: Vec<Resonance> = resolved_poles(&pencil, w_of(from_rpm), w_of(to_rpm), omega)
        .into_iter()
        .map(|(k, q)| {
            let l = pencil.poles[k];
            Resonance {
                speed_rpm: rpm_of(l.norm()),
                mesh_harmonic: q as f64 / nu as f64,
                harmonic: q,
                subharmonic: nu,
                damping_ratio: l.im / l.norm(),
                pole: l,
            }
        })
        .collect();
    out.sort_by(|a, b| a.speed_rpm.total_cmp(&b.speed_rpm));
    Ok(out)
}

#[cfg(test)]
mod tests;
