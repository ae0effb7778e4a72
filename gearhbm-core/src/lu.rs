//! The dense LU of every harmonic-balance solve, with its one singularity criterion:
//! row-major, in place, no allocation, `no_std`. The generated fixed-order solvers call it on stack arrays
//! ([`lu_solve`]), the run-time harmonic balance on its `K_h` and Jacobians
//! ([`crate::hbm::linsolve::solve_checked`]), so a speed is refused as singular by the
//! same rule whichever path solves it. (The time-domain integrator's stage systems, a
//! few unknowns factored once for several right-hand sides, keep their own small LU in
//! `time`.)
//!
//! Written here rather than taken from nalgebra so that the generated solvers need
//! nothing but `core` (no `libm` feature wiring, no `SMatrix` in the generated API) and
//! their stack use is one `D×D` array.

/// Below this estimated reciprocal condition number a solve is refused: the solution
/// would have lost more than 12 of its 16 significant digits. In harmonic balance that
/// happens only at (or within round-off of) an undamped resonance.
pub const MIN_RCOND: f64 = 1e-12;

/// The matrix is singular, nearly so (estimated reciprocal 1-norm condition number below
/// [`MIN_RCOND`]), or has non-finite entries (`rcond = 0`).
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error(
    "singular or nearly singular harmonic matrix (estimated reciprocal condition number {rcond:.3e} < {MIN_RCOND:e})"
)]
pub struct SingularMatrix {
    /// The estimated reciprocal 1-norm condition number (0 for an exactly singular or
    /// non-finite matrix).
    pub rcond: f64,
}

fn abs(x: f64) -> f64 {
    if x < 0.0 { -x } else { x }
}

/// Solves `a x = b` in place for a fixed size `D`: on return `b` holds `x` and `a` its LU
/// factors. The criterion is that of [`lu_solve_rows`].
pub fn lu_solve<const D: usize>(
    a: &mut [[f64; D]; D],
    b: &mut [f64; D],
) -> Result<f64, SingularMatrix> {
    let mut probe = [0.0; D];
    lu_solve_rows(a.as_flattened_mut(), b, &mut probe)
}

/// Solves `A x = b` in place, `A` the `n × n` matrix stored row by row in `a` (`n =
/// b.len()`), by Gaussian elimination with partial pivoting; on return `b` holds `x`, `a`
/// the LU factors and `probe` (length `n`, any contents) scratch. Returns the estimated
/// reciprocal 1-norm condition number
///
/// `rcond = 1 / (‖A‖₁ · max_{v ∈ {b, r}} ‖A⁻¹v‖₁ / ‖v‖₁)`
///
/// with `r` a fixed pseudo-random sign vector: `max …` is a lower bound of `‖A⁻¹‖₁` that
/// is large whenever `A` is nearly singular, since `r` has a component along the smallest
/// singular direction. Refuses ([`SingularMatrix`]) an exactly zero pivot, non-finite
/// entries or results, and `rcond < MIN_RCOND`. The estimate costs two extra triangular
/// solves, `O(n²)` beside the `O(n³)` elimination.
///
/// # Panics
/// If `a.len() != n²` or `probe.len() != n` (a programming error, not user data).
// always inlined so that in `lu_solve::<D>` the size is a constant the loops unroll on
#[inline(always)]
pub fn lu_solve_rows(
    a: &mut [f64],
    b: &mut [f64],
    probe: &mut [f64],
) -> Result<f64, SingularMatrix> {
    let n = b.len();
    assert!(a.len() == n * n && probe.len() == n, "lu_solve_rows: sizes");
    let singular = SingularMatrix { rcond: 0.0 };
    let mut norm1 = 0.0f64;
    for j in 0..n {
        let mut s = 0.0;
        for i in 0..n {
            s += abs(a[i * n + j]);
        }
        norm1 = norm1.max(s);
    }
    if !norm1.is_finite() || norm1 == 0.0 {
        return Err(singular);
    }
    fill_probe(probe);
    let norm_b: f64 = b.iter().map(|v| abs(*v)).sum();
    let norm_r = n as f64;
    for k in 0..n {
        let mut p = k;
        for i in k + 1..n {
            if abs(a[i * n + k]) > abs(a[p * n + k]) {
                p = i;
            }
        }
        if a[p * n + k] == 0.0 {
            return Err(singular);
        }
        if p != k {
            for j in 0..n {
                a.swap(k * n + j, p * n + j);
            }
            b.swap(k, p);
            probe.swap(k, p);
        }
        let (upper, lower) = a.split_at_mut((k + 1) * n);
        let row_k = &upper[k * n..];
        let pivot = row_k[k];
        for (i, row_i) in lower.chunks_exact_mut(n).enumerate() {
            let f = row_i[k] / pivot;
            if f != 0.0 {
                row_i[k] = f;
                for (x, y) in row_i[k + 1..].iter_mut().zip(&row_k[k + 1..]) {
                    *x -= f * y;
                }
                b[k + 1 + i] -= f * b[k];
                probe[k + 1 + i] -= f * probe[k];
            }
        }
    }
    for k in (0..n).rev() {
        let row = &a[k * n..(k + 1) * n];
        let (mut sb, mut sr) = (0.0, 0.0);
        for j in k + 1..n {
            sb += row[j] * b[j];
            sr += row[j] * probe[j];
        }
        b[k] = (b[k] - sb) / row[k];
        probe[k] = (probe[k] - sr) / row[k];
    }
    let norm_x: f64 = b.iter().map(|v| abs(*v)).sum();
    let norm_y: f64 = probe.iter().map(|v| abs(*v)).sum();
    checked_rcond(norm1, norm_b, norm_r, norm_x, norm_y)
}

/// The probe `r` of [`lu_solve_rows`]: a fixed pseudo-random sequence of signs (xorshift),
/// the same for every solver that applies the criterion.
#[inline(always)]
pub fn fill_probe(probe: &mut [f64]) {
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    for p in probe.iter_mut() {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        *p = if state & 1 == 0 { 1.0 } else { -1.0 };
    }
}

/// The criterion of [`lu_solve_rows`] from the 1-norms of `A`, `b`, `r`, `x = A⁻¹b` and
/// `y = A⁻¹r`.
#[inline(always)]
pub fn checked_rcond(
    norm1: f64,
    norm_b: f64,
    norm_r: f64,
    norm_x: f64,
    norm_y: f64,
) -> Result<f64, SingularMatrix> {
    let mut inv_norm = norm_y / norm_r;
    if norm_b > 0.0 {
        inv_norm = inv_norm.max(norm_x / norm_b);
    }
    let rcond = if inv_norm.is_finite() && inv_norm > 0.0 {
        1.0 / (norm1 * inv_norm)
    } else {
        0.0
    };
    if !norm_x.is_finite() || rcond.is_nan() || rcond < MIN_RCOND {
        return Err(SingularMatrix { rcond });
    }
    Ok(rcond)
}

/// Copy an `R×C` block into `m` at row `r0`, column `c0` (used by generated `assemble`).
#[inline]
pub fn place_block<const D: usize, const R: usize, const C: usize>(
    m: &mut [[f64; D]; D],
    r0: usize,
    c0: usize,
    block: &[[f64; C]; R],
) {
    for (i, row) in block.iter().enumerate() {
        m[r0 + i][c0..c0 + C].copy_from_slice(row);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_regular_system_and_estimates_its_condition() {
        // [[2, 1], [1, 3]] x = [3, 5] → x = [0.8, 1.4]; ‖A‖₁ = 4, ‖A⁻¹‖₁ = 4/5, so the
        // exact rcond is 5/16 and the estimate (a lower bound of ‖A⁻¹‖₁) is at or above it
        let mut a = [[2.0, 1.0], [1.0, 3.0]];
        let mut b = [3.0, 5.0];
        let rcond = lu_solve(&mut a, &mut b).unwrap();
        assert!((b[0] - 0.8).abs() < 1e-15 && (b[1] - 1.4).abs() < 1e-15);
        assert!((5.0 / 16.0 - 1e-15..=1.0).contains(&rcond), "{rcond}");
    }

    #[test]
    fn refuses_singular_nearly_singular_and_non_finite() {
        let mut a = [[1.0, 2.0, 3.0], [2.0, 4.0, 6.0 + 1e-15], [0.0, 1.0, 1.0]];
        let mut b = [1.0, 2.0, 3.0];
        assert!(lu_solve(&mut a, &mut b).is_err());
        let mut a = [[0.0; 2]; 2];
        let mut b = [1.0, 1.0];
        assert_eq!(lu_solve(&mut a, &mut b), Err(SingularMatrix { rcond: 0.0 }));
        let mut a = [[1.0, f64::NAN], [0.0, 1.0]];
        let mut b = [1.0, 1.0];
        assert!(lu_solve(&mut a, &mut b).is_err());
    }
}
