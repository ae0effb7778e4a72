//! Gauss–Legendre nodes and weights, and the Butcher tableau of the s-stage
//! Gauss–Legendre collocation method ([`GaussLegendre`]).

use super::TimeError;
use alloc::vec;
use alloc::vec::Vec;

/// Largest number of stages accepted (order 2·MAX_STAGES).
pub const MAX_STAGES: usize = 32;

/// The s-stage Gauss–Legendre Runge–Kutta method (order 2s, A-stable, symplectic).
///
/// For `y' = F(u, y)` and a step `h` from `u_0`:
///
/// ```text
/// K_j = F(u_0 + c_j h, y_0 + h Σ_l a_jl K_l),   j = 1..s
/// y_1 = y_0 + h Σ_j b_j K_j
/// ```
///
/// `c_j` are the Gauss–Legendre nodes on [0, 1] (roots of the shifted Legendre polynomial
/// `P_s(2c − 1)`, [`crate::quadrature::gauss_legendre`]), `b_j` the quadrature weights, and
/// `a_jl = ∫₀^{c_j} ℓ_l(t) dt` with `ℓ_l` the Lagrange basis polynomial of the nodes
/// (computed exactly by an s-point Gauss rule on [0, c_j], since `ℓ_l` has degree s − 1).
#[derive(Debug, Clone, PartialEq)]
pub struct GaussLegendre {
    s: usize,
    c: Vec<f64>,
    b: Vec<f64>,
    a: Vec<f64>,
}

impl GaussLegendre {
    /// The method with `s` stages (1 ≤ s ≤ [`MAX_STAGES`]).
    pub fn new(s: usize) -> Result<Self, TimeError> {
        if s == 0 || s > MAX_STAGES {
            return Err(TimeError::InvalidOption {
                name: "stages",
                reason: "must be between 1 and 32",
            });
        }
        // nodes ascending on (0, 1), weights summing to 1
        let (c, b) = crate::quadrature::gauss_legendre(s);
        let mut a = vec![0.0; s * s];
        for j in 0..s {
            for l in 0..s {
                // ∫₀^{c_j} ℓ_l(t) dt by the s-point rule mapped to [0, c_j].
                let mut sum = 0.0;
                for m in 0..s {
                    let t = c[j] * c[m];
                    let mut lag = 1.0;
                    for k in 0..s {
                        if k != l {
                            lag *= (t - c[k]) / (c[l] - c[k]);
                        }
                    }
                    sum += b[m] * lag;
                }
                a[j * s + l] = c[j] * sum;
            }
        }
        Ok(GaussLegendre { s, c, b, a })
    }

    /// Number of stages `s` (the order is `2s`).
    pub fn stages(&self) -> usize {
        self.s
    }

    /// Nodes `c_j` on (0, 1), ascending.
    pub fn nodes(&self) -> &[f64] {
        &self.c
    }

    /// Weights `b_j` (sum 1).
    pub fn weights(&self) -> &[f64] {
        &self.b
    }

    /// Coefficient `a_jl` of the Butcher matrix.
    pub fn a(&self, j: usize, l: usize) -> f64 {
        self.a[j * self.s + l]
    }

    /// Row `j` of the Butcher matrix, `[a_j1, …, a_js]`.
    pub fn a_row(&self, j: usize) -> &[f64] {
        &self.a[j * self.s..(j + 1) * self.s]
    }

    /// The Lagrange basis polynomials of the nodes at `θ`: `out[l] = ℓ_l(θ)` (length s).
    /// The collocation polynomial of a step has derivative `Σ_l K_l ℓ_l(θ)` (per unit step).
    pub fn lagrange(&self, theta: f64, out: &mut [f64]) {
        let c = &self.c;
        for (l, o) in out.iter_mut().enumerate().take(self.s) {
            let mut v = 1.0;
            for k in 0..self.s {
                if k != l {
                    v *= (theta - c[k]) / (c[l] - c[k]);
                }
            }
            *o = v;
        }
    }

    /// Dense-output weights at `θ ∈ [0, 1]`: `out[l] = ∫₀^θ ℓ_l(t) dt` (length s), so that
    /// the collocation polynomial of a step from `y_0` is `u(θ) = y_0 + h Σ_l out[l] K_l`
    /// (`out[l] = a_jl` at `θ = c_j`, `= b_l` at `θ = 1`). Exact: an s-point Gauss rule on
    /// `[0, θ]` integrates the degree-(s−1) `ℓ_l` exactly.
    pub fn dense_weights(&self, theta: f64, out: &mut [f64]) {
        let s = self.s;
        for o in out.iter_mut().take(s) {
            *o = 0.0;
        }
        let mut basis = [0.0; MAX_STAGES];
        for m in 0..s {
            self.lagrange(theta * self.c[m], &mut basis[..s]);
            for l in 0..s {
                out[l] += theta * self.b[m] * basis[l];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Simplifying conditions B(2s) and C(s) hold to round-off (sums of O(1) terms: 1e-14).
    #[test]
    fn order_conditions() {
        for s in [1, 2, 3, 5, 8, 12, 16] {
            let gl = GaussLegendre::new(s).unwrap();
            for k in 1..=2 * s {
                let q: f64 = (0..s)
                    .map(|j| gl.weights()[j] * libm::pow(gl.nodes()[j], (k - 1) as f64))
                    .sum();
                assert!((q - 1.0 / k as f64).abs() < 1e-14, "B({k}) s={s}: {q}");
            }
            for j in 0..s {
                for k in 1..=s {
                    let q: f64 = (0..s)
                        .map(|l| gl.a(j, l) * libm::pow(gl.nodes()[l], (k - 1) as f64))
                        .sum();
                    let exact = libm::pow(gl.nodes()[j], k as f64) / k as f64;
                    assert!((q - exact).abs() < 1e-14, "C({k}) s={s} j={j}");
                }
            }
        }
    }

    /// The dense weights reproduce the tableau at the nodes and the weights at θ = 1, and
    /// integrate `t^{k−1}` exactly to `θ^k/k` (round-off of O(1) sums: 1e-14).
    #[test]
    fn dense_weights_are_the_tableau_at_the_nodes() {
        for s in [1, 3, 8] {
            let gl = GaussLegendre::new(s).unwrap();
            let mut w = vec![0.0; s];
            for j in 0..s {
                gl.dense_weights(gl.nodes()[j], &mut w);
                for l in 0..s {
                    assert!((w[l] - gl.a(j, l)).abs() < 1e-14);
                }
            }
            gl.dense_weights(1.0, &mut w);
            for l in 0..s {
                assert!((w[l] - gl.weights()[l]).abs() < 1e-14);
            }
            let theta = 0.37;
            gl.dense_weights(theta, &mut w);
            for k in 1..=s {
                let q: f64 = (0..s)
                    .map(|l| w[l] * libm::pow(gl.nodes()[l], (k - 1) as f64))
                    .sum();
                assert!((q - libm::pow(theta, k as f64) / k as f64).abs() < 1e-14);
            }
        }
    }

    #[test]
    fn two_stage_tableau() {
        // Hammer–Hollingsworth: c = 1/2 ∓ √3/6, a = [[1/4, 1/4 − √3/6], [1/4 + √3/6, 1/4]].
        let gl = GaussLegendre::new(2).unwrap();
        let r = 3f64.sqrt() / 6.0;
        assert!((gl.nodes()[0] - (0.5 - r)).abs() < 1e-15);
        assert!((gl.a(0, 1) - (0.25 - r)).abs() < 1e-15);
        assert!((gl.a(1, 0) - (0.25 + r)).abs() < 1e-15);
        assert!((gl.a(1, 1) - 0.25).abs() < 1e-15);
        assert!(GaussLegendre::new(0).is_err());
        assert!(GaussLegendre::new(33).is_err());
    }
}
