//! The parametric resonances that open instability tongues in speed (docs/stability.md).
//!
//! A parametrically excited system with natural frequencies `f_i` and a periodic
//! coefficient of frequency `f_mesh` can lose stability near
//!
//! ```text
//! f_mesh = 2 f_i / p                principal (p = 1) and higher (p = 2, 3, …) resonances of mode i
//! f_mesh = (f_i + f_j) / p          combination resonances of modes i ≠ j (sum type)
//! ```
//!
//! (Nayfeh & Mook, *Nonlinear Oscillations*, 1979, ch. 5). Tongue `p` is entered with a
//! multiplier through `(−1)^p` for a simple resonance: the principal tongue is a
//! period-doubling one (response at `f_mesh/2`). The SDOF model has one mode, so its
//! tongues are the simple ones of `f_n`; combination resonances need a model with
//! several (e.g. the 6DOF model of docs/model.md §9).

use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;
use core::f64::consts::PI;

use crate::model::GearModel;

/// One predicted parametric resonance.
#[derive(Clone, Debug, PartialEq)]
pub struct Resonance {
    /// Order `p ≥ 1`.
    pub p: u32,
    /// The modes `(i, j)`; `i == j` for a simple resonance.
    pub modes: (usize, usize),
    /// Mesh frequency at the resonance, Hz.
    pub mesh_hz: f64,
    /// Pinion speed at the resonance, `60 f_mesh / z_p`, rpm.
    pub rpm: f64,
}

impl Resonance {
    /// A short label: `2f_n` (principal), `2f_n/3`, `(f_1+f_2)/2`; `names[i]` names
    /// mode `i` (e.g. `"n"` for the SDOF mode).
    pub fn label(&self, names: &[&str]) -> String {
        let name = |i: usize| {
            names
                .get(i)
                .map_or_else(|| format!("{}", i + 1), |s| (*s).into())
        };
        let (i, j) = self.modes;
        let base = if i == j {
            format!("2f_{}", name(i))
        } else {
            format!("(f_{}+f_{})", name(i), name(j))
        };
        if self.p == 1 {
            base
        } else {
            format!("{base}/{}", self.p)
        }
    }
}

/// The resonances of orders `1..=max_p` of the natural frequencies `natural_hz` (Hz) for
/// a pinion with `pinion_teeth`, sorted by decreasing speed.
pub fn parametric_resonances(natural_hz: &[f64], pinion_teeth: u32, max_p: u32) -> Vec<Resonance> {
    let mut out = Vec::new();
    for p in 1..=max_p {
        for i in 0..natural_hz.len() {
            for j in i..natural_hz.len() {
                let mesh_hz = (natural_hz[i] + natural_hz[j]) / f64::from(p);
                out.push(Resonance {
                    p,
                    modes: (i, j),
                    mesh_hz,
                    rpm: 60.0 * mesh_hz / f64::from(pinion_teeth),
                });
            }
        }
    }
    out.sort_by(|a, b| b.rpm.total_cmp(&a.rpm));
    out
}

/// The SDOF natural frequency with the mean of the actual coefficient,
/// `f_n = sqrt(mean(K)/m_e)/(2π)` Hz (`K` including the friction factor, so it moves with
/// `μ`; docs/model.md §8 uses the mean mesh stiffness `k_m` instead, the same for
/// `μ = 0`).
pub fn sdof_natural_hz(model: &GearModel) -> f64 {
    libm::sqrt(model.k_total.mean().max(0.0) / model.m_e) / (2.0 * PI)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn simple_and_combination_resonances() {
        let r = parametric_resonances(&[1000.0, 1500.0], 20, 2);
        // p = 1: 2000, 2500, 3000 Hz; p = 2: 1000, 1250, 1500 Hz
        assert_eq!(r.len(), 6);
        assert_eq!(r[0].modes, (1, 1));
        assert!((r[0].mesh_hz - 3000.0).abs() < 1e-12);
        assert!((r[0].rpm - 9000.0).abs() < 1e-9);
        assert_eq!(r[0].label(&["1", "2"]), "2f_2");
        let comb = r.iter().find(|x| x.modes == (0, 1) && x.p == 2).unwrap();
        assert!((comb.mesh_hz - 1250.0).abs() < 1e-12);
        assert_eq!(comb.label(&["1", "2"]), "(f_1+f_2)/2");
        assert_eq!(r.last().unwrap().label(&["n"]), "2f_n/2");
    }
}
