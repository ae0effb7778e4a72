//! One Gauss–Legendre step of the linear ODE `x' = A(τ) x + f(τ)`, as an affine map
//! `x_1 = S x_0 + g` ([`Stepper`]).
//!
//! A step of a piece with map `τ(u)` integrates `dx/du = τ'(u) (A(τ) x + f(τ))` over
//! `[u_0, u_1]` (for an ordinary segment `τ' = h` is constant). With `Δu = u_1 − u_0`,
//! `u_j = u_0 + c_j Δu`, `τ_j = τ(u_j)`, `d_j = Δu τ'(u_j)` and the scaled stage
//! derivatives `K̃_j = Δu K_j`, the stage equations
//!
//! ```text
//! K̃_j = d_j (A(τ_j) X_j + f(τ_j)),   X_j = x_0 + Σ_l a_jl K̃_l
//! ```
//!
//! are the linear system `Σ_l (δ_jl I − d_j a_jl A_j) K̃_l = d_j A_j x_0 + d_j f_j` of size
//! `s·n`. It is factorised once and solved for the `n + 1` right-hand-side columns
//! `[d_j A_j | d_j f_j]`, which gives `K̃ = K̃x x_0 + K̃f` for every `x_0` at once, so
//! `S = I + Σ_j b_j K̃x_j` and `g = Σ_j b_j K̃f_j`. All storage is allocated once in
//! [`Stepper::new`].

use super::gauss::GaussLegendre;
use super::grid::{Step, eval_checked};
use super::{PeriodicLinearSystem, TimeError};
use alloc::vec;
use alloc::vec::Vec;
use nalgebra::{DMatrix, DVector};

/// Workspace of the step solver for one system.
pub(crate) struct Stepper<'a, S: ?Sized> {
    sys: &'a S,
    gl: GaussLegendre,
    n: usize,
    s: usize,
    a: Vec<DMatrix<f64>>,
    f: Vec<DVector<f64>>,
    mat: Vec<f64>,
    piv: Vec<usize>,
    /// `K̃` as a column-major `(s·n) × (n+1)` matrix: columns `0..n` are `K̃x`, column `n`
    /// `K̃f` (entry `(r, q)` at `q·s·n + r`, row `r = j·n + p` for stage `j`, component `p`).
    k: Vec<f64>,
    taus: Vec<f64>,
    ds: Vec<f64>,
    scratch: Vec<f64>,
    /// The solved stage systems of whole grid steps ([`Stepper::solve_kept`]).
    kept: KeptSteps,
}

/// `K̃`, `τ_j` and `d_j` of the whole steps of a grid, by step index, once solved: a
/// periodic system meets the same steps every period, and the attractor census and the
/// long transients integrate thousands of periods (the stage systems' evaluation,
/// factorisation and solves were 60 % of a census, perf). A kept step is a copy of what
/// solving it again gives, so the flow is the same to the bit.
#[derive(Default)]
struct KeptSteps {
    /// Record `i` at `i · len`: `K̃` (`s·n·(n+1)`), then `τ_j`, then `d_j`.
    data: Vec<f64>,
    have: Vec<bool>,
}

impl<'a, S: PeriodicLinearSystem + ?Sized> Stepper<'a, S> {
    pub(crate) fn new(sys: &'a S, stages: usize) -> Result<Self, TimeError> {
        Ok(Self::with_method(sys, GaussLegendre::new(stages)?))
    }

    /// A stepper with a method already built (several systems share one tableau).
    pub(crate) fn with_method(sys: &'a S, gl: GaussLegendre) -> Self {
        let stages = gl.stages();
        let n = sys.dim();
        let s = stages;
        let m = s * n;
        Stepper {
            sys,
            gl,
            n,
            s,
            a: (0..s).map(|_| DMatrix::zeros(n, n)).collect(),
            f: (0..s).map(|_| DVector::zeros(n)).collect(),
            mat: vec![0.0; m * m],
            piv: vec![0; m],
            k: vec![0.0; m * (n + 1)],
            taus: vec![0.0; s],
            ds: vec![0.0; s],
            scratch: vec![0.0; s * (n + 1)],
            kept: KeptSteps::default(),
        }
    }

    pub(crate) fn stages(&self) -> usize {
        self.s
    }

    /// Stage time `τ_j` of the last solved step.
    pub(crate) fn tau(&self, j: usize) -> f64 {
        self.taus[j]
    }

    /// Quadrature weight `b_j d_j` (in τ) of stage `j` of the last solved step.
    pub(crate) fn quad_weight(&self, j: usize) -> f64 {
        self.gl.weights()[j] * self.ds[j]
    }

    /// Evaluates the stages and solves the stage system of `step`.
    pub(crate) fn solve(&mut self, step: &Step) -> Result<(), TimeError> {
        let (n, s) = (self.n, self.s);
        let m = s * n;
        let du = step.u1 - step.u0;
        for j in 0..s {
            let u = step.u0 + self.gl.nodes()[j] * du;
            let tau = step.map.tau(u);
            self.taus[j] = tau;
            self.ds[j] = du * step.map.dtau(u);
            eval_checked(self.sys, tau, &mut self.a[j], &mut self.f[j], n)?;
        }
        let w = n + 1;
        for j in 0..s {
            let d = self.ds[j];
            let aj = &self.a[j];
            for p in 0..n {
                let r = j * n + p;
                let row = &mut self.mat[r * m..(r + 1) * m];
                for l in 0..s {
                    let c = -d * self.gl.a(j, l);
                    for q in 0..n {
                        row[l * n + q] = c * aj[(p, q)];
                    }
                }
                row[r] += 1.0;
                for q in 0..n {
                    self.k[q * m + r] = d * aj[(p, q)];
                }
                self.k[n * m + r] = d * self.f[j][p];
            }
        }
        if !super::lu::factor(&mut self.mat, m, &mut self.piv) {
            return Err(TimeError::SingularStage { tau: step.tau0() });
        }
        super::lu::solve(&self.mat, m, &self.piv, &mut self.k, w);
        Ok(())
    }

    /// [`Stepper::solve`] of `step`, the whole step `slot` of a grid of `slots` steps
    /// (the same step at every call with that slot): solved at its first call, copied
    /// from the kept solution after.
    pub(crate) fn solve_kept(
        &mut self,
        step: &Step,
        slot: usize,
        slots: usize,
    ) -> Result<(), TimeError> {
        let (kl, s) = (self.k.len(), self.s);
        let len = kl + 2 * s;
        if self.kept.have.len() != slots {
            self.kept.have = vec![false; slots];
            self.kept.data = vec![0.0; slots * len];
        }
        let rec = &mut self.kept.data[slot * len..(slot + 1) * len];
        if self.kept.have[slot] {
            self.k.copy_from_slice(&rec[..kl]);
            self.taus.copy_from_slice(&rec[kl..kl + s]);
            self.ds.copy_from_slice(&rec[kl + s..]);
            return Ok(());
        }
        self.solve(step)?;
        let rec = &mut self.kept.data[slot * len..(slot + 1) * len];
        rec[..kl].copy_from_slice(&self.k);
        rec[kl..kl + s].copy_from_slice(&self.taus);
        rec[kl + s..].copy_from_slice(&self.ds);
        self.kept.have[slot] = true;
        Ok(())
    }

    /// The step's affine map `x_1 = S x_0 + g`: `smat` row-major `n×n`, `g` length `n`.
    pub(crate) fn propagator(&self, smat: &mut [f64], g: &mut [f64]) {
        let n = self.n;
        let m = self.s * n;
        let b = self.gl.weights();
        for p in 0..n {
            for q in 0..=n {
                let col = &self.k[q * m..(q + 1) * m];
                let mut acc = 0.0;
                for j in 0..self.s {
                    acc += b[j] * col[j * n + p];
                }
                if q < n {
                    smat[p * n + q] = acc + if p == q { 1.0 } else { 0.0 };
                } else {
                    g[p] = acc;
                }
            }
        }
    }

    /// The scaled stage derivatives `K̃_j = K̃x_j x_0 + K̃f_j` of the last solved step for
    /// the start state `x0`: `out[j·n + p]` (length s·n). With them the collocation
    /// polynomial is `u(θ) = x_0 + Σ_j K̃_j L_j(θ)`, `L_j` the dense weights of
    /// [`GaussLegendre::dense_weights`], and the stage states are `θ = c_j`.
    pub(crate) fn stage_increments(&self, x0: &[f64], out: &mut [f64]) {
        let n = self.n;
        let m = self.s * n;
        for r in 0..m {
            let mut acc = self.k[n * m + r];
            for q in 0..n {
                acc += self.k[q * m + r] * x0[q];
            }
            out[r] = acc;
        }
    }

    /// The Gauss–Legendre method of the stepper.
    pub(crate) fn method(&self) -> &GaussLegendre {
        &self.gl
    }

    /// For the output `v = wᵀx`, the stage values as affine functions of `x_0`:
    /// `v(X_j) = Σ_q out[j(n+1) + q] x_0q + out[j(n+1) + n]`.
    pub(crate) fn stage_output(&mut self, wt: &[f64], out: &mut [f64]) {
        let n = self.n;
        let w = n + 1;
        let m = self.s * n;
        // wk_l = wᵀ K̃_l (n + 1 coefficients).
        for l in 0..self.s {
            for q in 0..w {
                let col = &self.k[q * m + l * n..q * m + (l + 1) * n];
                self.scratch[l * w + q] = col.iter().zip(wt).map(|(k, c)| k * c).sum();
            }
        }
        for j in 0..self.s {
            let o = &mut out[j * w..(j + 1) * w];
            o[..n].copy_from_slice(wt);
            o[n] = 0.0;
            for l in 0..self.s {
                let a = self.gl.a(j, l);
                let wk = &self.scratch[l * w..(l + 1) * w];
                for q in 0..w {
                    o[q] += a * wk[q];
                }
            }
        }
    }
}

/// `x ← S x + g` for row-major `S` (`tmp` has length n).
pub(crate) fn apply(smat: &[f64], g: &[f64], x: &mut [f64], tmp: &mut [f64]) {
    let n = x.len();
    for p in 0..n {
        let row = &smat[p * n..(p + 1) * n];
        let mut acc = g[p];
        for q in 0..n {
            acc += row[q] * x[q];
        }
        tmp[p] = acc;
    }
    x.copy_from_slice(tmp);
}

/// `m ← a m` for row-major `n×n` matrices (`tmp` has length n²).
pub(crate) fn mat_mul_left(a: &[f64], m: &mut [f64], tmp: &mut [f64], n: usize) {
    for p in 0..n {
        for q in 0..n {
            let mut acc = 0.0;
            for r in 0..n {
                acc += a[p * n + r] * m[r * n + q];
            }
            tmp[p * n + q] = acc;
        }
    }
    m.copy_from_slice(tmp);
}
