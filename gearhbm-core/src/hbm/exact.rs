//! The exact coefficient series of variant E (docs/model.md §5), computed to the
//! harmonics the orders actually tried need and extended on demand.
//!
//! Every entry of `P[X]` depends only on its row and column (Toeplitz-plus-Hankel in the
//! coefficients of `X`), so the system of a larger order extends that of a smaller one:
//! what has to be kept is the coefficient series, `O(N)` numbers, never the `(2N+1)²`
//! matrices of the largest order allowed. The automatic order assembles `K_h` straight
//! from these series at each order it tries.

use alloc::sync::Arc;

use super::galerkin::{CoefficientSeries, theta_coef};
use super::operator::{HarmonicOperator, HarmonicSystem};
use super::options::Variant;
use super::projection::{harmonic_matrix, projection_vector};
use crate::error::Result;
use crate::model::GearModel;

#[cfg(feature = "std")]
type Cell<T> = std::sync::RwLock<T>;
#[cfg(not(feature = "std"))]
type Cell<T> = core::cell::RefCell<T>;

/// The exact series of `K`, `C` (to `2h` mesh harmonics) and `K ε`, `C ε′` (to `h`),
/// grown by doubling when an order needs more. Thread-safe with feature `std`.
pub struct ExactSeries<'a> {
    model: &'a GearModel,
    cell: Cell<Arc<CoefficientSeries>>,
}

impl<'a> ExactSeries<'a> {
    /// Nothing computed yet beyond the mean.
    pub fn new(model: &'a GearModel) -> Result<Self> {
        let s = CoefficientSeries::new(model, Variant::Exact, 0)?;
        Ok(ExactSeries {
            model,
            cell: Cell::new(Arc::new(s)),
        })
    }

    /// The model.
    pub fn model(&self) -> &'a GearModel {
        self.model
    }

    /// Mesh harmonics `h` that the cached series cover (`K`, `C` to `2h`).
    fn cached(&self) -> Arc<CoefficientSeries> {
        #[cfg(feature = "std")]
        let s = self
            .cell
            .read()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
            .clone();
        #[cfg(not(feature = "std"))]
        let s = self.cell.borrow().clone();
        s
    }

    /// The series to at least mesh harmonic `h` (`K`, `C` to `2h`). A larger request
    /// recomputes them to `max(h, 2 h_cached)`, so a doubling sequence of orders costs at
    /// most twice its last step.
    pub fn to_harmonic(&self, h: usize) -> Result<Arc<CoefficientSeries>> {
        let s = self.cached();
        if s.k_eps.harmonics() >= h {
            return Ok(s);
        }
        let grown = h.max(2 * s.k_eps.harmonics());
        let new = Arc::new(CoefficientSeries::new(self.model, Variant::Exact, grown)?);
        #[cfg(feature = "std")]
        {
            let mut w = self
                .cell
                .write()
                .unwrap_or_else(|poisoned| poisoned.into_inner());
            if w.k_eps.harmonics() < grown {
                *w = new.clone();
            }
        }
        #[cfg(not(feature = "std"))]
        {
            *self.cell.borrow_mut() = new.clone();
        }
        Ok(new)
    }

    /// `K_h` and rhs of order `n` (ϑ-harmonics) with subharmonic index `nu` at mesh period
    /// `t_c` (s), assembled in one pass from the series (no `P[K]`, `P[C]` kept).
    pub fn system(&self, n: usize, nu: usize, t_c: f64) -> Result<HarmonicSystem> {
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

    /// The speed-independent operator of order `n` (the matrices `P[K]`, `P[C] D`), for
    /// the callers that need them (sweeps by eigendecomposition).
    pub fn operator(&self, n: usize, nu: usize) -> Result<HarmonicOperator> {
        Ok(self
            .to_harmonic(n.div_ceil(nu))?
            .operator(self.model, n, nu))
    }
}
