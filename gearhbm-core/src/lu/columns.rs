//! Elimination on a matrix stored by columns, in panels of four steps: the run-time sizes
//! of [`super::lu_solve_columns`].

use super::pivot;

/// Gaussian elimination with partial pivoting on `m`, `n = x.len()`: `n + 2` columns of
/// `n` entries, one after the other, holding `[A | b | r]`, then back substitution: on
/// return `x = A⁻¹b`, `y = A⁻¹r`. `false` on an exactly zero pivot. The contents of `m`
/// are consumed.
///
/// The matrix is stored by columns so that the work of every step runs down contiguous
/// columns: the pivot search, the multipliers `a_ik · (1/a_kk)` (one division per step),
/// and the updates. The steps go in panels of [`PANEL`] columns: a panel's columns are
/// factored one after the other, each first brought up to date with the panel's earlier
/// steps, and then every column right of the panel (with `b` and `r`) is updated by all
/// of the panel's steps in one pass, `a_ij − f_ik a_kj − f_i,k+1 a_k+1,j − …` in the order
/// of the steps. Every entry sees the same operations in the same order as in
/// step-by-step elimination, so the result is that of [`super::rows::eliminate`] to the
/// bit (tested). Measured in docs/performance.md, "Dense LU".
// always inlined: under `pulp::Arch::dispatch` it must land inside the AVX2 copy
#[inline(always)]
pub(super) fn eliminate(m: &mut [f64], x: &mut [f64], y: &mut [f64]) -> bool {
    let n = x.len();
    let columns = n + 2;
    for k0 in (0..n).step_by(PANEL) {
        let end = (k0 + PANEL).min(n);
        for k in k0..end {
            let (left, right) = m.split_at_mut(k * n);
            let col = &mut right[..n];
            apply_steps(col, &left[k0 * n..], k0, k);
            let Some(p) = pivot(k, col[k..].iter().copied()) else {
                return false;
            };
            if p != k {
                // the panel's multipliers and everything right of them; the columns of
                // earlier panels are never read again
                for col in m[k0 * n..columns * n].chunks_exact_mut(n) {
                    col.swap(k, p);
                }
            }
            let col = &mut m[k * n..(k + 1) * n];
            let inv = 1.0 / col[k];
            for v in &mut col[k + 1..] {
                *v *= inv;
            }
        }
        let (left, right) = m.split_at_mut(end * n);
        let panel = &left[k0 * n..];
        for col in right[..(columns - end) * n].chunks_exact_mut(n) {
            if end - k0 == PANEL {
                update_by_panel(col, panel, k0);
            } else {
                apply_steps(col, panel, k0, end);
            }
        }
    }
    // column by column: the updates of the entries above are independent of each other,
    // where a row's dot product would be one chain of dependent additions
    let (a, rhs) = m.split_at_mut(n * n);
    let (b, r) = rhs.split_at_mut(n);
    for k in (0..n).rev() {
        let col = &a[k * n..(k + 1) * n];
        let (xk, yk) = (b[k] / col[k], r[k] / col[k]);
        x[k] = xk;
        y[k] = yk;
        for ((u, b), r) in col[..k].iter().zip(&mut b[..k]).zip(&mut r[..k]) {
            *b -= u * xk;
            *r -= u * yk;
        }
    }
    true
}

/// Steps of elimination taken together by [`eliminate`].
const PANEL: usize = 4;

/// Steps `k0..upto` of the panel whose columns (multipliers below the diagonal) start
/// `panel`, applied to the column `col`, one step after the other: `col_i −= f_is col_s`
/// for the rows `i > s`, where `col_s` has had the steps before `s`.
#[inline(always)]
fn apply_steps(col: &mut [f64], panel: &[f64], k0: usize, upto: usize) {
    let n = col.len();
    for s in k0..upto {
        let f = &panel[(s - k0) * n..(s - k0 + 1) * n];
        let (top, below) = col.split_at_mut(s + 1);
        let u = top[s];
        for (v, f) in below.iter_mut().zip(&f[s + 1..]) {
            *v -= f * u;
        }
    }
}

/// The four steps of the panel at `k0` (multipliers in the columns that start `panel`)
/// applied to the column `col` right of it: first within the panel's rows (a triangle),
/// then below it in one pass, each entry `(((v − f_0 u_0) − f_1 u_1) − f_2 u_2) − f_3 u_3`,
/// the steps' order of step-by-step elimination.
#[inline(always)]
fn update_by_panel(col: &mut [f64], panel: &[f64], k0: usize) {
    let n = col.len();
    let end = k0 + PANEL;
    let (f0, rest) = panel.split_at(n);
    let (f1, rest) = rest.split_at(n);
    let (f2, f3) = rest.split_at(n);
    // written out: as loops of 3, 2 and 1 entries their overheads cost more than the rest
    // (and an 8-step panel, its triangle and in-panel steps, was 1.5× slower at 65
    // unknowns)
    let f = |c: &[f64]| -> [f64; PANEL] { [c[k0], c[k0 + 1], c[k0 + 2], c[k0 + 3]] };
    let (g0, g1, g2) = (f(f0), f(f1), f(f2));
    let mut u = f(col);
    u[1] -= g0[1] * u[0];
    u[2] -= g0[2] * u[0];
    u[3] -= g0[3] * u[0];
    u[2] -= g1[2] * u[1];
    u[3] -= g1[3] * u[1];
    u[3] -= g2[3] * u[2];
    col[k0..end].copy_from_slice(&u);
    let rows = col[end..]
        .iter_mut()
        .zip(&f0[end..])
        .zip(&f1[end..])
        .zip(&f2[end..])
        .zip(&f3[end..n]);
    for ((((v, a), b), c), d) in rows {
        *v = (((*v - a * u[0]) - b * u[1]) - c * u[2]) - d * u[3];
    }
}
