//! The exact coefficient series of variant E (docs/model.md §5), computed to the
//! harmonics the orders actually tried need and extended on demand.
//!
//! Every entry of `P[X]` depends only on its row and column (Toeplitz-plus-Hankel in the
//! coefficients of `X`), so the system of a larger order extends that of a smaller one:
//! what has to be kept is the coefficient series, `O(N)` numbers, never the `(2N+1)²`
//! matrices of the largest order allowed. The automatic order assembles `K_h` straight
//! from these series at each order it tries; the doubling sequence of orders computes
//! series that add up to at most twice the last.

use alloc::sync::Arc;
use alloc::vec::Vec;

use super::galerkin::{CoefficientSeries, theta_coef};
use super::memo::Memo;
use super::operator::{HarmonicOperator, HarmonicSystem};
use super::options::Variant;
use super::projection::{harmonic_matrix, projection_vector};
use crate::error::Result;
use crate::model::GearModel;

/// Order from which [`ExactSeries::solve`] goes iterative: measured on nasa-like at 150,
/// 300 and 500 rpm (`benches/iterative.rs`, 2026-12-23), BiCGStab with the banded
/// preconditioner needs 5–7 iterations at every order, and with its FFT products it is
/// faster than faer's dense LU (assembly included) from N = 64 on: 0.13–0.15 against
/// 0.18 ms at 64, 0.26–0.28 against 0.85 ms at 128, 0.54–0.61 against 4.6–6.9 ms at 256;
/// at N = 32 the LU is faster (0.045 against 0.057–0.070 ms).
pub const ITERATIVE_FROM: usize = 64;

/// The exact series of `K`, `C` (to `2h` mesh harmonics) and `K ε`, `C ε′` (to `h`), for
/// `h` the powers of two that the orders asked for need, each computed once. Thread-safe
/// with feature `std`.
///
/// Each request is served from the series of the smallest power of two `h ≥` the
/// harmonics it needs, never from a larger one that happens to be cached: the quadrature
/// of the damping's coefficients depends (at round-off) on the highest harmonic computed,
/// and this keeps every result independent of what was solved before it (a sweep in
/// parallel is bit-identical to the serial one, and to single solves).
pub struct ExactSeries<'a> {
    model: &'a GearModel,
    /// The series by their power of two `h`.
    series: Memo<usize, CoefficientSeries>,
    /// The speed-independent `P[K]`, `P[C] D` per `(order, ν)` below [`ITERATIVE_FROM`]
    /// (at most `2 (2N+1)²` numbers each), so that a solve at another speed only
    /// combines them (`O(N²)` additions instead of the products' assembly).
    operators: Memo<(usize, usize), HarmonicOperator>,
}

impl<'a> ExactSeries<'a> {
    /// Nothing computed yet; refuses a model whose products cannot be formed.
    pub fn new(model: &'a GearModel) -> Result<Self> {
        let s = CoefficientSeries::new(model, Variant::Exact, 1)?;
        Ok(ExactSeries {
            model,
            series: Memo::with(alloc::vec![(1, Arc::new(s))]),
            operators: Memo::with(Vec::new()),
        })
    }

    /// The model.
    pub fn model(&self) -> &'a GearModel {
        self.model
    }

    /// The series to mesh harmonic `h.next_power_of_two()` (`K`, `C` to twice that).
    pub fn to_harmonic(&self, h: usize) -> Result<Arc<CoefficientSeries>> {
        let h = h.max(1).next_power_of_two();
        self.series
            .get_or_make(h, || CoefficientSeries::new(self.model, Variant::Exact, h))
    }

    /// `K_h` and rhs of order `n` (ϑ-harmonics) with subharmonic index `nu` at mesh period
    /// `t_c` (s): below [`ITERATIVE_FROM`] from the kept operator of that order (the same
    /// matrices a sweep's direct route solves), from there on assembled in one pass from
    /// the series (no `P[K]`, `P[C]` of that size kept).
    pub fn system(&self, n: usize, nu: usize, t_c: f64) -> Result<HarmonicSystem> {
        if n < ITERATIVE_FROM {
            let op = self
                .operators
                .get_or_make((n, nu), || self.operator(n, nu))?;
            return Ok(op.at(t_c));
        }
        let s = self.to_harmonic(n.div_ceil(nu))?;
        let sub = |x: &crate::series::Series, q: usize| theta_coef(x, q, nu);
        let w = core::f64::consts::TAU / (nu as f64 * t_c);
        let matrix = harmonic_matrix(n, &|q| sub(&s.k, q), &|q| sub(&s.c, q), w, self.model.m_e);
        let mut rhs = projection_vector(n, &|q| sub(&s.k_eps, q));
        rhs[0] += self.model.f_e;
        let rate = projection_vector(n, &|q| sub(&s.c_deps, q));
        rhs.axpy(1.0 / t_c, &rate, 1.0);
        Ok(HarmonicSystem {
            order: n,
            subharmonic: nu,
            matrix,
            rhs,
        })
    }

    /// `δ` of order `n` with subharmonic index `nu` at mesh period `t_c` (s): from
    /// [`ITERATIVE_FROM`] on (with feature `std`, and damping) by BiCGStab with FFT
    /// products ([`super::iterative`]), 1.4× faster than the dense LU at N = 64, 3× at
    /// 128, 8–13× at 256, 30× at 512;
    /// otherwise, or when BiCGStab does not converge, by the checked dense LU.
    pub fn solve(&self, n: usize, nu: usize, t_c: f64) -> Result<crate::series::Series> {
        self.solve_from(n, nu, t_c, None)
    }

    /// [`ExactSeries::solve`], the iterative solve starting from `guess` (the answer at a
    /// lower order, as the automatic order has it; ignored by the dense LU).
    pub fn solve_from(
        &self,
        n: usize,
        nu: usize,
        t_c: f64,
        guess: Option<&crate::series::Series>,
    ) -> Result<crate::series::Series> {
        #[cfg(feature = "std")]
        if n >= ITERATIVE_FROM
            && let Some(delta) =
                self.solve_iterative(n, nu, t_c, guess.map(|g| g.to_vec()).as_deref())?
        {
            return Ok(crate::series::Series::from_slice(&delta));
        }
        #[cfg(not(feature = "std"))]
        let _ = guess;
        self.system(n, nu, t_c)?.solve()
    }

    /// BiCGStab with FFT products from `guess` (a `Δ` of order ≤ `n`, `None`: from zero);
    /// `None` without damping (no margin from an undamped resonance for the residual to
    /// bound the error) or without convergence.
    #[cfg(feature = "std")]
    pub fn solve_iterative(
        &self,
        n: usize,
        nu: usize,
        t_c: f64,
        guess: Option<&[f64]>,
    ) -> Result<Option<Vec<f64>>> {
        let s = self.to_harmonic(n.div_ceil(nu))?;
        if s.c.mean.is_nan() || s.c.mean <= 0.0 {
            return Ok(None);
        }
        let w = core::f64::consts::TAU / (nu as f64 * t_c);
        let op = super::iterative::FftOperator::new(
            n,
            &|q| theta_coef(&s.k, q, nu),
            &|q| theta_coef(&s.c, q, nu),
            w,
            self.model.m_e,
        );
        let mut rhs = projection_vector(n, &|q| theta_coef(&s.k_eps, q, nu));
        rhs[0] += self.model.f_e;
        rhs.axpy(
            1.0 / t_c,
            &projection_vector(n, &|q| theta_coef(&s.c_deps, q, nu)),
            1.0,
        );
        Ok(op
            .solve_from(rhs.as_slice(), guess.unwrap_or(&[]))
            .map(|sol| sol.delta))
    }

    /// The speed-independent operator of order `n` (the matrices `P[K]`, `P[C] D`), for
    /// the callers that need them (sweeps by eigendecomposition).
    pub fn operator(&self, n: usize, nu: usize) -> Result<HarmonicOperator> {
        Ok(self
            .to_harmonic(n.div_ceil(nu))?
            .operator(self.model, n, nu))
    }
}
