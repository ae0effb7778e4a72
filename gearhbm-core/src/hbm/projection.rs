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

/// Entry `(r, col)` of `P[X]` in the basis `[1, cos ϑ, sin ϑ, …]` from the coefficients
/// `c[q] = (A_q, B_q)` (the table above); `c` must reach harmonic `m + n`.
#[inline]
fn entry(c: &[(f64, f64)], r: usize, col: usize) -> f64 {
    let harmonic = |i: usize| (i.div_ceil(2), i != 0 && i.is_multiple_of(2));
    let (m, m_sin) = harmonic(r);
    let (n, n_sin) = harmonic(col);
    if m == 0 {
        return match (n, n_sin) {
            (0, _) => c[0].0,
            (_, false) => 0.5 * c[n].0,
            (_, true) => 0.5 * c[n].1,
        };
    }
    if n == 0 {
        return if m_sin { c[m].1 } else { c[m].0 };
    }
    let d = m.abs_diff(n);
    let abar = if d == 0 { 2.0 * c[0].0 } else { c[d].0 };
    // b_{m−n} with b_{−q} = −b_q
    let b_diff = if m >= n { c[d].1 } else { -c[d].1 };
    let (a_sum, b_sum) = c[m + n];
    0.5 * match (m_sin, n_sin) {
        (false, false) => abar + a_sum,
        (true, false) => b_sum + b_diff,
        (false, true) => b_sum - b_diff,
        (true, true) => abar - a_sum,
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
    let c = coefficients(rows + order, coef);
    DMatrix::from_fn(2 * rows + 1, 2 * order + 1, |r, col| entry(&c, r, col))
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
    DMatrix::from_fn(2 * order + 1, 2 * order + 1, |r, col| {
        let n = col.div_ceil(2);
        let mut v = entry(&kc, r, col);
        if n > 0 {
            // (P[C] D)[:, A_n] = −n P[C][:, B_n], (P[C] D)[:, B_n] = n P[C][:, A_n]
            let wn = w * n as f64;
            v += if col.is_multiple_of(2) {
                wn * entry(&cc, r, col - 1)
            } else {
                -wn * entry(&cc, r, col + 1)
            };
            if r == col {
                v -= m_e * wn * wn;
            }
        }
        v
    })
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
        let x = Series::from_slice(&[0.7, 0.3, -0.2, 0.5, 0.1, -0.4, 0.25, 0.05, 0.3]);
        let d = Series::from_slice(&[0.1, 1.0, -0.5, 0.3, 0.8]);
        let order = 2;
        let p = multiplication_matrix(order, &|q| x.coef(q));
        let y = &p * DVector::from_vec(d.to_vec());
        let exact = x.product(&d, order).to_vec();
        for (a, b) in y.iter().zip(&exact) {
            assert!((a - b).abs() < 1e-15, "{a} vs {b}");
        }
        let dp = times_derivative(&p);
        let yd = &dp * DVector::from_vec(d.to_vec());
        let exact_d = x
            .product(&d.derivative(), order)
            .scaled(1.0 / core::f64::consts::TAU);
        for (a, b) in yd.iter().zip(&exact_d.to_vec()) {
            assert!((a - b).abs() < 1e-14, "{a} vs {b}");
        }
    }

    /// The fused `K_h` equals the sum of its parts.
    #[test]
    fn harmonic_matrix_is_the_sum_of_its_parts() {
        let k = Series::from_slice(&[0.7, 0.3, -0.2, 0.5, 0.1, -0.4, 0.25, 0.05, 0.3]);
        let c = Series::from_slice(&[0.2, -0.1, 0.4, 0.05, 0.3, 0.1, -0.2, 0.15, 0.02]);
        let (order, w, m) = (2, 1.7, 0.3);
        let fused = harmonic_matrix(order, &|q| k.coef(q), &|q| c.coef(q), w, m);
        let mut sum = multiplication_matrix(order, &|q| k.coef(q))
            + times_derivative(&multiplication_matrix(order, &|q| c.coef(q))) * w;
        for q in 1..=order {
            let v = m * w * w * (q * q) as f64;
            sum[(2 * q - 1, 2 * q - 1)] -= v;
            sum[(2 * q, 2 * q)] -= v;
        }
        assert!((fused - sum).abs().max() < 1e-15);
        let rows = multiplication_rows(1, order, &|q| k.coef(q));
        let full = multiplication_rows(3, order, &|q| k.coef(q));
        assert_eq!(rows, full.rows(0, 3).into_owned());
    }
}
