//! Dense linear solves that refuse singular or near-singular matrices.

use alloc::string::String;
use alloc::vec;
use alloc::vec::Vec;
use nalgebra::{DMatrix, DVector};

use crate::error::{Error, Result};
use crate::lu::lu_solve_rows;

pub use crate::lu::MIN_RCOND;

/// Solves `A x = b` by the one LU of the crate ([`crate::lu::lu_solve_rows`]:
/// partial pivoting, refused below [`MIN_RCOND`] by its estimated reciprocal condition
/// number, the same criterion as the fixed-order path); `what` names the matrix in the
/// error.
pub fn solve_checked(a: DMatrix<f64>, b: &DVector<f64>, what: &str) -> Result<DVector<f64>> {
    let n = a.nrows();
    if a.iter().any(|v| !v.is_finite()) {
        return Err(Error::invalid(what, "the matrix has non-finite entries"));
    }
    // nalgebra stores columns; the transpose's storage is the rows of `a`
    let mut rows = a.transpose();
    let mut x: Vec<f64> = b.iter().copied().collect();
    let mut probe = vec![0.0; n];
    lu_solve_rows(rows.as_mut_slice(), &mut x, &mut probe).map_err(|e| Error::Singular {
        what: String::from(what),
        rcond: e.rcond,
    })?;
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
}
