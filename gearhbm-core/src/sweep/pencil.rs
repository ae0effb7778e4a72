//! `K_h` as a quadratic pencil in the fundamental `w = 2π/(ν t_c)` and its pole–residue
//! form (docs/performance.md "Sweeps").
//!
//! With `K_h(w) = P[K] + w P[C]D − w² m_e diag(0, 1, 1, 4, 4, …)` and the right-hand side
//! `r(w) = r_s + (ν w/2π) r_r`, column 0 of `K_h` (the mean unknown `A_0`) does not depend
//! on `w` (`D` annihilates a constant, the mass term has no mean). Row 0 gives
//! `A_0 = (r_0(w) − (a_0 + w a_1)·y)/k_00` for the other unknowns `y`, and eliminating it
//! leaves
//!
//! ```text
//! S(w) y = (S_0 + w S_1 + w² S_2) y = g_0 + w g_1,     S_2 = −m_e diag(1, 1, 4, 4, …, N², N²)
//! ```
//!
//! with `S_2` invertible. In `s = w/ω_r` (`ω_r = sqrt(k_00/m_e)`, which brings the three
//! terms to one scale) the companion matrix
//! `L = [[0, I], [−S̃_2⁻¹S_0, −S̃_2⁻¹S̃_1]]` (`S̃_1 = ω_r S_1`, `S̃_2 = ω_r² S_2`) has
//! `S(s)⁻¹ = [I 0] (s − L)⁻¹ [0; S̃_2⁻¹]`; with `L = V diag(μ_k) V⁻¹`:
//!
//! ```text
//! y(s) = Σ_k φ_k (β⁰_k + s β¹_k) / (s − μ_k),    φ_k = V[0..2N, k],   β^j = V⁻¹ [0; S̃_2⁻¹ g̃_j]
//! ```
//!
//! Any output `o = c(w) + G(w) Δ` affine in `w` (the DTE harmonics, the mesh loads and
//! friction forces of docs/model.md §8) is then
//! `c(s) + Σ_k (ρ⁰_k + s ρ¹_k)(β⁰_k + s β¹_k)/(s − μ_k)` with `ρ^j_k = G^j φ_k`; dividing
//! the quadratic numerator by `s − μ_k` leaves
//!
//! ```text
//! o(s) = C_0 + s C_1 + Σ_k R_k / (s − μ_k),    R_k = (ρ⁰_k + μ_k ρ¹_k)(β⁰_k + μ_k β¹_k)
//! ```
//!
//! (the polynomial parts summed into `C_0`, `C_1` once): per speed one complex reciprocal
//! per pole and one complex product per pole and output. The poles come in conjugate
//! pairs (a real pencil), so each pair is summed once as twice its real part.

use alloc::vec::Vec;
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use crate::error::{Error, Result};
use crate::hbm::HarmonicOperator;

/// Outputs affine in `w`: `o(w) = c0 + w c1 + (g0 + w g1) Δ`, one row per output, over
/// the unknowns `Δ = [A_0, A_1, B_1, …, A_N, B_N]`. Column 0 of `g1` must be zero (as
/// it is for every output of docs/model.md §8: `D` annihilates the mean).
#[derive(Clone, Debug, PartialEq)]
pub struct Functional {
    /// Rows × `(2N+1)`.
    pub g0: DMatrix<f64>,
    /// Rows × `(2N+1)`, per unit `w` (rad/s).
    pub g1: DMatrix<f64>,
    /// Constant part.
    pub c0: DVector<f64>,
    /// Constant part per unit `w`.
    pub c1: DVector<f64>,
}

impl Functional {
    /// The unknowns themselves, rows `0..rows` of `Δ`.
    pub fn unknowns(rows: usize, order: usize) -> Self {
        let d = 2 * order + 1;
        Functional {
            g0: DMatrix::from_fn(rows, d, |r, c| if r == c { 1.0 } else { 0.0 }),
            g1: DMatrix::zeros(rows, d),
            c0: DVector::zeros(rows),
            c1: DVector::zeros(rows),
        }
    }

    /// Number of outputs.
    pub fn rows(&self) -> usize {
        self.g0.nrows()
    }

    /// The outputs at `w` for a solved `Δ` (the direct route): `c0 + w c1 + g0 Δ +
    /// w (g1 Δ)`, two products with `Δ` rather than forming `g0 + w g1` (at `N = 256`
    /// the whole DTE's rows are a 513 × 513 matrix, two of which were allocated and
    /// filled per speed).
    pub fn apply(&self, w: f64, delta: &DVector<f64>) -> DVector<f64> {
        let mut out = &self.c0 + &self.c1 * w;
        out.gemv(1.0, &self.g0, delta, 1.0);
        out.gemv(w, &self.g1, delta, 1.0);
        out
    }

    /// The rows `rows` stacked after those of `self`.
    pub fn stack(&self, other: &Functional) -> Functional {
        let stack = |a: &DMatrix<f64>, b: &DMatrix<f64>| {
            DMatrix::from_fn(a.nrows() + b.nrows(), a.ncols(), |r, c| {
                if r < a.nrows() {
                    a[(r, c)]
                } else {
                    b[(r - a.nrows(), c)]
                }
            })
        };
        let stack_v = |a: &DVector<f64>, b: &DVector<f64>| {
            DVector::from_iterator(a.len() + b.len(), a.iter().chain(b.iter()).copied())
        };
        Functional {
            g0: stack(&self.g0, &other.g0),
            g1: stack(&self.g1, &other.g1),
            c0: stack_v(&self.c0, &other.c0),
            c1: stack_v(&self.c1, &other.c1),
        }
    }
}

/// The residues of one functional: `o(s) = C_0 + s C_1 + Re Σ_k R_k/(s − μ_k)` over the
/// poles kept (one of each conjugate pair with its residue doubled; real poles once).
#[derive(Clone, Debug)]
pub struct Residues {
    rows: usize,
    /// `Re R_k` and `Im R_k`, pole-major (`re[k * rows + row]`), apart so that the sum
    /// per pole is two contiguous multiply-adds over the rows (vectorised).
    re: Vec<f64>,
    im: Vec<f64>,
    c0: Vec<f64>,
    c1: Vec<f64>,
}

/// The eigendecomposition of one order's pencil.
#[derive(Clone, Debug)]
pub struct Pencil {
    /// Order `N`.
    pub order: usize,
    /// Subharmonic index `ν`.
    pub subharmonic: usize,
    /// `ω_r`, rad/s: `s = w/ω_r`.
    pub scale: f64,
    /// Every eigenvalue `λ_k = ω_r μ_k` of the pencil, rad/s (values of the fundamental
    /// `w` where `K_h` is singular), in conjugate pairs.
    pub poles: Vec<Complex64>,
    /// `φ_k` of every pole: `2N` rows (`A_1, B_1, …`), pole-major.
    modes: Vec<Complex64>,
    /// Indices of the poles summed (`Im μ ≥ 0`) and their weights.
    kept: Vec<(usize, f64)>,
    /// `μ_k` of the poles summed and `|μ_k|²`, in the order of `kept`: a speed's weights
    /// then take no square root (`Complex::norm` was a tenth of a sweep's time).
    kept_mu: Vec<(Complex64, f64)>,
    /// `β⁰`, `β¹` of every pole.
    beta0: Vec<Complex64>,
    beta1: Vec<Complex64>,
    /// Elimination of the mean: `A_0 = x0c0 + s x0c1 + (x0g0 + s x0g1)·y`.
    x0c: (f64, f64),
    x0g0: Vec<f64>,
    x0g1: Vec<f64>,
}

impl Pencil {
    /// Eliminates the mean, linearises and decomposes. Refuses a zero mean stiffness, a
    /// zero mass, and an eigendecomposition that does not converge.
    pub fn new(op: &HarmonicOperator) -> Result<Self> {
        let n_ord = op.order;
        let n = 2 * n_ord;
        let k00 = op.stiffness[(0, 0)];
        if !(k00.is_finite() && k00 != 0.0 && op.m_e > 0.0 && op.m_e.is_finite()) {
            return Err(Error::invalid(
                "mesh.stiffness",
                "the pencil needs a non-zero mean stiffness and a positive mass",
            ));
        }
        let scale = libm::sqrt((k00 / op.m_e).abs());
        let nu = op.subharmonic as f64;
        let rate = nu / core::f64::consts::TAU;
        // y-block of P[K], P[C]D with the mean eliminated; s-scaled.
        let s0 = DMatrix::from_fn(n, n, |r, c| {
            op.stiffness[(r + 1, c + 1)] - op.stiffness[(r + 1, 0)] * op.stiffness[(0, c + 1)] / k00
        });
        let s1 = DMatrix::from_fn(n, n, |r, c| {
            scale
                * (op.damping[(r + 1, c + 1)]
                    - op.stiffness[(r + 1, 0)] * op.damping[(0, c + 1)] / k00)
        });
        // S̃_2 = −m_e ω_r² q², its inverse per row
        let s2_inv: Vec<f64> = (0..n)
            .map(|r| {
                let q = (r / 2 + 1) as f64;
                -1.0 / (op.m_e * scale * scale * q * q)
            })
            .collect();
        let m = 2 * n;
        let l = faer::Mat::<f64>::from_fn(m, m, |r, c| {
            if r < n {
                if c == r + n { 1.0 } else { 0.0 }
            } else if c < n {
                -s2_inv[r - n] * s0[(r - n, c)]
            } else {
                -s2_inv[r - n] * s1[(r - n, c - n)]
            }
        });
        let eig = faer::linalg::solvers::Eigen::new_from_real(l.as_ref()).map_err(|_| {
            Error::invalid(
                "solver.order",
                "the eigendecomposition of the harmonic pencil did not converge",
            )
        })?;
        let u = eig.U();
        let mu: Vec<Complex64> = (0..m).map(|k| eig.S()[k]).collect();
        // right-hand side in y: g(w) = g0 + w g1, scaled to s
        let r0 = (op.rhs_static[0], rate * op.rhs_rate[0]);
        let g0: Vec<f64> = (0..n)
            .map(|r| op.rhs_static[r + 1] - op.stiffness[(r + 1, 0)] * r0.0 / k00)
            .collect();
        let g1: Vec<f64> = (0..n)
            .map(|r| scale * (rate * op.rhs_rate[r + 1] - op.stiffness[(r + 1, 0)] * r0.1 / k00))
            .collect();
        let rhs = faer::Mat::<Complex64>::from_fn(m, 2, |r, c| {
            if r < n {
                Complex64::new(0.0, 0.0)
            } else {
                let g = if c == 0 { g0[r - n] } else { g1[r - n] };
                Complex64::new(s2_inv[r - n] * g, 0.0)
            }
        });
        let lu = u.partial_piv_lu();
        let beta = faer::linalg::solvers::Solve::solve(&lu, rhs.as_ref());
        let mut modes = Vec::with_capacity(m * n);
        for k in 0..m {
            for r in 0..n {
                modes.push(u[(r, k)]);
            }
        }
        let beta0: Vec<Complex64> = (0..m).map(|k| beta[(k, 0)]).collect();
        let beta1: Vec<Complex64> = (0..m).map(|k| beta[(k, 1)]).collect();
        if beta0
            .iter()
            .chain(&beta1)
            .chain(&modes)
            .any(|z| !z.is_finite())
        {
            return Err(Error::Singular {
                what: "eigenvectors of the harmonic pencil".into(),
                rcond: 0.0,
            });
        }
        let kept = conjugate_halves(&mu)?;
        let poles: Vec<Complex64> = mu.iter().map(|z| z * scale).collect();
        // as `residues` takes them, from the poles in rad/s
        let kept_mu = kept
            .iter()
            .map(|&(k, _)| {
                let m = poles[k] / scale;
                (m, m.norm_sqr())
            })
            .collect();
        Ok(Pencil {
            order: n_ord,
            subharmonic: op.subharmonic,
            scale,
            poles,
            modes,
            kept,
            kept_mu,
            beta0,
            beta1,
            x0c: (r0.0 / k00, scale * r0.1 / k00),
            x0g0: (0..n).map(|c| -op.stiffness[(0, c + 1)] / k00).collect(),
            x0g1: (0..n)
                .map(|c| -scale * op.damping[(0, c + 1)] / k00)
                .collect(),
        })
    }

    /// The residues of `f` (over `Δ` of this order).
    pub fn residues(&self, f: &Functional) -> Result<Residues> {
        let n = 2 * self.order;
        let rows = f.rows();
        if f.g0.ncols() != n + 1 || f.g1.ncols() != n + 1 {
            return Err(Error::invalid(
                "sweep",
                "a functional of another order than the pencil's",
            ));
        }
        if f.g1.column(0).iter().any(|&v| v != 0.0) {
            return Err(Error::invalid(
                "sweep",
                "an output whose rate part depends on the mean unknown",
            ));
        }
        // In y and s: G0y = g0[:,1:] + g0[:,0] x0g0, G1y = ω_r g1[:,1:] + g0[:,0] x0g1,
        // constants c0 + g0[:,0] x0c0, ω_r c1 + g0[:,0] x0c1.
        let g0y = DMatrix::from_fn(rows, n, |r, c| {
            f.g0[(r, c + 1)] + f.g0[(r, 0)] * self.x0g0[c]
        });
        let g1y = DMatrix::from_fn(rows, n, |r, c| {
            self.scale * f.g1[(r, c + 1)] + f.g0[(r, 0)] * self.x0g1[c]
        });
        let mut re = Vec::with_capacity(self.kept.len() * rows);
        let mut im = Vec::with_capacity(self.kept.len() * rows);
        let mut c0: Vec<f64> = (0..rows)
            .map(|r| f.c0[r] + f.g0[(r, 0)] * self.x0c.0)
            .collect();
        let mut c1: Vec<f64> = (0..rows)
            .map(|r| self.scale * f.c1[r] + f.g0[(r, 0)] * self.x0c.1)
            .collect();
        for &(k, weight) in &self.kept {
            let phi = &self.modes[k * n..(k + 1) * n];
            let mu = self.poles[k] / self.scale;
            let (b0, b1) = (self.beta0[k], self.beta1[k]);
            for r in 0..rows {
                let mut rho0 = Complex64::new(0.0, 0.0);
                let mut rho1 = Complex64::new(0.0, 0.0);
                for (c, p) in phi.iter().enumerate() {
                    rho0 += p * g0y[(r, c)];
                    rho1 += p * g1y[(r, c)];
                }
                // (ρ0 + sρ1)(β0 + sβ1)/(s − μ) = cs + (b + cμ) + R/(s − μ)
                let (qa, qb, qc) = (rho0 * b0, rho0 * b1 + rho1 * b0, rho1 * b1);
                c0[r] += weight * (qb + qc * mu).re;
                c1[r] += weight * qc.re;
                let r = (qa + qb * mu + qc * mu * mu) * weight;
                re.push(r.re);
                im.push(r.im);
            }
        }
        Ok(Residues {
            rows,
            re,
            im,
            c0,
            c1,
        })
    }

    /// The poles summed (one of each conjugate pair, `Im λ ≥ 0`), as indices into
    /// [`Pencil::poles`].
    pub fn kept(&self) -> impl Iterator<Item = usize> + '_ {
        self.kept.iter().map(|&(k, _)| k)
    }

    /// `φ_k`: the mode of pole `k` on the unknowns `A_1, B_1, …, A_N, B_N`.
    pub fn mode(&self, k: usize) -> &[Complex64] {
        let n = 2 * self.order;
        &self.modes[k * n..(k + 1) * n]
    }

    /// `1/(s − μ_k)` of the poles kept at the fundamental `w` (rad/s); `None` when `w`
    /// is a pole to round-off (an undamped resonance: `K_h` is singular there).
    pub fn weights(&self, w: f64) -> Option<Vec<Complex64>> {
        let s = w / self.scale;
        let mut out = Vec::with_capacity(self.kept_mu.len());
        for &(mu, mu2) in &self.kept_mu {
            // `0.0 − Im μ` as `Complex::sub` forms it (a real pole's +0.0 gives −0.0)
            let d = Complex64::new(s - mu.re, 0.0 - mu.im);
            // |d| ≤ 1e-13 max(|μ|, |s|), squared
            let d2 = d.norm_sqr();
            if d2 <= 1e-26 * mu2.max(s * s) {
                return None;
            }
            out.push(Complex64::new(d.re / d2, -d.im / d2));
        }
        Some(out)
    }

    /// The outputs of `res` at `w` with the weights `z` of [`Pencil::weights`] at that
    /// `w`: `o_r = C_0 + s C_1 + Σ_k (Re R_kr Re z_k − Im R_kr Im z_k)`, summed pole by
    /// pole in the order of the poles.
    pub fn evaluate(&self, res: &Residues, w: f64, z: &[Complex64], out: &mut Vec<f64>) {
        let s = w / self.scale;
        let rows = res.rows;
        assert!(
            res.re.len() == z.len() * rows,
            "Pencil::evaluate: weights of another pencil than the residues'"
        );
        out.clear();
        out.extend((0..rows).map(|r| res.c0[r] + s * res.c1[r]));
        crate::on_cpu::dispatch(PoleSum {
            re: &res.re,
            im: &res.im,
            z,
            out,
        });
    }
}

/// The pole sums of [`Pencil::evaluate`] onto `out` (the rows), four poles per pass over
/// the rows so that each output is loaded and stored once per four poles; each row still
/// adds its poles one at a time in order, so the sum rounds as a pass per pole would.
struct PoleSum<'a> {
    re: &'a [f64],
    im: &'a [f64],
    z: &'a [Complex64],
    out: &'a mut [f64],
}

impl crate::on_cpu::Kernel for PoleSum<'_> {
    type Output = ();

    #[inline(always)]
    fn run(self) {
        let rows = self.out.len();
        if rows == 0 {
            return;
        }
        let blocks = self
            .re
            .chunks_exact(4 * rows)
            .zip(self.im.chunks_exact(4 * rows));
        let whole = self.z.len() / 4;
        for ((re, im), z) in blocks.zip(self.z.chunks_exact(4)).take(whole) {
            let (r0, r1, r2, r3) = quarters(re, rows);
            let (i0, i1, i2, i3) = quarters(im, rows);
            for (r, o) in self.out.iter_mut().enumerate() {
                let mut v = *o;
                v += r0[r] * z[0].re - i0[r] * z[0].im;
                v += r1[r] * z[1].re - i1[r] * z[1].im;
                v += r2[r] * z[2].re - i2[r] * z[2].im;
                v += r3[r] * z[3].re - i3[r] * z[3].im;
                *o = v;
            }
        }
        for (k, zk) in self.z.iter().enumerate().skip(4 * whole) {
            let re = &self.re[k * rows..(k + 1) * rows];
            let im = &self.im[k * rows..(k + 1) * rows];
            for ((o, a), b) in self.out.iter_mut().zip(re).zip(im) {
                *o += a * zk.re - b * zk.im;
            }
        }
    }
}

/// The four pole-major blocks of `rows` in `block` (`4 rows` long).
#[inline(always)]
fn quarters(block: &[f64], rows: usize) -> (&[f64], &[f64], &[f64], &[f64]) {
    let (a, rest) = block.split_at(rows);
    let (b, rest) = rest.split_at(rows);
    let (c, d) = rest.split_at(rows);
    (a, b, c, &d[..rows])
}

/// The poles with `Im μ ≥ 0`, each conjugate pair once with weight 2 and real poles with
/// weight 1; refuses a spectrum that is not closed under conjugation (it would make the
/// sum complex).
fn conjugate_halves(mu: &[Complex64]) -> Result<Vec<(usize, f64)>> {
    let mut kept = Vec::new();
    let (mut upper, mut lower) = (0usize, 0usize);
    for (k, z) in mu.iter().enumerate() {
        if z.im > 0.0 {
            kept.push((k, 2.0));
            upper += 1;
        } else if z.im == 0.0 {
            kept.push((k, 1.0));
        } else {
            lower += 1;
        }
    }
    if upper != lower {
        return Err(Error::invalid(
            "sweep",
            "the pencil's eigenvalues are not in conjugate pairs",
        ));
    }
    Ok(kept)
}
