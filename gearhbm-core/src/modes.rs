//! Natural frequencies of the gear pair on its bearings and the critical speeds
//! (docs/model.md §8, paper Eq. 17 and Fig. 5).
//!
//! The line-of-action (LOA) subsystem of the 6DOF model (docs/model.md §9) with the mean
//! mesh stiffness `k_m = mean(Σ k_i)` (N/m), no damping and `μ = 0`, in the coordinates
//! `q = (δ_t, x_p, x_g)` (m):
//!
//! ```text
//! M q̈ + K q = 0,   M = diag(m_e, m_p, m_g),
//! K = k_m v vᵀ + diag(0, K_px, K_gx),   v = (1, 1, −1)   (δ_c = vᵀ q)
//! ```
//!
//! Its natural frequencies are the square roots of the generalized eigenvalues
//! `K φ = Ω² M φ`, computed here as the eigenvalues of `L⁻¹ K L⁻ᵀ` with `M = L Lᵀ`
//! (Cholesky). For identical gears (mass `M`, inertia `J`, base radius `R`,
//! `m_e = J/(2R²)`, `K_px = K_gx = K_B`) they are Eq. 17 ([`identical_closed_form`]):
//!
//! ```text
//! Ω²_{N1,N3} = {[k_m M + (2k_m + K_B) m_e] ∓ sqrt([k_m M + (2k_m + K_B) m_e]² − 4 M m_e k_m K_B)}/(2 M m_e)
//! Ω²_{N2} = K_B / M
//! ```
//!
//! The off-line-of-action motion `y` is not coupled to the mesh when `μ = 0`; its natural
//! frequencies `sqrt(K_py/m_p)`, `sqrt(K_gy/m_g)` equal `Ω_N2` for the paper's isotropic
//! bearings. The SDOF natural frequency is `Ω_NS = sqrt(k_m/m_e)`.
//!
//! A critical speed is a pinion speed where mesh order `n` meets natural frequency `f_j`:
//! `n z_p Ω̄_p/(2π) = f_j`, i.e. `n_rpm = 60 f_j/(n z_p)`. Within `±margin` (relative) of it
//! the one-way coupling of section 8 is not trusted (Fig. 5: resonant zones).

use alloc::format;
use alloc::vec::Vec;
use core::f64::consts::TAU;
use nalgebra::{DMatrix, SymmetricEigen};

use crate::bearings::Bearings;
use crate::error::{Error, Result};
use crate::model::GearModel;

/// Natural frequencies of one case.
#[derive(Clone, Debug, PartialEq)]
pub struct Modes {
    /// `k_m = mean(Σ k_i)`, N/m.
    pub mean_mesh_stiffness: f64,
    /// SDOF `Ω_NS/(2π) = sqrt(k_m/m_e)/(2π)`, Hz.
    pub sdof_hz: f64,
    /// The LOA subsystem's natural frequencies, Hz, ascending (empty without bearings).
    pub modes_hz: Vec<f64>,
}

/// One critical speed (docs/cli.md `modes`).
#[derive(Clone, Debug, PartialEq)]
pub struct CriticalSpeed {
    /// Mesh order `n ≥ 1`.
    pub order: usize,
    /// Mode `j`: 0 is the SDOF frequency, `j ≥ 1` is `modes_hz[j − 1]`.
    pub mode: usize,
    /// Pinion speed `60 f_j/(n z_p)`, rpm.
    pub speed_rpm: f64,
    /// `[speed (1 − margin), speed (1 + margin)]`, rpm.
    pub band_rpm: [f64; 2],
}

/// Eq. 17 for identical gears: `[Ω_N1, Ω_N2, Ω_N3]` in rad/s, from the mean mesh
/// stiffness `k_m` (N/m), the effective mass `m_e = J/(2R²)` (kg), the gear mass `M` (kg)
/// and the LOA bearing stiffness `K_B` (N/m).
pub fn identical_closed_form(k_m: f64, m_e: f64, mass: f64, k_b: f64) -> [f64; 3] {
    let p = k_m * mass + (2.0 * k_m + k_b) * m_e;
    let disc = libm::sqrt(p * p - 4.0 * mass * m_e * k_m * k_b);
    let den = 2.0 * mass * m_e;
    // the smaller root as 2c/(p + disc) avoids the cancellation of p − disc
    let w1 = 4.0 * mass * m_e * k_m * k_b / (den * (p + disc));
    let w3 = (p + disc) / den;
    [libm::sqrt(w1), libm::sqrt(k_b / mass), libm::sqrt(w3)]
}

/// The LOA subsystem's undamped natural frequencies, rad/s, ascending, for mean mesh
/// stiffness `k_m` (N/m), effective mass `m_e` (kg) and the bearings.
pub fn loa_natural_frequencies(k_m: f64, m_e: f64, b: &Bearings) -> Result<Vec<f64>> {
    let v = [1.0, 1.0, -1.0];
    let mut k = DMatrix::from_fn(3, 3, |r, c| k_m * v[r] * v[c]);
    k[(1, 1)] += b.stiffness_x_pinion;
    k[(2, 2)] += b.stiffness_x_gear;
    let m = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(alloc::vec![
        m_e,
        b.mass_pinion,
        b.mass_gear
    ]));
    let l = m
        .cholesky()
        .ok_or_else(|| Error::invalid("pair.mass_pinion", "the mass matrix is not positive"))?
        .l();
    let li = l
        .try_inverse()
        .ok_or_else(|| Error::invalid("pair.mass_pinion", "the mass matrix is singular"))?;
    let a = &li * k * li.transpose();
    // symmetrise against round-off before the symmetric solver
    let a = (&a + a.transpose()) * 0.5;
    let eig = SymmetricEigen::new(a);
    let mut w: Vec<f64> = eig
        .eigenvalues
        .iter()
        .map(|&l2| libm::sqrt(l2.max(0.0)))
        .collect();
    w.sort_by(|x, y| x.total_cmp(y));
    Ok(w)
}

/// `k_m`, the SDOF frequency and, with bearings, the LOA frequencies of `model`.
pub fn modes(model: &GearModel, bearings: Option<&Bearings>) -> Result<Modes> {
    let k_m = model.mean_mesh_stiffness();
    let sdof_hz = libm::sqrt(k_m / model.m_e) / TAU;
    let modes_hz = match bearings {
        None => Vec::new(),
        Some(b) => loa_natural_frequencies(k_m, model.m_e, b)?
            .into_iter()
            .map(|w| w / TAU)
            .collect(),
    };
    Ok(Modes {
        mean_mesh_stiffness: k_m,
        sdof_hz,
        modes_hz,
    })
}

/// Critical speeds of mesh orders `1..=orders` against the SDOF frequency (mode 0) and
/// every LOA mode, for a pinion of `pinion_teeth` teeth; `margin ∈ [0, 1)` is the
/// relative half-width of each band. Listed by order, then mode.
pub fn critical_speeds(
    m: &Modes,
    pinion_teeth: u32,
    orders: usize,
    margin: f64,
) -> Result<Vec<CriticalSpeed>> {
    if orders == 0 {
        return Err(Error::invalid("orders", "must be at least 1"));
    }
    if !(margin.is_finite() && (0.0..1.0).contains(&margin)) {
        return Err(Error::invalid(
            "margin",
            format!("must be in [0, 1), got {margin}"),
        ));
    }
    let zp = f64::from(pinion_teeth);
    let freqs: Vec<f64> = core::iter::once(m.sdof_hz)
        .chain(m.modes_hz.iter().copied())
        .collect();
    let mut out = Vec::with_capacity(orders * freqs.len());
    for n in 1..=orders {
        for (j, &f) in freqs.iter().enumerate() {
            let rpm = 60.0 * f / (n as f64 * zp);
            out.push(CriticalSpeed {
                order: n,
                mode: j,
                speed_rpm: rpm,
                band_rpm: [rpm * (1.0 - margin), rpm * (1.0 + margin)],
            });
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bearings(k: f64, m: f64) -> Bearings {
        Bearings {
            mass_pinion: m,
            mass_gear: m,
            stiffness_x_pinion: k,
            stiffness_y_pinion: k,
            stiffness_x_gear: k,
            stiffness_y_gear: k,
            damping_ratio_pinion: 0.0,
            damping_ratio_gear: 0.0,
        }
    }

    #[test]
    fn closed_form_matches_eigenproblem_for_identical_gears() {
        for &(k_m, m_e, mass, k_b) in &[
            (1.23e8, 0.0573, 0.6, 4.8e7),
            (1.23e8, 0.0573, 0.6, 1.23e10),
            (2.0e8, 0.2, 3.0, 1.0e7),
            (5.0e7, 0.01, 0.05, 2.0e9),
        ] {
            let mut cf = identical_closed_form(k_m, m_e, mass, k_b).to_vec();
            cf.sort_by(|a, b| a.total_cmp(b));
            let ev = loa_natural_frequencies(k_m, m_e, &bearings(k_b, mass)).unwrap();
            for (a, b) in cf.iter().zip(&ev) {
                assert!((a / b - 1.0).abs() < 1e-9, "{a} vs {b}");
            }
        }
    }

    #[test]
    fn refuses_bad_orders_and_margin() {
        let m = Modes {
            mean_mesh_stiffness: 1.0,
            sdof_hz: 1.0,
            modes_hz: Vec::new(),
        };
        assert!(critical_speeds(&m, 28, 0, 0.1).is_err());
        assert!(critical_speeds(&m, 28, 1, 1.0).is_err());
        assert!(critical_speeds(&m, 28, 1, -0.1).is_err());
        assert!(critical_speeds(&m, 28, 1, f64::NAN).is_err());
        assert_eq!(critical_speeds(&m, 28, 2, 0.0).unwrap().len(), 2);
    }
}
