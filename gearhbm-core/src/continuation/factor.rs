//! The LU factorisation of the continuation's Newton systems (the Jacobian `R_u`, or the
//! bordered `[R_u R_λ; tᵀ]`), factored once and solved for one or two right-hand sides.
//!
//! nalgebra's unblocked LU below [`BLOCKED_FROM`] unknowns, faer's blocked one (with the
//! SIMD width the machine has, `std` only) from there: measured on this project's 2-core
//! machine, factor and solve of a random diagonally dominant matrix, faer against
//! nalgebra 1.04× as fast at 66 unknowns and 1.9× at 130 (2026-12-23), where its
//! allocations of the factors and scratch no longer cost more than its faster kernel
//! saves. Re-measured on 2026-12-24 (fastest of 5 × 400) the two were even at 130
//! (faer 218 µs, nalgebra 195 µs) and faer ahead at 258 (1.15 against 1.53 ms); the
//! automatic-order continuation of nasa-like-backlash took 112 ms with this threshold
//! and 116 ms with nalgebra throughout (medians of 11 alternating runs), so it stays.

use nalgebra::{DMatrix, DVector};

/// Unknowns from which the factorisation is faer's (the bordered systems of the error
/// estimates at `2N = 64` have 130; the branches at `N ≤ 32` stay below).
#[cfg(feature = "std")]
pub const BLOCKED_FROM: usize = 96;

/// A factored square matrix.
pub enum Factored {
    /// nalgebra's LU with partial pivoting.
    Small(nalgebra::linalg::LU<f64, nalgebra::Dyn, nalgebra::Dyn>),
    /// faer's blocked LU with partial pivoting.
    #[cfg(feature = "std")]
    Blocked(faer::linalg::solvers::PartialPivLu<f64>),
}

impl Factored {
    /// Factors `a` (square).
    pub fn new(a: DMatrix<f64>) -> Self {
        #[cfg(feature = "std")]
        if a.nrows() >= BLOCKED_FROM {
            let n = a.nrows();
            let m = faer::MatRef::from_column_major_slice(a.as_slice(), n, a.ncols());
            return Factored::Blocked(m.partial_piv_lu());
        }
        Factored::Small(a.lu())
    }

    /// `A⁻¹ b`; `None` when `A` is singular (an exactly zero pivot) or the result is not
    /// finite.
    pub fn solve(&self, b: &DVector<f64>) -> Option<DVector<f64>> {
        let x = match self {
            Factored::Small(lu) => lu.solve(b)?,
            #[cfg(feature = "std")]
            Factored::Blocked(lu) => {
                let rhs = faer::MatRef::from_column_major_slice(b.as_slice(), b.len(), 1);
                let sol = faer::linalg::solvers::Solve::solve(lu, rhs);
                DVector::from_fn(b.len(), |r, _| sol[(r, 0)])
            }
        };
        x.iter().all(|v| v.is_finite()).then_some(x)
    }
}

#[cfg(all(test, feature = "std"))]
mod tests {
    use super::*;

    /// Both factorisations solve the same system to round-off, and neither returns a
    /// solution of a singular one (an exactly singular matrix: faer's zero pivot gives
    /// non-finite entries, which are refused).
    #[test]
    fn both_factorisations_agree() {
        for n in [5, BLOCKED_FROM - 1, BLOCKED_FROM, 131] {
            let mut random = crate::test_random::TestRandom::new(11);
            let mut rnd = || random.next_centered();
            let a = DMatrix::from_fn(n, n, |r, c| rnd() + if r == c { 3.0 } else { 0.0 });
            let b = DVector::from_fn(n, |_, _| rnd());
            let x = Factored::new(a.clone()).solve(&b).unwrap();
            // diagonally dominant: the residual is round-off of ‖A‖ ‖x‖ ~ n
            let r = (&a * &x - &b).amax();
            assert!(r < 1e-13 * n as f64, "n {n}: residual {r:e}");
            let y = a.clone().lu().solve(&b).unwrap();
            assert!((x - y).amax() < 1e-13, "n {n}");
            let mut s = a;
            s.row_mut(n - 1).fill(0.0);
            assert!(Factored::new(s).solve(&b).is_none(), "n {n}: singular");
        }
    }
}
