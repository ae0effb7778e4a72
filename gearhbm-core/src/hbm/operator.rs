//! The speed-independent parts of a harmonic balance system, and `K_h` at one speed.

use nalgebra::{DMatrix, DVector};

use super::projection::{multiplication_matrix, projection_vector, times_derivative};
use crate::error::Result;
use crate::series::Series;

/// `K_h(Ω_f) = P[K] + Ω_f P[C] D − m_e Ω_f² diag(0, 1, 1, 4, 4, …, N², N²)` and
/// `rhs(t_c) = F_e e_0 + P₀[K ε] + P₀[C ε′]/t_c`, where `Ω_f = 2π/(ν t_c)` is the
/// fundamental (rad/s), `D` differentiates in `ϑ = Ω_f t` and `ε′ = dε/dτ`.
///
/// With `ν = 1`, `Ω_f P[C] D = (1/t_c) P[C] d/dτ` and `m_e Ω_f² n² = (m_e/t_c²) ω_n²`:
/// this is docs/model.md §5's `K_h`. Everything but `Ω_f` is independent of the speed,
/// so a sweep factorises a fresh matrix per speed but assembles nothing twice.
#[derive(Clone, Debug, PartialEq)]
pub struct HarmonicOperator {
    /// Order `N`.
    pub order: usize,
    /// Subharmonic index `ν`.
    pub subharmonic: usize,
    /// Effective mass `m_e`, kg.
    pub m_e: f64,
    /// `P[K]`, N/m.
    pub stiffness: DMatrix<f64>,
    /// `P[C] D`, N s/m (per unit `Ω_f`).
    pub damping: DMatrix<f64>,
    /// `F_e e_0 + P₀[K ε]`, N.
    pub rhs_static: DVector<f64>,
    /// `P₀[C ε′]`, N s (times `1/t_c`).
    pub rhs_rate: DVector<f64>,
}

/// `K_h` and its right-hand side at one speed.
#[derive(Clone, Debug, PartialEq)]
pub struct HarmonicSystem {
    /// Order `N`.
    pub order: usize,
    /// Subharmonic index `ν`.
    pub subharmonic: usize,
    /// `K_h`, rows/columns `[A_0, A_1, B_1, …, A_N, B_N]`, N/m.
    pub matrix: DMatrix<f64>,
    /// Right-hand side, N.
    pub rhs: DVector<f64>,
}

/// The harmonics `(A_q, B_q)`, `q = 0..=2N`, of the coefficients that define an
/// operator, in ϑ-harmonics (exact series for Galerkin, aliased DFT for collocation).
pub struct Coefficients<'a> {
    /// `K`.
    pub k: &'a dyn Fn(usize) -> (f64, f64),
    /// `C`.
    pub c: &'a dyn Fn(usize) -> (f64, f64),
    /// `K ε` (harmonics `0..=N`).
    pub k_eps: &'a dyn Fn(usize) -> (f64, f64),
    /// `C ε′` (harmonics `0..=N`).
    pub c_deps: &'a dyn Fn(usize) -> (f64, f64),
}

impl HarmonicOperator {
    /// Assembles `P[K]`, `P[C] D` and the right-hand sides from the coefficients
    /// (docs/model.md §5; for collocation, Eq. 16a in the same Toeplitz-plus-Hankel form).
    pub fn new(order: usize, nu: usize, m_e: f64, f_e: f64, coef: &Coefficients<'_>) -> Self {
        let mut rhs_static = projection_vector(order, coef.k_eps);
        rhs_static[0] += f_e;
        HarmonicOperator {
            order,
            subharmonic: nu,
            m_e,
            stiffness: multiplication_matrix(order, coef.k),
            damping: times_derivative(&multiplication_matrix(order, coef.c)),
            rhs_static,
            rhs_rate: projection_vector(order, coef.c_deps),
        }
    }

    /// `K_h` and rhs at mesh period `t_c` (s).
    pub fn at(&self, t_c: f64) -> HarmonicSystem {
        self.at_order(self.order, t_c)
    }

    /// `K_h` and rhs of order `n ≤ N` at mesh period `t_c`, built straight from the
    /// leading `(2n+1)` blocks. Valid when the coefficients do not depend on the order
    /// (variant E, Galerkin), since each entry of `P[X]` depends only on its row and
    /// column.
    pub fn at_order(&self, n: usize, t_c: f64) -> HarmonicSystem {
        let n = n.min(self.order);
        let d = 2 * n + 1;
        let w = core::f64::consts::TAU / (self.subharmonic as f64 * t_c);
        let mut matrix = DMatrix::from_fn(d, d, |r, c| {
            self.stiffness[(r, c)] + w * self.damping[(r, c)]
        });
        for q in 1..=n {
            let m = self.m_e * w * w * (q * q) as f64;
            matrix[(2 * q - 1, 2 * q - 1)] -= m;
            matrix[(2 * q, 2 * q)] -= m;
        }
        let inv_tc = 1.0 / t_c;
        let rhs = DVector::from_fn(d, |r, _| self.rhs_static[r] + inv_tc * self.rhs_rate[r]);
        HarmonicSystem {
            order: n,
            subharmonic: self.subharmonic,
            matrix,
            rhs,
        }
    }
}

impl HarmonicSystem {
    /// Solves `K_h Δ = rhs` (consuming the matrix, which the LU overwrites); a singular
    /// or near-singular `K_h` is an error.
    pub fn solve(self) -> Result<Series> {
        let x = super::linsolve::solve_checked(self.matrix, &self.rhs, "K_h")?;
        Ok(Series::from_slice(x.as_slice()))
    }
}
