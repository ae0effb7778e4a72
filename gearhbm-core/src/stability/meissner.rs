//! Meissner's equation: the exact Floquet problem of a rectangular-wave mesh stiffness
//! without friction (docs/stability.md, "The exact case").
//!
//! With `[mesh.stiffness] kind = "rectangular"` every pair in contact has the stiffness
//! `k` and the damping `c = 2ζ sqrt(k m_e)`, so with `μ = 0` the coefficients of the
//! SDOF equation are piecewise constant over one mesh cycle: `S + 1` pairs carry the
//! load for `0 ≤ τ < σ − S`, `S` pairs for the rest of the cycle (`σ` the contact ratio,
//! `S = floor(σ)`, docs/model.md §2). On piece `j` with `n_j` pairs the state
//! `x = (δ, δ′)` obeys `x′ = A_j x`,
//!
//! ```text
//! A_j = [[0, 1], [−t_c² n_j k/m_e, −t_c n_j c/m_e]]
//! ```
//!
//! whose solution over a piece of length `Δ_j` is `exp(A_j Δ_j)`, so the monodromy is
//! the product `Φ = exp(A_2 Δ_2) exp(A_1 Δ_1)` and the multipliers are the roots of
//! `μ² − tr Φ μ + det Φ = 0`. The 2×2 exponentials are in closed form ([`expm2`]), so
//! this module is independent of the numerical integrator of [`crate::time`]; it is the
//! exact reference its stability maps are tested against.

use libm::{cos, cosh, exp, sin, sinh, sqrt};

use crate::error::{Error, Result};
use crate::model::GearModel;
use crate::stiffness::StiffnessInput;

/// A 2×2 matrix, `m[row][column]`.
pub type Mat2 = [[f64; 2]; 2];

/// `a b`.
pub fn mul2(a: &Mat2, b: &Mat2) -> Mat2 {
    [
        [
            a[0][0] * b[0][0] + a[0][1] * b[1][0],
            a[0][0] * b[0][1] + a[0][1] * b[1][1],
        ],
        [
            a[1][0] * b[0][0] + a[1][1] * b[1][0],
            a[1][0] * b[0][1] + a[1][1] * b[1][1],
        ],
    ]
}

/// `exp(A t)` of a constant 2×2 matrix in closed form. With `m = tr A / 2` and
/// `B = A − m I`, Cayley–Hamilton gives `B² = q I`, `q = m² − det A`, so
///
/// ```text
/// exp(A t) = e^{m t} (C(t) I + S(t) B),
/// C = cosh(√q t), S = sinh(√q t)/√q      (q > 0)
/// C = cos(√−q t), S = sin(√−q t)/√−q     (q < 0)
/// ```
///
/// and near `q t² = 0` the Taylor series of both (the limit `C = 1`, `S = t`).
pub fn expm2(a: &Mat2, t: f64) -> Mat2 {
    let m = 0.5 * (a[0][0] + a[1][1]);
    let hd = 0.5 * (a[0][0] - a[1][1]);
    // q = m² − det A = ((a − d)/2)² + b c, without the cancellation of m² − det
    let q = hd * hd + a[0][1] * a[1][0];
    let z = q * t * t;
    let (c, s) = if z.abs() < 1e-6 {
        // C = Σ z^k/(2k)!, S = t Σ z^k/(2k+1)!: four terms leave an error below 1e-26
        (
            1.0 + z / 2.0 * (1.0 + z / 12.0 * (1.0 + z / 30.0)),
            t * (1.0 + z / 6.0 * (1.0 + z / 20.0 * (1.0 + z / 42.0))),
        )
    } else if q > 0.0 {
        let r = sqrt(q);
        (cosh(r * t), sinh(r * t) / r)
    } else {
        let r = sqrt(-q);
        (cos(r * t), sin(r * t) / r)
    };
    let e = exp(m * t);
    [
        [e * (c + s * hd), e * s * a[0][1]],
        [e * s * a[1][0], e * (c - s * hd)],
    ]
}

/// Largest modulus of the eigenvalues of `phi`, the roots of `μ² − tr μ + det = 0`.
pub fn max_modulus(phi: &Mat2) -> f64 {
    let half_tr = 0.5 * (phi[0][0] + phi[1][1]);
    let hd = 0.5 * (phi[0][0] - phi[1][1]);
    let disc = hd * hd + phi[0][1] * phi[1][0];
    if disc >= 0.0 {
        half_tr.abs() + sqrt(disc)
    } else {
        let det = phi[0][0] * phi[1][1] - phi[0][1] * phi[1][0];
        sqrt(det.max(0.0))
    }
}

/// The rectangular-wave SDOF gear equation without friction, in closed form.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RectangularWave {
    /// Pinion teeth `z_p` (the mesh period is `t_c = 60/(z_p n)` s at `n` rpm).
    pub pinion_teeth: u32,
    /// Contact ratio `σ` (not an integer).
    pub contact_ratio: f64,
    /// Stiffness of one pair in contact `k`, N/m.
    pub k_pair: f64,
    /// Mesh damping ratio `ζ` of `c = 2ζ sqrt(k m_e)`.
    pub damping_ratio: f64,
    /// Effective mass `m_e`, kg.
    pub m_e: f64,
}

impl RectangularWave {
    /// The exact problem of `model`: refused unless its stiffness is
    /// `kind = "rectangular"` and `μ = 0` (otherwise `K`, `C` are not piecewise constant).
    pub fn of_model(model: &GearModel) -> Result<Self> {
        let StiffnessInput::Rectangular { k } = model.input.stiffness else {
            return Err(Error::invalid(
                "mesh.stiffness.kind",
                "the closed form needs a rectangular-wave stiffness (kind = \"rectangular\")",
            ));
        };
        if model.input.friction_coefficient != 0.0 {
            return Err(Error::invalid(
                "mesh.friction_coefficient",
                "the closed form needs μ = 0 (friction makes K and C vary within a piece)",
            ));
        }
        Ok(RectangularWave {
            pinion_teeth: model.input.pair.pinion_teeth,
            contact_ratio: model.geometry.contact_ratio,
            k_pair: k,
            damping_ratio: model.input.damping_ratio,
            m_e: model.m_e,
        })
    }

    /// The pieces of one mesh cycle: `(pairs in contact, length in τ)`.
    pub fn pieces(&self) -> [(f64, f64); 2] {
        let s = libm::floor(self.contact_ratio);
        let d1 = self.contact_ratio - s;
        [(s + 1.0, d1), (s, 1.0 - d1)]
    }

    /// The monodromy `Φ = exp(A_2 Δ_2) exp(A_1 Δ_1)` at pinion speed `rpm`.
    pub fn monodromy(&self, rpm: f64) -> Mat2 {
        let t_c = 60.0 / (f64::from(self.pinion_teeth) * rpm);
        let c = 2.0 * self.damping_ratio * sqrt(self.k_pair * self.m_e);
        let mut phi = [[1.0, 0.0], [0.0, 1.0]];
        for (n, len) in self.pieces() {
            let a = [
                [0.0, 1.0],
                [
                    -t_c * t_c * n * self.k_pair / self.m_e,
                    -t_c * n * c / self.m_e,
                ],
            ];
            phi = mul2(&expm2(&a, len), &phi);
        }
        phi
    }

    /// Largest Floquet multiplier modulus at `rpm`.
    pub fn max_multiplier(&self, rpm: f64) -> f64 {
        max_modulus(&self.monodromy(rpm))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::PI;

    /// Taylor series of exp(A t) to 60 terms (A t small enough here for round-off).
    fn expm_series(a: &Mat2, t: f64) -> Mat2 {
        let mut sum = [[1.0, 0.0], [0.0, 1.0]];
        let mut term = sum;
        for k in 1..60 {
            let at = [[a[0][0] * t, a[0][1] * t], [a[1][0] * t, a[1][1] * t]];
            term = mul2(&term, &at);
            for r in 0..2 {
                for c in 0..2 {
                    term[r][c] /= k as f64;
                    sum[r][c] += term[r][c];
                }
            }
        }
        sum
    }

    #[test]
    fn expm2_matches_the_series_in_every_regime() {
        // oscillatory, overdamped, critical (q = 0 exactly), and near-critical
        for a in [
            [[0.0, 1.0], [-9.0, -0.6]],
            [[0.0, 1.0], [-1.0, -5.0]],
            [[0.0, 1.0], [-4.0, -4.0]],
            [[0.0, 1.0], [-4.0, -4.000_001]],
            [[0.3, -1.2], [0.7, -0.1]],
        ] {
            for t in [0.05, 0.4, 1.3] {
                let e = expm2(&a, t);
                let s = expm_series(&a, t);
                for r in 0..2 {
                    for c in 0..2 {
                        // both are round-off accurate; entries are O(1)
                        assert!((e[r][c] - s[r][c]).abs() < 1e-13, "{a:?} {t}: {e:?} {s:?}");
                    }
                }
            }
        }
    }

    /// The classical result for the undamped Meissner equation `x″ + ω_j² x = 0` on two
    /// pieces: `tr Φ = 2 cos a cos b − (ω_1/ω_2 + ω_2/ω_1) sin a sin b`, `a = ω_1 Δ_1`,
    /// `b = ω_2 Δ_2`, and `det Φ = 1`.
    #[test]
    fn undamped_trace_is_the_classical_meissner_formula() {
        let w = RectangularWave {
            pinion_teeth: 28,
            contact_ratio: 1.638,
            k_pair: 9.0e7,
            damping_ratio: 0.0,
            m_e: 0.0573,
        };
        for rpm in [3000.0, 15000.0, 31000.0, 47000.0] {
            let phi = w.monodromy(rpm);
            let t_c = 60.0 / (28.0 * rpm);
            let [(n1, d1), (n2, d2)] = w.pieces();
            let w1 = t_c * sqrt(n1 * w.k_pair / w.m_e);
            let w2 = t_c * sqrt(n2 * w.k_pair / w.m_e);
            let (a, b) = (w1 * d1, w2 * d2);
            let tr = 2.0 * cos(a) * cos(b) - (w1 / w2 + w2 / w1) * sin(a) * sin(b);
            assert!((phi[0][0] + phi[1][1] - tr).abs() < 1e-12, "{rpm}");
            let det = phi[0][0] * phi[1][1] - phi[0][1] * phi[1][0];
            assert!((det - 1.0).abs() < 1e-12);
        }
    }

    /// Damped: Liouville, `det Φ = exp(−∫ t_c C/m_e dτ)`; equal pieces (σ → S would be
    /// refused, so test with the damping alone) reduce to the oscillator.
    #[test]
    fn damped_determinant_is_liouville() {
        let w = RectangularWave {
            pinion_teeth: 28,
            contact_ratio: 1.638,
            k_pair: 9.0e7,
            damping_ratio: 0.05,
            m_e: 0.0573,
        };
        let rpm = 20000.0;
        let phi = w.monodromy(rpm);
        let t_c = 60.0 / (28.0 * rpm);
        let c = 2.0 * 0.05 * sqrt(9.0e7 * 0.0573);
        let integral: f64 = w
            .pieces()
            .iter()
            .map(|(n, d)| t_c * n * c / w.m_e * d)
            .sum();
        let det = phi[0][0] * phi[1][1] - phi[0][1] * phi[1][0];
        assert!((det - exp(-integral)).abs() < 1e-13 * det);
        // the principal tongue of the mean stiffness lies near 2 f_n: unstable there
        let k_mean = w.k_pair * w.contact_ratio;
        let f_n = sqrt(k_mean / w.m_e) / (2.0 * PI);
        let rpm_principal = 60.0 * 2.0 * f_n / 28.0;
        assert!(w.max_multiplier(rpm_principal) > 1.0);
    }

    #[test]
    fn max_modulus_of_real_and_complex_pairs() {
        // eigenvalues 2 and 0.5
        assert!((max_modulus(&[[2.0, 0.0], [0.0, 0.5]]) - 2.0).abs() < 1e-15);
        // -3 and 1
        assert!((max_modulus(&[[-1.0, 2.0], [2.0, -1.0]]) - 3.0).abs() < 1e-15);
        // rotation by 0.3 scaled by 0.9: |μ| = 0.9
        let (c, s) = (0.9 * cos(0.3), 0.9 * sin(0.3));
        assert!((max_modulus(&[[c, -s], [s, c]]) - 0.9).abs() < 1e-15);
    }
}
