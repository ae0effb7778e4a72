//! The projection `P[X]` of `δ ↦ X δ` onto harmonics `0..N` (docs/model.md §5), and
//! the derivative operator `D`.
//!
//! With the basis `[1, cos ϑ, sin ϑ, …, cos Nϑ, sin Nϑ]` and `X = A_0 + Σ (A_q cos qϑ +
//! B_q sin qϑ)`, the product rules give, for `m, n ≥ 1` (`ā_0 = 2A_0`, `ā_q = A_q`,
//! `b_{−q} = −b_q`):
//!
//! | entry | value |
//! |---|---|
//! | `(0, 0)` | `A_0` |
//! | `(0, A_n)`, `(0, B_n)` | `A_n/2`, `B_n/2` |
//! | `(A_m, 0)`, `(B_m, 0)` | `A_m`, `B_m` |
//! | `(A_m, A_n)` | `½(ā_{|m−n|} + A_{m+n})` |
//! | `(B_m, A_n)` | `½(B_{m+n} + b_{m−n})` |
//! | `(A_m, B_n)` | `½(B_{m+n} + b_{n−m})` |
//! | `(B_m, B_n)` | `½(ā_{|m−n|} − A_{m+n})` |
//!
//! a Toeplitz-plus-Hankel matrix that needs the coefficients of `X` up to `2N`.

use nalgebra::{DMatrix, DVector};

/// `[(A_m, A_n), (A_m, B_n), (B_m, A_n), (B_m, B_n)]` of `P[X]` from the coefficients
/// `c[q] = (A_q, B_q)` (the table above); row 0 and column 0 have one entry per harmonic
/// (the others are left zero).
fn block(c: &[(f64, f64)], m: usize, n: usize) -> [f64; 4] {
    match (m, n) {
        (0, 0) => [c[0].0, 0.0, 0.0, 0.0],
        (0, n) => [0.5 * c[n].0, 0.5 * c[n].1, 0.0, 0.0],
        (m, 0) => [c[m].0, 0.0, c[m].1, 0.0],
        (m, n) => {
            let d = m.abs_diff(n);
            let abar = if d == 0 { 2.0 * c[0].0 } else { c[d].0 };
            // b_{m−n} with b_{−q} = −b_q
            let b_diff = if m >= n { c[d].1 } else { -c[d].1 };
            let (a_sum, b_sum) = c[m + n];
            [
                0.5 * (abar + a_sum),
                0.5 * (b_sum - b_diff),
                0.5 * (b_sum + b_diff),
                0.5 * (abar - a_sum),
            ]
        }
    }
}

/// The four values of block `(m, n)` of `P[X] + s P[Y] D` (as [`block`] lays them out)
/// from the coefficients `x` of `X` and, when given, `(y, s)`.
#[inline(always)]
fn block_values(x: &[(f64, f64)], y: Option<(&[(f64, f64)], f64)>, m: usize, n: usize) -> [f64; 4] {
    let mut v = block(x, m, n);
    if let Some((y, s)) = y
        && n > 0
    {
        // (P[Y] D)[:, A_n] = −n P[Y][:, B_n], (P[Y] D)[:, B_n] = n P[Y][:, A_n]
        let b = block(y, m, n);
        let sn = s * n as f64;
        v[0] -= sn * b[1];
        v[1] += sn * b[0];
        v[2] -= sn * b[3];
        v[3] += sn * b[2];
    }
    v
}

/// The block of harmonics `(m, n)` of `P[X] + s P[Y] D`, placed by `put(row, column,
/// value)` (one entry for `(0, 0)`, two for row or column 0, four otherwise): the banded
/// part of `K_h` for the iterative solves (`std`).
#[cfg(feature = "std")]
fn product_block(
    m: usize,
    n: usize,
    x: &[(f64, f64)],
    y: Option<(&[(f64, f64)], f64)>,
    put: &mut impl FnMut(usize, usize, f64),
) {
    let v = block_values(x, y, m, n);
    match (m, n) {
        (0, 0) => put(0, 0, v[0]),
        (0, n) => {
            put(0, 2 * n - 1, v[0]);
            put(0, 2 * n, v[1]);
        }
        (m, 0) => {
            put(2 * m - 1, 0, v[0]);
            put(2 * m, 0, v[2]);
        }
        (m, n) => {
            put(2 * m - 1, 2 * n - 1, v[0]);
            put(2 * m - 1, 2 * n, v[1]);
            put(2 * m, 2 * n - 1, v[2]);
            put(2 * m, 2 * n, v[3]);
        }
    }
}

/// `P[X] + s P[Y] D` (`2H+1` rows for harmonics `0..=H`, `2N+1` columns) from the
/// coefficients `x[q] = (A_q, B_q)` of `X` and, when given, `(y, s)`; both must reach
/// harmonic `H + N`. Filled by 2×2 blocks of harmonics `(m, n)`, each from four
/// coefficients (the table above), so that the index arithmetic is done once per block,
/// written straight into the two columns of harmonic `n` (column-major storage: this is
/// a third of the backlash model's Jacobian, and entry-by-entry indexing through a
/// closure cost twice the arithmetic).
fn product_matrix(
    rows: usize,
    order: usize,
    x: &[(f64, f64)],
    y: Option<(&[(f64, f64)], f64)>,
) -> DMatrix<f64> {
    let nr = 2 * rows + 1;
    let mut p = DMatrix::zeros(nr, 2 * order + 1);
    let data = p.as_mut_slice();
    // column 0: `D` annihilates the mean, so `Y` does not enter
    let (first, rest) = data.split_at_mut(nr);
    first[0] = block(x, 0, 0)[0];
    for m in 1..=rows {
        let v = block(x, m, 0);
        first[2 * m - 1] = v[0];
        first[2 * m] = v[2];
    }
    for (n, pair) in (1..=order).zip(rest.chunks_exact_mut(2 * nr)) {
        let (col_a, col_b) = pair.split_at_mut(nr);
        for m in 0..=rows {
            let v = block_values(x, y, m, n);
            if m == 0 {
                col_a[0] = v[0];
                col_b[0] = v[1];
            } else {
                col_a[2 * m - 1] = v[0];
                col_b[2 * m - 1] = v[1];
                col_a[2 * m] = v[2];
                col_b[2 * m] = v[3];
            }
        }
    }
    p
}

/// The entries of `K_h = P[K] + w P[C] D − m_e w² diag(0, 1, 1, …, N², N²)` of order `N`
/// that couple harmonics at most `band` apart, handed to `put(row, column, value)`: the
/// banded part of `K_h`, from the coefficients `k[q]`, `c[q]` of `K` and `C`
/// (`q = 0..=2N`).
#[cfg(feature = "std")]
pub(crate) fn harmonic_band(
    order: usize,
    band: usize,
    k: &[(f64, f64)],
    c: &[(f64, f64)],
    w: f64,
    m_e: f64,
    mut put: impl FnMut(usize, usize, f64),
) {
    let mut with_mass = |r: usize, col: usize, v: f64| {
        if r == col && r > 0 {
            // unknown r is A_h or B_h of harmonic h = (r + 1)/2
            let wh = w * r.div_ceil(2) as f64;
            put(r, col, v - m_e * wh * wh);
        } else {
            put(r, col, v);
        }
    };
    for m in 0..=order {
        for n in m.saturating_sub(band)..=(m + band).min(order) {
            product_block(m, n, k, Some((c, w)), &mut with_mass);
        }
    }
}

fn coefficients(h: usize, coef: &dyn Fn(usize) -> (f64, f64)) -> alloc::vec::Vec<(f64, f64)> {
    (0..=h).map(coef).collect()
}

/// `P[X]` of dimension `2N+1` from the coefficients `coef(q) = (A_q, B_q)`,
/// `q = 0..=2N` (`coef(0) = (A_0, 0)`).
pub fn multiplication_matrix(order: usize, coef: &dyn Fn(usize) -> (f64, f64)) -> DMatrix<f64> {
    multiplication_rows(order, order, coef)
}

/// The first `2H+1` rows of `P[X]` acting on `2N+1` unknowns: harmonics `0..=H` of
/// `X δ` for `δ` of order `N`; needs `coef(q)` for `q = 0..=H+N`.
pub fn multiplication_rows(
    rows: usize,
    order: usize,
    coef: &dyn Fn(usize) -> (f64, f64),
) -> DMatrix<f64> {
    product_matrix(rows, order, &coefficients(rows + order, coef), None)
}

/// `K_h = P[K] + w P[C] D − m_e w² diag(0, 1, 1, 4, 4, …, N², N²)` of order `N`, in one
/// pass from the coefficients of `K` and `C` (`q = 0..=2N`), `w` the fundamental in rad/s.
pub fn harmonic_matrix(
    order: usize,
    k: &dyn Fn(usize) -> (f64, f64),
    c: &dyn Fn(usize) -> (f64, f64),
    w: f64,
    m_e: f64,
) -> DMatrix<f64> {
    let kc = coefficients(2 * order, k);
    let cc = coefficients(2 * order, c);
    let mut p = product_matrix(order, order, &kc, Some((&cc, w)));
    for n in 1..=order {
        let wn = w * n as f64;
        p[(2 * n - 1, 2 * n - 1)] -= m_e * wn * wn;
        p[(2 * n, 2 * n)] -= m_e * wn * wn;
    }
    p
}

/// `P · D`, with `D` the derivative in `ϑ` on the coefficients
/// (`A_n cos nϑ + B_n sin nϑ → n B_n cos nϑ − n A_n sin nϑ`): column `A_n` of the result
/// is `−n` times column `B_n` of `P`, column `B_n` is `n` times column `A_n`.
pub fn times_derivative(p: &DMatrix<f64>) -> DMatrix<f64> {
    let order = (p.ncols() - 1) / 2;
    let mut r = DMatrix::zeros(p.nrows(), p.ncols());
    for n in 1..=order {
        let w = n as f64;
        let (an, bn) = (2 * n - 1, 2 * n);
        for row in 0..p.nrows() {
            r[(row, an)] = -w * p[(row, bn)];
            r[(row, bn)] = w * p[(row, an)];
        }
    }
    r
}

/// The coefficient vector `[A_0, A_1, B_1, …, A_N, B_N]` of a forcing series,
/// `coef(q) = (A_q, B_q)`.
pub fn projection_vector(order: usize, coef: &dyn Fn(usize) -> (f64, f64)) -> DVector<f64> {
    let mut v = DVector::zeros(2 * order + 1);
    v[0] = coef(0).0;
    for n in 1..=order {
        let (a, b) = coef(n);
        v[2 * n - 1] = a;
        v[2 * n] = b;
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::series::Series;

    /// `P[X] Δ` equals the truncated product series of `X` and `δ` (computed by
    /// complex convolution, an independent route).
    #[test]
    fn matches_series_product() {
        for order in [2, 7] {
            product_matches_convolution(order);
        }
    }

    fn product_matches_convolution(order: usize) {
        // coefficients to harmonic 2N of X and N of δ, no structure to lean on
        let pseudo = |i: usize, a: f64| libm::sin(a * (i + 1) as f64 + 0.3 * (i * i) as f64);
        let x = Series::from_slice(
            &(0..4 * order + 1)
                .map(|i| pseudo(i, 1.3))
                .collect::<alloc::vec::Vec<_>>(),
        );
        let d = Series::from_slice(
            &(0..2 * order + 1)
                .map(|i| pseudo(i, 0.7))
                .collect::<alloc::vec::Vec<_>>(),
        );
        let p = multiplication_matrix(order, &|q| x.coef(q));
        let y = &p * DVector::from_vec(d.to_vec());
        let exact = x.product(&d, order).to_vec();
        // round-off of sums of 2N+1 products of numbers of order one
        let tol = 2.0 * f64::EPSILON * (2 * order + 1) as f64;
        for (a, b) in y.iter().zip(&exact) {
            assert!((a - b).abs() < tol, "{a} vs {b}");
        }
        let dp = times_derivative(&p);
        let yd = &dp * DVector::from_vec(d.to_vec());
        let exact_d = x
            .product(&d.derivative(), order)
            .scaled(1.0 / core::f64::consts::TAU);
        for (a, b) in yd.iter().zip(&exact_d.to_vec()) {
            // the derivative multiplies harmonic q by q ≤ N
            assert!((a - b).abs() < tol * order as f64, "{a} vs {b}");
        }
    }

    /// The fused `K_h` equals the sum of its parts.
    #[test]
    fn harmonic_matrix_is_the_sum_of_its_parts() {
        let k = Series::from_slice(&[
            0.7, 0.3, -0.2, 0.5, 0.1, -0.4, 0.25, 0.05, 0.3, 0.2, -0.1, 0.12, 0.3, -0.07, 0.04,
            0.1, -0.2, 0.06, 0.01, 0.09, -0.03,
        ]);
        let c = Series::from_slice(&[
            0.2, -0.1, 0.4, 0.05, 0.3, 0.1, -0.2, 0.15, 0.02, 0.3, 0.11, -0.05, 0.07, 0.2, -0.1,
            0.03, 0.05, -0.02, 0.08, 0.01, 0.04,
        ]);
        for order in [2, 5] {
            fused_equals_parts(order, &k, &c);
        }
    }

    fn fused_equals_parts(order: usize, k: &Series, c: &Series) {
        let (w, m) = (1.7, 0.3);
        let fused = harmonic_matrix(order, &|q| k.coef(q), &|q| c.coef(q), w, m);
        let mut sum = multiplication_matrix(order, &|q| k.coef(q))
            + times_derivative(&multiplication_matrix(order, &|q| c.coef(q))) * w;
        for q in 1..=order {
            let v = m * w * w * (q * q) as f64;
            sum[(2 * q - 1, 2 * q - 1)] -= v;
            sum[(2 * q, 2 * q)] -= v;
        }
        // the two round the products w n B in a different order: a few ulps of the largest
        let scale = sum.abs().max();
        assert!((fused - sum).abs().max() < 4.0 * f64::EPSILON * scale);
        let rows = multiplication_rows(1, order, &|q| k.coef(q));
        let full = multiplication_rows(3, order, &|q| k.coef(q));
        assert_eq!(rows, full.rows(0, 3).into_owned());
    }
}
