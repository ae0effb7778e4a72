//! Weighted sums of complex exponentials over many points, for every harmonic at once:
//! `S_k[n] += Σ_p w_{p,k} e^{−i n ω₁ τ_p}`, `n = 0..=h`, the inner loop of the exact
//! Fourier transforms of [`super::fourier`] (knot sums of the polynomial parts, quadrature
//! points of the square-root parts).
//!
//! Each point's exponential runs as the recurrence `e_{n+1} = e_n e^{−iω₁τ_p}`; one such
//! recurrence is a chain of dependent complex products, so the points go four at a time
//! as four independent chains (the latency of one product hides behind the others and
//! the four lanes vectorise). Every [`RESYNC`] harmonics each chain restarts from an
//! exactly reduced phase, which keeps the recurrence's round-off below `RESYNC · ε`
//! however many harmonics are summed.

use core::f64::consts::TAU;
use num_complex::Complex64;

/// Harmonics between re-synchronisations of the recurrences.
const RESYNC: usize = 64;

/// Points per group of independent recurrences.
const LANES: usize = 4;

/// Adds `Σ_p weights[p·d + k] e^{−i n ω₁ τ_p}` to `sums[n·d + k]` for every harmonic
/// `n = 0..sums.len()/d` and column `k = 0..d`, with `τ_p = taus[p]` and `ω₁ = omega1`
/// (rad per unit of `τ`). `weights` holds `d` real weights per point.
pub(crate) fn add_exponentials(
    sums: &mut [Complex64],
    d: usize,
    omega1: f64,
    taus: &[f64],
    weights: &[f64],
) {
    if d == 0 || taus.is_empty() {
        return;
    }
    let harmonics = sums.len() / d;
    // turns per harmonic of each point, for the exact phase reduction
    let turns = omega1 / TAU;
    let mut w = [0.0; LANES * MAX_COLUMNS];
    for (group, tq) in taus.chunks(LANES).enumerate() {
        let g = tq.len();
        let mut t = [0.0; LANES];
        t[..g].copy_from_slice(tq);
        // padded lanes carry zero weight
        let wq = &weights[group * LANES * d..(group * LANES + g) * d];
        for dk in (0..d).step_by(MAX_COLUMNS) {
            let cols = (d - dk).min(MAX_COLUMNS);
            w.fill(0.0);
            for q in 0..g {
                for k in 0..cols {
                    w[k * LANES + q] = wq[q * d + dk + k];
                }
            }
            add_group(sums, d, dk, cols, harmonics, omega1, turns, &t, &w);
        }
    }
}

/// Columns handled per pass over the harmonics.
const MAX_COLUMNS: usize = 4;

/// One group of [`LANES`] points and up to [`MAX_COLUMNS`] weight columns (`w[k·LANES +
/// q]`), columns `dk..dk + cols` of `sums`.
#[allow(clippy::too_many_arguments)]
fn add_group(
    sums: &mut [Complex64],
    d: usize,
    dk: usize,
    cols: usize,
    harmonics: usize,
    omega1: f64,
    turns: f64,
    t: &[f64; LANES],
    w: &[f64; LANES * MAX_COLUMNS],
) {
    let mut sr = [0.0; LANES];
    let mut si = [0.0; LANES];
    for q in 0..LANES {
        let z = Complex64::from_polar(1.0, -omega1 * t[q]);
        sr[q] = z.re;
        si[q] = z.im;
    }
    let mut er = [1.0; LANES];
    let mut ei = [0.0; LANES];
    for n in 0..harmonics {
        if n > 0 && n % RESYNC == 0 {
            for q in 0..LANES {
                let phase = libm::fmod(turns * t[q] * n as f64, 1.0);
                let z = Complex64::from_polar(1.0, -TAU * phase);
                er[q] = z.re;
                ei[q] = z.im;
            }
        }
        let row = &mut sums[n * d + dk..n * d + dk + cols];
        for (k, out) in row.iter_mut().enumerate() {
            let wk = &w[k * LANES..(k + 1) * LANES];
            let (mut re, mut im) = (0.0, 0.0);
            for q in 0..LANES {
                re += er[q] * wk[q];
                im += ei[q] * wk[q];
            }
            out.re += re;
            out.im += im;
        }
        for q in 0..LANES {
            let (a, b) = (er[q], ei[q]);
            er[q] = a * sr[q] - b * si[q];
            ei[q] = a * si[q] + b * sr[q];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equals_the_direct_sum() {
        // seven points (a full group and a padded one), two columns, 300 harmonics
        // (resynchronised four times): agreement to 1e-13 of the sum of |weights|, the
        // round-off of RESYNC recurrence steps and the additions
        let taus = [0.0, 0.013, 0.25, 0.5, 0.77, 0.9, 0.999_999];
        let weights: alloc::vec::Vec<f64> = (0..14).map(|i| 1.0 + 0.1 * i as f64).collect();
        let (d, h) = (2, 300);
        for omega1 in [TAU, TAU / 3.0] {
            let mut sums = alloc::vec![Complex64::new(0.0, 0.0); d * (h + 1)];
            add_exponentials(&mut sums, d, omega1, &taus, &weights);
            let scale: f64 = weights.iter().sum();
            for n in 0..=h {
                for k in 0..d {
                    let direct: Complex64 = taus
                        .iter()
                        .enumerate()
                        .map(|(p, &t)| {
                            weights[p * d + k] * Complex64::from_polar(1.0, -omega1 * t * n as f64)
                        })
                        .sum();
                    let err = (sums[n * d + k] - direct).norm();
                    assert!(err < 1e-13 * scale, "n {n} k {k}: {err:e}");
                }
            }
        }
    }
}
