//! Dense linear solves that refuse singular or near-singular matrices.

use alloc::string::String;
use alloc::vec::Vec;
use nalgebra::{DMatrix, DVector};

use crate::error::{Error, Result};
use crate::lu::lu_solve_columns;

pub use crate::lu::MIN_RCOND;

/// Size from which [`solve_checked`] factors with faer (blocked, with the SIMD width the
/// machine has) instead of the crate's LU ([`crate::lu::lu_solve_columns`]). Measured on
/// random systems (`cargo bench --bench dense_lu`, one run, 2026-12-24, a 2-core x86-64
/// machine with AVX2 and AVX-512): the crate's LU (panels of four steps by columns, with
/// the condition probe) 1.2× faster than faer's partial-pivoting LU at 65 unknowns (10.0
/// against 12.1 µs), faer's 1.13× faster at 95, 1.22× at 129 and 1.86× at 257. faer
/// works on the matrix's own storage: a copy into faer's aligned columns cost more than it
/// saved (1.2× slower at 129, 3.6× at 257, the copy included).
#[cfg(feature = "std")]
pub const FAER_FROM: usize = 96;

/// Solves `A x = b` with partial pivoting, refused below [`MIN_RCOND`] by the estimated
/// reciprocal condition number of [`crate::lu::lu_solve_columns`] (the same criterion, and
/// the same probe vector, as the fixed-order path); `what` names the matrix in the error.
/// Below [`FAER_FROM`] unknowns (or without feature `std`) the factorisation is
/// [`crate::lu::lu_solve_columns`], from there on faer's.
pub fn solve_checked(a: DMatrix<f64>, b: &DVector<f64>, what: &str) -> Result<DVector<f64>> {
    // over the storage, without an early exit: vectorised, where nalgebra's element
    // iterator and `any` took a fifth of a single-speed solve at 65 unknowns
    if !a
        .as_slice()
        .iter()
        .fold(true, |finite, v| finite & v.is_finite())
    {
        return Err(Error::invalid(what, "the matrix has non-finite entries"));
    }
    let singular = |e: crate::lu::SingularMatrix| Error::Singular {
        what: String::from(what),
        rcond: e.rcond,
    };
    #[cfg(feature = "std")]
    if a.nrows() >= FAER_FROM {
        return solve_faer(&a, b).map_err(singular);
    }
    let mut x: Vec<f64> = b.iter().copied().collect();
    lu_solve_columns(a.as_slice(), &mut x).map_err(singular)?;
    Ok(DVector::from_vec(x))
}

/// [`solve_checked`] by faer's partial-pivoting LU: `x = A⁻¹b` and `y = A⁻¹r` for the
/// probe `r` in one solve with two right-hand sides, then the criterion.
#[cfg(feature = "std")]
fn solve_faer(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
) -> core::result::Result<DVector<f64>, crate::lu::SingularMatrix> {
    use crate::lu::{SingularMatrix, checked_rcond, fill_probe};
    let n = a.nrows();
    let norm1 = crate::lu::column_norm1(a.as_slice(), n);
    if !norm1.is_finite() || norm1 == 0.0 {
        return Err(SingularMatrix { rcond: 0.0 });
    }
    let mut probe = alloc::vec![0.0; n];
    fill_probe(&mut probe);
    let m = faer::MatRef::from_column_major_slice(a.as_slice(), n, n);
    let lu = m.partial_piv_lu();
    let rhs = faer::Mat::<f64>::from_fn(n, 2, |r, c| if c == 0 { b[r] } else { probe[r] });
    let sol = faer::linalg::solvers::Solve::solve(&lu, rhs.as_ref());
    let x: Vec<f64> = (0..n).map(|r| sol[(r, 0)]).collect();
    let norm_x: f64 = x.iter().map(|v| v.abs()).sum();
    let norm_y: f64 = (0..n).map(|r| sol[(r, 1)].abs()).sum();
    let norm_b: f64 = b.iter().map(|v| v.abs()).sum();
    checked_rcond(norm1, norm_b, n as f64, norm_x, norm_y)?;
    Ok(DVector::from_vec(x))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_singular_and_solves_regular() {
        let a =
            DMatrix::from_row_slice(3, 3, &[1.0, 2.0, 3.0, 2.0, 4.0, 6.0 + 1e-15, 0.0, 1.0, 1.0]);
        let b = DVector::from_vec(alloc::vec![1.0, 2.0, 3.0]);
        let e = solve_checked(a, &b, "K_h").unwrap_err();
        assert!(matches!(e, Error::Singular { .. }), "{e}");
        let a = DMatrix::from_row_slice(2, 2, &[2.0, 1.0, 1.0, 3.0]);
        let b = DVector::from_vec(alloc::vec![3.0, 5.0]);
        let x = solve_checked(a, &b, "K_h").unwrap();
        assert!((x[0] - 0.8).abs() < 1e-15 && (x[1] - 1.4).abs() < 1e-15);
    }

    /// Both factorisations of [`solve_checked`] agree, on either side of [`FAER_FROM`]:
    /// the solution to round-off of the condition number, and the refusal of a matrix
    /// singular to round-off.
    #[cfg(feature = "std")]
    #[test]
    fn faer_route_equals_the_scalar_lu() {
        for n in [FAER_FROM - 1, FAER_FROM, 97] {
            let mut random = crate::test_random::TestRandom::new(7);
            let mut rnd = || random.next_centered();
            let a = DMatrix::from_fn(n, n, |r, c| rnd() + if r == c { 3.0 } else { 0.0 });
            let b = DVector::from_fn(n, |_, _| rnd());
            let x = solve_checked(a.clone(), &b, "K_h").unwrap();
            let mut rows = a.transpose();
            let mut y: Vec<f64> = b.iter().copied().collect();
            let mut probe = alloc::vec![0.0; n];
            let rcond = crate::lu::lu_solve_rows(rows.as_mut_slice(), &mut y, &mut probe).unwrap();
            // a diagonally dominant matrix: rcond ~ 0.1, so both are exact to ~1e-15
            let err = x
                .iter()
                .zip(&y)
                .map(|(p, q)| (p - q).abs())
                .fold(0.0, f64::max);
            let scale = y.iter().map(|v| v.abs()).fold(0.0, f64::max);
            assert!(err <= 1e-13 * scale / rcond.min(1.0), "n {n}: {err:e}");
            // the last row made the sum of the others: refused by both
            let mut s = a.clone();
            let sum: Vec<f64> = (0..n)
                .map(|c| (0..n - 1).map(|r| s[(r, c)]).sum())
                .collect();
            for (c, v) in sum.into_iter().enumerate() {
                s[(n - 1, c)] = v;
            }
            let e = solve_checked(s, &b, "K_h").unwrap_err();
            assert!(matches!(e, Error::Singular { .. }), "n {n}: {e}");
        }
    }
}
