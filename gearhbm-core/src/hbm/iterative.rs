//! `K_h Δ = rhs` without a dense matrix: BiCGStab (faer's matrix-free solver) with
//! products by FFT, preconditioned by the time-invariant part of `K_h`.
//!
//! `P[X] Δ` is harmonics `0..N` of the product of `X` (truncated to `2N`) with `δ`
//! (docs/model.md §5), and `P[C] D Δ` that of `C` with `dδ/dϑ`. Both come from one
//! inverse FFT of `δ + i dδ/dϑ` on `M ≥ 4N + 1` points, a pointwise product with the
//! samples of `K` and `C`, and one forward FFT: `M > 4N` keeps the harmonics `N+1..3N`
//! of the product from aliasing onto `0..N`, so the product is exact, not a collocation.
//! A product costs `O(N log N)` instead of `O(N²)`, and nothing of size `N²` is stored.
//!
//! The preconditioner is the part of `K_h` that couples harmonics at most [`BAND`] apart
//! (the entries `(m, n)` with `|m − n| ≤ BAND` of `P[K] + w P[C] D + m_e w² D²`,
//! `D² = −diag(ω_q²)`), factored once per solve by a banded LU with partial pivoting in
//! `O(N BAND²)`. Near a resonance of a high harmonic `q` the diagonal block of `q` is
//! nearly singular and the parametric coupling to `q ± 1, q ± 2` (through the first
//! harmonics of the mesh stiffness) decides the response, which a block-diagonal
//! (mean-part) preconditioner leaves to the iterations: on nasa-like at 150 rpm (N = 128
//! and 256) BiCGStab did not converge in 400 iterations with it, and takes 7 with the
//! band. Should the banded factorisation meet a zero pivot, the mean part is used:
//! `[[k̄ − m_e w² q², w q c̄], [−w q c̄, k̄ − m_e w² q²]]` on `(A_q, B_q)`, `k̄` on `A_0`.

use alloc::sync::Arc;
use alloc::vec::Vec;
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::matrix_free::bicgstab::{BicgParams, bicgstab, bicgstab_scratch};
use faer::matrix_free::{InitialGuessStatus, LinOp, Precond};
use faer::{MatMut, MatRef, Par};
use num_complex::Complex64;
use rustfft::Fft;

use super::banded::BandedLu;
use super::projection::harmonic_band;

/// Harmonics apart whose couplings the preconditioner keeps: enough for the first
/// harmonics of a mesh stiffness, whose couplings dominate (4 took 6–8 iterations on
/// nasa-like at 120–300 rpm), and cheap beside the FFT products (a banded LU of
/// bandwidth 2·4 + 1).
pub const BAND: usize = 4;

/// Relative residual at which BiCGStab stops: the solution is then accurate to about
/// this times the condition number of `K_h`, below 1e-9 even a few damping bandwidths
/// from resonance — far below the 1e-4 the automatic order asks of the harmonics.
pub const RELATIVE_RESIDUAL: f64 = 1e-13;
/// Iterations after which the solve gives up (and the caller falls back to a dense LU).
pub const MAX_ITERATIONS: usize = 400;

/// `K_h(w)` as a matrix-free operator of order `N`.
pub struct FftOperator {
    order: usize,
    m: usize,
    w: f64,
    m_e: f64,
    k: Vec<f64>,
    c: Vec<f64>,
    mean_k: f64,
    mean_c: f64,
    /// `K_h`'s couplings of harmonics at most [`BAND`] apart, factored (`None` when the
    /// factorisation met a zero pivot: the mean part is used instead).
    band: Option<BandedLu>,
    forward: Arc<dyn Fft<f64>>,
    inverse: Arc<dyn Fft<f64>>,
}

impl core::fmt::Debug for FftOperator {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "FftOperator(N = {}, M = {})", self.order, self.m)
    }
}

/// Samples `Σ_{|q| ≤ 2N} x_q e^{iqϑ_j}` of a series given as `coef(q) = (A_q, B_q)`.
fn samples(coef: &dyn Fn(usize) -> (f64, f64), h: usize, inverse: &dyn Fft<f64>) -> Vec<f64> {
    let m = inverse.len();
    let mut z = alloc::vec![Complex64::new(0.0, 0.0); m];
    for q in 0..=h {
        let (a, b) = coef(q);
        if q == 0 {
            z[0] = Complex64::new(a, 0.0);
        } else {
            z[q] = Complex64::new(0.5 * a, -0.5 * b);
            z[m - q] = Complex64::new(0.5 * a, 0.5 * b);
        }
    }
    crate::fft_plans::run(inverse, &mut z);
    z.iter().map(|v| v.re).collect()
}

impl FftOperator {
    /// `K_h` of order `order` at fundamental `w` (rad/s) from the coefficients of `K` and
    /// `C` in ϑ-harmonics (`q = 0..=2N`).
    pub fn new(
        order: usize,
        k: &dyn Fn(usize) -> (f64, f64),
        c: &dyn Fn(usize) -> (f64, f64),
        w: f64,
        m_e: f64,
    ) -> Self {
        let m = (4 * order + 1).next_power_of_two();
        let forward = crate::fft_plans::forward(m);
        let inverse = crate::fft_plans::inverse(m);
        let kc: Vec<(f64, f64)> = (0..=2 * order).map(k).collect();
        let cc: Vec<(f64, f64)> = (0..=2 * order).map(c).collect();
        let width = 2 * BAND + 1;
        let mut band = BandedLu::zeros(2 * order + 1, width, width);
        harmonic_band(order, BAND, &kc, &cc, w, m_e, |r, col, v| {
            band.set(r, col, v)
        });
        FftOperator {
            band: band.factor().then_some(band),
            order,
            m,
            w,
            m_e,
            k: samples(k, 2 * order, &*inverse),
            c: samples(c, 2 * order, &*inverse),
            mean_k: k(0).0,
            mean_c: c(0).0,
            forward,
            inverse,
        }
    }

    /// `K_h x` into `y` (both `2N+1` long).
    pub fn apply_to(&self, x: &[f64], y: &mut [f64]) {
        let (n, m) = (self.order, self.m);
        let mut z = alloc::vec![Complex64::new(0.0, 0.0); m];
        // δ + i dδ/dϑ: coefficient x_q (1 − q) for q = −N..N, x_{−q} = conj x_q
        z[0] = Complex64::new(x[0], 0.0);
        for q in 1..=n {
            let xq = Complex64::new(0.5 * x[2 * q - 1], -0.5 * x[2 * q]);
            z[q] = xq * (1.0 - q as f64);
            z[m - q] = xq.conj() * (1.0 + q as f64);
        }
        crate::fft_plans::run(&*self.inverse, &mut z);
        for ((v, k), c) in z.iter_mut().zip(&self.k).zip(&self.c) {
            *v = Complex64::new(k * v.re + self.w * c * v.im, 0.0);
        }
        crate::fft_plans::run(&*self.forward, &mut z);
        let s = 1.0 / m as f64;
        y[0] = z[0].re * s;
        for q in 1..=n {
            let mass = self.m_e * self.w * self.w * (q * q) as f64;
            y[2 * q - 1] = 2.0 * z[q].re * s - mass * x[2 * q - 1];
            y[2 * q] = -2.0 * z[q].im * s - mass * x[2 * q];
        }
    }

    /// The preconditioner (inverse of the banded part, or of the mean part) applied to
    /// `x` in place.
    fn precondition(&self, x: &mut [f64]) {
        if let Some(band) = &self.band {
            band.solve(x);
            return;
        }
        x[0] /= self.mean_k;
        for q in 1..=self.order {
            let wq = self.w * q as f64;
            let a = self.mean_k - self.m_e * wq * wq;
            let b = wq * self.mean_c;
            let det = a * a + b * b;
            let (u, v) = (x[2 * q - 1], x[2 * q]);
            x[2 * q - 1] = (a * u - b * v) / det;
            x[2 * q] = (b * u + a * v) / det;
        }
    }
}

/// The preconditioner ([`FftOperator::precondition`]) as a faer operator.
#[derive(Debug)]
struct Preconditioner<'a>(&'a FftOperator);

fn each_column(out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, f: impl Fn(&[f64], &mut [f64])) {
    let mut out = out;
    let n = rhs.nrows();
    let mut x = alloc::vec![0.0; n];
    let mut y = alloc::vec![0.0; n];
    for j in 0..rhs.ncols() {
        for (i, v) in x.iter_mut().enumerate() {
            *v = rhs[(i, j)];
        }
        f(&x, &mut y);
        for (i, v) in y.iter().enumerate() {
            out[(i, j)] = *v;
        }
    }
}

impl LinOp<f64> for FftOperator {
    fn apply_scratch(&self, _rhs_ncols: usize, _par: Par) -> StackReq {
        StackReq::EMPTY
    }
    fn nrows(&self) -> usize {
        2 * self.order + 1
    }
    fn ncols(&self) -> usize {
        2 * self.order + 1
    }
    fn apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, _par: Par, _s: &mut MemStack) {
        each_column(out, rhs, |x, y| self.apply_to(x, y));
    }
    fn conj_apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, par: Par, s: &mut MemStack) {
        self.apply(out, rhs, par, s);
    }
}

impl LinOp<f64> for Preconditioner<'_> {
    fn apply_scratch(&self, _rhs_ncols: usize, _par: Par) -> StackReq {
        StackReq::EMPTY
    }
    fn nrows(&self) -> usize {
        self.0.nrows()
    }
    fn ncols(&self) -> usize {
        self.0.ncols()
    }
    fn apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, _par: Par, _s: &mut MemStack) {
        each_column(out, rhs, |x, y| {
            y.copy_from_slice(x);
            self.0.precondition(y);
        });
    }
    fn conj_apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, par: Par, s: &mut MemStack) {
        self.apply(out, rhs, par, s);
    }
}

impl Precond<f64> for Preconditioner<'_> {}

/// The result of an iterative solve.
#[derive(Clone, Debug, PartialEq)]
pub struct IterativeSolution {
    /// `Δ`.
    pub delta: Vec<f64>,
    /// BiCGStab iterations.
    pub iterations: usize,
    /// Final relative residual.
    pub relative_residual: f64,
}

impl FftOperator {
    /// Solves `K_h Δ = rhs`; `None` when BiCGStab does not reach [`RELATIVE_RESIDUAL`]
    /// within [`MAX_ITERATIONS`] (near an undamped resonance), so that the caller can
    /// fall back to the dense LU and its condition check.
    pub fn solve(&self, rhs: &[f64]) -> Option<IterativeSolution> {
        self.solve_from(rhs, &[])
    }

    /// [`FftOperator::solve`] starting from `guess`, a `Δ` of this or a lower order
    /// (`[A_0, A_1, B_1, …]`, its missing harmonics taken as zero; empty: from zero). The
    /// stopping rule is the same relative residual, so a start from the next lower order
    /// of the automatic order, already within its truncation error of the answer, saves
    /// the iterations that would only reach that error.
    pub fn solve_from(&self, rhs: &[f64], guess: &[f64]) -> Option<IterativeSolution> {
        let d = 2 * self.order + 1;
        let b = faer::Mat::<f64>::from_fn(d, 1, |i, _| rhs[i]);
        let mut x = faer::Mat::<f64>::from_fn(d, 1, |i, _| guess.get(i).copied().unwrap_or(0.0));
        let pre = Preconditioner(self);
        let ident = faer::matrix_free::IdentityPrecond { dim: d };
        let mut mem = MemBuffer::new(bicgstab_scratch(&ident, &pre, self, 1, Par::Seq));
        let params = BicgParams {
            // `Zero` leaves faer 0.24's residual uninitialised (it is only computed for
            // `MaybeNonZero`): start from x = 0 that way, at the cost of one product.
            initial_guess: InitialGuessStatus::MaybeNonZero,
            abs_tolerance: 0.0,
            rel_tolerance: RELATIVE_RESIDUAL,
            max_iters: MAX_ITERATIONS,
            ..Default::default()
        };
        let info = bicgstab(
            x.as_mut(),
            &ident,
            &pre,
            self,
            b.as_ref(),
            params,
            |_| {},
            Par::Seq,
            MemStack::new(&mut mem),
        )
        .ok()?;
        let delta: Vec<f64> = (0..d).map(|i| x[(i, 0)]).collect();
        if delta.iter().any(|v| !v.is_finite()) {
            return None;
        }
        Some(IterativeSolution {
            delta,
            iterations: info.iter_count,
            relative_residual: info.rel_residual,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hbm::projection::harmonic_matrix;
    use crate::series::Series;

    /// BiCGStab's solution of `K_h Δ = rhs` (a fixed `rhs`) equals the dense LU's to
    /// 1e-10 of its largest entry; returns the iterations.
    fn solves_like_the_dense_lu(op: &FftOperator, dense: &nalgebra::DMatrix<f64>) -> usize {
        let rhs: Vec<f64> = (0..dense.nrows()).map(|i| 1.0 / (1.0 + i as f64)).collect();
        let sol = op.solve(&rhs).unwrap();
        let exact = dense
            .clone()
            .lu()
            .solve(&nalgebra::DVector::from_column_slice(&rhs))
            .unwrap();
        for (a, b) in sol.delta.iter().zip(exact.iter()) {
            assert!((a - b).abs() < 1e-10 * exact.amax(), "{a} vs {b}");
        }
        sol.iterations
    }

    /// The FFT product equals the dense `K_h` to round-off, and the solve reproduces the
    /// dense LU.
    #[test]
    fn matches_the_dense_matrix() {
        let n = 12;
        let k = Series::from_slice(
            &(0..=4 * n)
                .map(|i| if i == 0 { 10.0 } else { 1.0 / (i * i) as f64 })
                .collect::<Vec<_>>(),
        );
        let c = Series::from_slice(
            &(0..=4 * n)
                .map(|i| if i == 0 { 0.3 } else { 0.05 / (i as f64) })
                .collect::<Vec<_>>(),
        );
        let (w, m) = (1.3, 0.7);
        let dense = harmonic_matrix(n, &|q| k.coef(q), &|q| c.coef(q), w, m);
        let op = FftOperator::new(n, &|q| k.coef(q), &|q| c.coef(q), w, m);
        let x: Vec<f64> = (0..2 * n + 1).map(|i| ((i * 7) % 5) as f64 - 2.0).collect();
        let mut y = alloc::vec![0.0; 2 * n + 1];
        op.apply_to(&x, &mut y);
        let want = &dense * nalgebra::DVector::from_column_slice(&x);
        for (a, b) in y.iter().zip(want.iter()) {
            assert!((a - b).abs() < 1e-12 * want.amax(), "{a} vs {b}");
        }
        solves_like_the_dense_lu(&op, &dense);
    }

    /// The banded part is `K_h` within the band: for coefficients with at most [`BAND`]
    /// harmonics (whose `K_h` has no entry outside it) the preconditioner is `K_h`'s
    /// inverse, so BiCGStab is done after one iteration, even with the 20th harmonic
    /// at a lightly damped resonance (`k̄ = m_e w² 20²`, where the mean-part
    /// preconditioner left the parametric coupling to the iterations).
    #[test]
    fn banded_part_is_the_matrix_within_the_band() {
        let n = 40;
        let (w, m) = (1.0, 1.0);
        let mean = m * (w * 20.0) * (w * 20.0);
        let k = Series::from_slice(&[mean, 0.3 * mean, 0.1 * mean, 0.05 * mean, 0.02 * mean]);
        let c = Series::from_slice(&[0.02, 0.004, 0.001]);
        let dense = harmonic_matrix(n, &|q| k.coef(q), &|q| c.coef(q), w, m);
        let (kc, cc): (Vec<_>, Vec<_>) = (0..=2 * n).map(|q| (k.coef(q), c.coef(q))).unzip();
        let mut worst: f64 = 0.0;
        harmonic_band(n, BAND, &kc, &cc, w, m, |r, col, v| {
            worst = worst.max((v - dense[(r, col)]).abs());
        });
        assert!(worst <= 1e-12 * dense.amax(), "{worst:e}");
        let op = FftOperator::new(n, &|q| k.coef(q), &|q| c.coef(q), w, m);
        assert!(op.band.is_some());
        let iterations = solves_like_the_dense_lu(&op, &dense);
        assert!(iterations <= 1, "{iterations} iterations");
    }
}
