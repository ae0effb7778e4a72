//! Matrix-DFT (collocation) harmonic balance, Eq. 11–16 (docs/model.md §6).

use alloc::vec::Vec;
use num_complex::Complex64;
use rustfft::FftPlanner;

use super::operator::{Coefficients, HarmonicOperator};
use crate::model::GearModel;
use crate::periodic::PeriodicFn;

/// Samples `v_j = X(τ̄_j)`, `τ̄_j = ((ν j) mod M)/M`, taking the mean of the one-sided
/// limits where a sample falls on a jump.
fn samples(f: &PeriodicFn, m: usize, nu: usize) -> Vec<f64> {
    (0..m)
        .map(|j| f.eval_mid(((nu * j) % m) as f64 / m as f64))
        .collect()
}

/// `(A_q, B_q)` of the DFT `V̂_q = (1/M) Σ_j v_j e^{−2πi qj/M}` for `q = 0..=qmax`, with
/// the index taken modulo `M` (aliasing is part of the method): `A_0 = Re V̂_0`,
/// `A_q = 2 Re V̂_q`, `B_q = −2 Im V̂_q`. With these, `F⁺ diag(v) F` is exactly the
/// Toeplitz-plus-Hankel [`multiplication_matrix`], and `F⁺ v` the projection vector.
fn dft_coefficients(v: &[f64], qmax: usize) -> Vec<(f64, f64)> {
    let m = v.len();
    let mut buf: Vec<Complex64> = v.iter().map(|x| Complex64::new(*x, 0.0)).collect();
    FftPlanner::new().plan_fft_forward(m).process(&mut buf);
    (0..=qmax)
        .map(|q| {
            let z = buf[q % m] / m as f64;
            if q == 0 {
                (z.re, 0.0)
            } else {
                (2.0 * z.re, -2.0 * z.im)
            }
        })
        .collect()
}

/// The collocation operator with `m` points, order `order`, subharmonic index `nu`:
/// `[Ω̃² m_e D² + Ω̃ F⁺ diag(C_j) F D + F⁺ diag(K_j) F] Δ = F⁺ (F_e + K_j ε_j + C_j ε′_j/t_c)`.
pub fn collocation_operator(
    model: &GearModel,
    order: usize,
    m: usize,
    nu: usize,
) -> HarmonicOperator {
    let qmax = 2 * order;
    let ks = samples(&model.k_total, m, nu);
    let cs = samples(&model.c_total, m, nu);
    let kc = dft_coefficients(&ks, qmax);
    let cc = dft_coefficients(&cs, qmax);
    let (kec, cdc) = match &model.static_error {
        None => (
            alloc::vec![(0.0, 0.0); order + 1],
            alloc::vec![(0.0, 0.0); order + 1],
        ),
        Some((e, de)) => {
            let es = samples(e, m, nu);
            let ds = samples(de, m, nu);
            let ke: Vec<f64> = ks.iter().zip(&es).map(|(a, b)| a * b).collect();
            let cd: Vec<f64> = cs.iter().zip(&ds).map(|(a, b)| a * b).collect();
            (dft_coefficients(&ke, order), dft_coefficients(&cd, order))
        }
    };
    HarmonicOperator::new(
        order,
        nu,
        model.m_e,
        model.f_e,
        &Coefficients {
            k: &|q| kc[q],
            c: &|q| cc[q],
            k_eps: &|q| kec[q],
            c_deps: &|q| cdc[q],
        },
    )
}
