//! The bordered Newton systems `[R_u R_λ; bᵀ] δx = −f` of a point carried from a lower
//! truncation to a higher one, solved by GMRES preconditioned by their leading block
//! instead of a dense LU of the whole.
//!
//! The unknowns `u` are ordered so that the first `l` are those of the lower truncation
//! (for harmonic balance: the harmonics `0..n` of an order-`n` point corrected onto order
//! `m > n`) and the rest come in pairs (the cosine and sine of each harmonic `n+1..m`).
//! The preconditioner is block diagonal: the leading block of the first `l` unknowns and
//! `λ`, factored ([`Factored`]), and the `2 × 2` diagonal block of each pair. Where the
//! added harmonics lie above the natural frequency (which an automatic order that has
//! begun to converge guarantees) their blocks are dominated by the inertia
//! `−m_e Ω² q²`, their coupling to the rest is small beside it, and the preconditioned
//! system is close to the identity. Measured on nasa-like with 0.1 mm of backlash over
//! 12,000–19,000 rpm (all 240 points of the order-16 branch corrected onto 32, 64 and
//! 128, in a prototype stopping at 1e-10): 4–6 iterations, at 1e-12 inside the default
//! branch 5–6 on average, never the LU fallback; against the dense LU 33 against
//! 56 µs at 66 unknowns, 66 against 268 µs at 130 and 0.42 against 2.3 ms at 258
//! (nalgebra's LU; faer's at 258 is about 1.2 ms).
//!
//! Unrestarted GMRES with right preconditioning (faer has BiCGStab, not GMRES): it
//! minimises the residual `‖f + A δx‖₂` over the Krylov space at every iteration, so the
//! residual never grows, and its stopping test is on that residual's norm as the Givens
//! rotations carry it (the true one in exact arithmetic; the test checks the true one). It
//! stops at [`RELATIVE_RESIDUAL`]; where it does not reach it within [`MAX_ITERATIONS`]
//! (added harmonics near a resonance, a singular pair block) the caller falls back to
//! the LU, so the preconditioner only decides the cost, never the answer beyond the
//! inexact Newton step's `RELATIVE_RESIDUAL`.

use alloc::vec::Vec;
use nalgebra::{DMatrix, DVector};

use super::factor::Factored;

/// GMRES stops at `‖f + A δx‖₂ ≤ RELATIVE_RESIDUAL ‖f‖₂`: the Newton step is then that
/// of the LU to about `RELATIVE_RESIDUAL` times the condition of the preconditioned
/// system (near one), far below any Newton tolerance of the continuation.
pub const RELATIVE_RESIDUAL: f64 = 1e-12;

/// Most GMRES iterations before the caller's LU takes over (4–6 are typical, see the
/// module documentation; the basis of `MAX_ITERATIONS` vectors is kept).
pub const MAX_ITERATIONS: usize = 30;

/// The block-diagonal preconditioner of a bordered system of `d + 1` unknowns (`λ` last).
pub(crate) struct LeadingBlock {
    /// The unknowns of the leading block: `0..l` and `d` (`λ`).
    leading: Vec<usize>,
    lu: Factored,
    /// Per pair `(l + 2j, l + 2j + 1)`: the inverse of its diagonal block, row-major.
    pairs: Vec<[f64; 4]>,
}

impl LeadingBlock {
    /// The preconditioner of `a` (square, `λ` its last unknown) with the first `l`
    /// unknowns in the leading block; `None` when the rest does not come in pairs, a pair's
    /// block is singular, or there is nothing beyond the leading block.
    pub(crate) fn new(a: &DMatrix<f64>, l: usize) -> Option<Self> {
        let dim = a.nrows().checked_sub(1)?;
        if a.ncols() != dim + 1 || l >= dim || !(dim - l).is_multiple_of(2) {
            return None;
        }
        let leading: Vec<usize> = (0..l).chain(core::iter::once(dim)).collect();
        let block = DMatrix::from_fn(l + 1, l + 1, |r, c| a[(leading[r], leading[c])]);
        let pairs = (l..dim)
            .step_by(2)
            .map(|i| {
                let (p, q, r, s) = (a[(i, i)], a[(i, i + 1)], a[(i + 1, i)], a[(i + 1, i + 1)]);
                let det = p * s - q * r;
                let inv = [s / det, -q / det, -r / det, p / det];
                inv.iter().all(|v| v.is_finite()).then_some(inv)
            })
            .collect::<Option<Vec<_>>>()?;
        Some(LeadingBlock {
            leading,
            lu: Factored::new(block),
            pairs,
        })
    }

    /// `M⁻¹ v`; `None` when the leading block is singular.
    fn apply(&self, v: &DVector<f64>) -> Option<DVector<f64>> {
        let mut out = v.clone();
        let low = DVector::from_iterator(self.leading.len(), self.leading.iter().map(|&i| v[i]));
        let x = self.lu.solve(&low)?;
        for (&i, xi) in self.leading.iter().zip(x.iter()) {
            out[i] = *xi;
        }
        let l = self.leading.len() - 1;
        for (j, b) in self.pairs.iter().enumerate() {
            let i = l + 2 * j;
            let (x, y) = (v[i], v[i + 1]);
            out[i] = b[0] * x + b[1] * y;
            out[i + 1] = b[2] * x + b[3] * y;
        }
        Some(out)
    }

    /// `x` with `a x = b` to [`RELATIVE_RESIDUAL`] by right-preconditioned GMRES from
    /// zero; `None` when it does not get there within [`MAX_ITERATIONS`] or an iterate is
    /// not finite.
    pub(crate) fn solve(&self, a: &DMatrix<f64>, b: &DVector<f64>) -> Option<DVector<f64>> {
        let beta = b.norm();
        if !beta.is_finite() {
            return None;
        }
        if beta == 0.0 {
            return Some(DVector::zeros(b.len()));
        }
        let k_max = MAX_ITERATIONS;
        // Arnoldi basis `v`, preconditioned directions `z = M⁻¹ v`, the Hessenberg matrix
        // reduced to triangular by Givens rotations `(c, s)` as it grows, and `g`, the
        // rotated `β e₁` whose last entry is the residual norm
        let mut v: Vec<DVector<f64>> = alloc::vec![b / beta];
        let mut z: Vec<DVector<f64>> = Vec::new();
        let mut h = DMatrix::<f64>::zeros(k_max + 1, k_max);
        let mut rot: Vec<(f64, f64)> = Vec::new();
        let mut g = DVector::<f64>::zeros(k_max + 1);
        g[0] = beta;
        for k in 0..k_max {
            let zk = self.apply(&v[k])?;
            let mut w = a * &zk;
            z.push(zk);
            for (j, vj) in v.iter().enumerate() {
                let hj = w.dot(vj);
                h[(j, k)] = hj;
                w.axpy(-hj, vj, 1.0);
            }
            let next = w.norm();
            for (j, &(c, s)) in rot.iter().enumerate() {
                let (x, y) = (h[(j, k)], h[(j + 1, k)]);
                h[(j, k)] = c * x + s * y;
                h[(j + 1, k)] = c * y - s * x;
            }
            let r = libm::hypot(h[(k, k)], next);
            if !(r.is_finite() && r > 0.0) {
                return None;
            }
            let (c, s) = (h[(k, k)] / r, next / r);
            rot.push((c, s));
            h[(k, k)] = r;
            g[k + 1] = -s * g[k];
            g[k] *= c;
            if g[k + 1].abs() <= RELATIVE_RESIDUAL * beta || next == 0.0 {
                return combine(&h, &g, &z, k + 1);
            }
            v.push(w / next);
        }
        None
    }
}

/// `Σ_j y_j z_j` with `H y = g` on the first `k` rows (upper triangular after the
/// rotations); `None` when it is not finite.
fn combine(
    h: &DMatrix<f64>,
    g: &DVector<f64>,
    z: &[DVector<f64>],
    k: usize,
) -> Option<DVector<f64>> {
    let mut y = alloc::vec![0.0; k];
    for i in (0..k).rev() {
        let s = (i + 1..k).fold(g[i], |s, j| s - h[(i, j)] * y[j]);
        y[i] = s / h[(i, i)];
    }
    let mut x = DVector::zeros(z.first()?.len());
    for (yj, zj) in y.iter().zip(z) {
        x.axpy(*yj, zj, 1.0);
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A bordered system shaped like a harmonic balance Jacobian corrected onto a higher
    /// order (a coupled leading block, pairs dominated by a growing `−q²` diagonal with a
    /// small coupling to everything): GMRES gives the LU's solution to round-off of
    /// `RELATIVE_RESIDUAL` in a few iterations, and refuses layouts it cannot precondition.
    #[test]
    fn solves_like_the_lu() {
        let (l, pairs) = (9, 12);
        let dim = l + 2 * pairs;
        let mut random = crate::test_random::TestRandom::new(5);
        let mut rnd = || random.next_centered();
        let a = DMatrix::from_fn(dim + 1, dim + 1, |r, c| {
            let diag = if r == c {
                if r < l || r == dim {
                    4.0
                } else {
                    let q = (r - l) / 2 + 5;
                    -((q * q) as f64)
                }
            } else {
                0.0
            };
            diag + rnd()
        });
        let b = DVector::from_fn(dim + 1, |_, _| rnd());
        let p = LeadingBlock::new(&a, l).unwrap();
        let x = p.solve(&a, &b).unwrap();
        let y = a.clone().lu().solve(&b).unwrap();
        // the residual is at most RELATIVE_RESIDUAL ‖b‖; the matrix is well conditioned
        // (diagonally dominant up to the random couplings), so the solutions agree to a
        // few hundred times that
        assert!(
            (&x - &y).amax() <= 1e-9 * y.amax(),
            "{:e}",
            (&x - &y).amax()
        );
        assert!((&a * &x - &b).norm() <= 1.01 * RELATIVE_RESIDUAL * b.norm());
        assert!(LeadingBlock::new(&a, l + 1).is_none(), "an odd remainder");
        assert!(
            LeadingBlock::new(&a, dim).is_none(),
            "nothing beyond the block"
        );
        let mut s = a.clone();
        for j in 0..=dim {
            s[(l, j)] = 0.0;
            s[(l + 1, j)] = 0.0;
        }
        assert!(LeadingBlock::new(&s, l).is_none(), "a singular pair");
    }
}
