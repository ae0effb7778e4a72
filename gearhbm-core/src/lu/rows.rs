//! Step-by-step elimination on a matrix stored by rows, padded to blocks of four
//! columns: the fixed sizes of [`super::lu_solve_padded`] (and of
//! [`super::lu_solve_columns`] at the odd sizes up to 17), where with constant sizes the
//! loops unroll.

use super::pivot;

/// Gaussian elimination with partial pivoting on `m`, `n = x.len()` rows of width `w`
/// (a multiple of 4, at least `n + 2`) holding `[A | b | r | 0…]`, then back
/// substitution: on return `x = A⁻¹b`, `y = A⁻¹r`. `false` on an exactly zero pivot.
/// The contents of `m` are consumed.
// always inlined: with constant `n` and `w` (the fixed solvers) the loops unroll, and
// under `pulp::Arch::dispatch` it must land inside the AVX2 copy
#[inline(always)]
pub(super) fn eliminate(m: &mut [f64], w: usize, x: &mut [f64], y: &mut [f64]) -> bool {
    let n = x.len();
    for k in 0..n {
        let Some(p) = pivot(k, (k..n).map(|i| m[i * w + k])) else {
            return false;
        };
        if p != k {
            let (top, bottom) = m.split_at_mut(p * w);
            let from = k & !3;
            swap_blocks(&mut top[k * w + from..(k + 1) * w], &mut bottom[from..w]);
        }
        let start = (k + 1) & !3;
        let (top, bottom) = m.split_at_mut((k + 1) * w);
        let row_k = &top[k * w..];
        let inv = 1.0 / row_k[k];
        for row in bottom.chunks_exact_mut(w).take(n - k - 1) {
            let f = row[k] * inv;
            if f != 0.0 {
                subtract_blocks(&mut row[start..], &row_k[start..], f);
            }
        }
    }
    // column by column: the updates of the rows above are independent of each other,
    // where a row's dot product would be one chain of dependent additions
    for k in (0..n).rev() {
        let (top, rest) = m.split_at_mut(k * w);
        let row_k = &rest[..w];
        let (xk, yk) = (row_k[n] / row_k[k], row_k[n + 1] / row_k[k]);
        x[k] = xk;
        y[k] = yk;
        for row in top.chunks_exact_mut(w) {
            let u = row[k];
            row[n] -= u * xk;
            row[n + 1] -= u * yk;
        }
    }
    true
}

/// `row -= f · pivot_row`, four columns at a time. All loads of a block come before its
/// stores, so the compiler packs each block into vector registers although it cannot
/// prove that the two rows (of one array) do not overlap.
#[inline(always)]
fn subtract_blocks(row: &mut [f64], pivot_row: &[f64], f: f64) {
    for (r, p) in row.chunks_exact_mut(4).zip(pivot_row.chunks_exact(4)) {
        let (p0, p1, p2, p3) = (p[0], p[1], p[2], p[3]);
        let (r0, r1, r2, r3) = (r[0], r[1], r[2], r[3]);
        r[0] = r0 - f * p0;
        r[1] = r1 - f * p1;
        r[2] = r2 - f * p2;
        r[3] = r3 - f * p3;
    }
}

/// Exchanges two row tails, four columns at a time (see [`subtract_blocks`]).
#[inline(always)]
fn swap_blocks(x: &mut [f64], y: &mut [f64]) {
    for (u, v) in x.chunks_exact_mut(4).zip(y.chunks_exact_mut(4)) {
        let (u0, u1, u2, u3) = (u[0], u[1], u[2], u[3]);
        let (v0, v1, v2, v3) = (v[0], v[1], v[2], v[3]);
        u.copy_from_slice(&[v0, v1, v2, v3]);
        v.copy_from_slice(&[u0, u1, u2, u3]);
    }
}
