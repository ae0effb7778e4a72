//! Parametric stability of the SDOF gear equation over speed (docs/model.md §7,
//! docs/stability.md): the largest Floquet multiplier per speed by shooting the 2×2
//! monodromy ([`max_multiplier`]), the exact monodromy of a rectangular-wave stiffness
//! without friction (Meissner's equation, [`meissner`]), the speeds where the largest
//! multiplier crosses 1 ([`boundary`]), and the parametric resonances that cause the
//! instability tongues ([`resonances`]).
//!
//! Only the homogeneous part of the equation,
//! `(m_e/t_c²) δ″ + (1/t_c) C(τ) δ′ + K(τ) δ = 0`, decides stability: the static force
//! `F_e`, the static error `ε` and the bearings of the one-way coupling do not enter.

pub mod boundary;
pub mod meissner;
pub mod resonances;

use crate::error::Result;
use crate::model::GearModel;
use crate::reference::SdofSystem;
use crate::solution::Stability;
use crate::time::{Floquet, ShootingOptions, monodromy_second_order};

/// Floquet multipliers of the SDOF equation of `model` at pinion speed `rpm`: the
/// eigenvalues of the monodromy matrix `Φ` over one mesh period, `x(1) = Φ x(0)` for
/// the state `x = (δ, δ′)` of the homogeneous equation, integrated by the Gauss–Legendre
/// shooting of docs/model.md §7 with `opts` (its `harmonics` are not used).
pub fn multipliers(model: &GearModel, rpm: f64, opts: &ShootingOptions) -> Result<Stability> {
    model.check_speed("speed_rpm", rpm)?;
    let sys = SdofSystem::new(model, model.mesh_period_rpm(rpm));
    let mut o = opts.clone();
    o.harmonics = 0;
    let mono = monodromy_second_order(&sys, &o)?;
    let f = Floquet::of(&mono.phi)?;
    Ok(Stability::linear(f.multipliers, f.max_modulus))
}

/// `max_k |μ_k|` of [`multipliers`]: below 1 the periodic response is stable, above 1 a
/// disturbance grows (parametric instability).
pub fn max_multiplier(model: &GearModel, rpm: f64, opts: &ShootingOptions) -> Result<f64> {
    Ok(multipliers(model, rpm, opts)?.max_multiplier)
}
