//! Nonlinear harmonic balance of the backlash model (docs/model.md §11): the Galerkin
//! residual of docs/model.md §5 plus the contact correction, its Jacobian, and Newton's
//! method from the linear solution.
//!
//! With `Δ = [A_0, A_1, B_1, …]` (harmonics of the period `ν t_c`) and the linear
//! operator `K_h(t_c)`, `rhs(t_c)` of [`crate::hbm::HarmonicOperator`],
//!
//! ```text
//! R(Δ) = (K_h + P[κ] + Ω_f P[γ] D) Δ − rhs + P₀[χ_B K₁ b_l − κ ε] + P₀[−γ ε′]/t_c
//! ```
//!
//! (`κ`, `γ` of [`super::correction`], which depend on `Δ` through the switching
//! instants). The Jacobian is the bracket plus, for every switching instant `s_j` where
//! `γ` jumps by `[γ]_j`, the rank-one term `([γ]_j/(ν t_c)) ψ(s_j) φ(s_j)ᵀ`, with `φ =
//! [1, cos 2πs, sin 2πs, …]` and `ψ = [1, 2 cos 2πs, 2 sin 2πs, …]` (a moving
//! switching instant carries the jump of the damping force `[γ]_j ḋ` with it; `ḋ`
//! cancels against `∂s_j/∂Δ = −φ/ḋ`, so the term stays finite at a grazing contact).
//! Where `d > 0` throughout, `κ = γ = 0` and `R` is the linear residual.

use alloc::format;
use nalgebra::{DMatrix, DVector};

use super::Backlash;
use super::correction::{Correction, CorrectionFunctions};
use super::deflection::Deflection;
use crate::error::{Error, Result};
use crate::hbm::HarmonicOperator;
use crate::hbm::Variant;
use crate::hbm::galerkin::galerkin_operator;
use crate::hbm::linsolve::solve_checked;
use crate::hbm::projection::harmonic_matrix;
use crate::model::GearModel;
use crate::series::Series;
use crate::side_by_side::both;

/// How the harmonics of the contact correction are computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ForceHarmonics {
    /// Exact Fourier integrals between the switching instants (the default; see
    /// [`CorrectionFunctions::exact`]).
    Exact,
    /// Alternating frequency/time with `oversampling · (2N + 1)` samples per period
    /// ([`CorrectionFunctions::aft`]).
    Aft {
        /// Samples per unknown.
        oversampling: usize,
    },
}

/// Newton settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NewtonOptions {
    /// Iterations before giving up.
    pub max_iterations: usize,
    /// Converged when the step satisfies `‖δΔ‖_∞ ≤ tolerance ‖Δ‖_∞`.
    pub tolerance: f64,
}

impl Default for NewtonOptions {
    fn default() -> Self {
        NewtonOptions {
            max_iterations: 60,
            tolerance: 1e-11,
        }
    }
}

/// `R`, `∂R/∂Δ` and `∂R/∂f` (`f = 1/t_c`, the mesh frequency in Hz) at one point.
#[derive(Clone, Debug, PartialEq)]
pub struct HbmLinearization {
    /// `R(Δ)`, N.
    pub residual: DVector<f64>,
    /// `∂R/∂Δ`, N/m.
    pub jacobian: DMatrix<f64>,
    /// `∂R/∂f`, N s.
    pub d_frequency: DVector<f64>,
    /// Whether the solution leaves the drive flank.
    pub contact_loss: bool,
}

/// A converged Newton solve.
#[derive(Clone, Debug, PartialEq)]
pub struct NewtonSolution {
    /// `Δ` at the solution.
    pub delta: DVector<f64>,
    /// Newton iterations.
    pub iterations: usize,
    /// `‖R‖_∞` at the last evaluated iterate, N.
    pub residual: f64,
}

/// Orders up to which the square-root pieces of the correction are tabulated (above it
/// they are integrated afresh at every evaluation). The tables of order `N` take about
/// `0.3 N²` kB for nasa-like (4.9 MB at 128); they make an order-128 evaluation 4–5×
/// faster there (0.7–0.9 against 3.5 ms, measured), and building them costs about two
/// evaluations.
pub const TABULATED_ORDER: usize = 128;

/// Most bytes the tables of one [`BacklashHbm`] may take: a model whose stiffness has
/// many knots (a fine table from a contact analysis: every segment has at least two
/// panels per square-root term) gets its tables at the highest order, halved from
/// [`TABULATED_ORDER`], that fits.
pub const TABLE_BUDGET: usize = 32 << 20;

/// The nonlinear harmonic balance of one gear model under the backlash law, prepared
/// for any speed up to its maximum order (lower orders use the leading blocks of the
/// variant E Galerkin operator).
pub struct BacklashHbm<'a> {
    model: &'a GearModel,
    law: Backlash,
    nu: usize,
    operator: HarmonicOperator,
    functions: CorrectionFunctions,
    /// How the correction's harmonics are computed.
    pub force: ForceHarmonics,
    /// Newton settings.
    pub newton: NewtonOptions,
}

fn inf_norm(v: &DVector<f64>) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

impl<'a> BacklashHbm<'a> {
    /// Prepares the operator (variant E Galerkin at `max_order`) and the correction
    /// functions for subharmonic index `nu`.
    pub fn new(model: &'a GearModel, law: Backlash, max_order: usize, nu: usize) -> Result<Self> {
        if max_order == 0 {
            return Err(Error::invalid(
                "solver.order",
                "N = 0 has no harmonics; give N >= 1 or \"auto\"",
            ));
        }
        if nu == 0 {
            return Err(Error::invalid("solver.subharmonic", "must be at least 1"));
        }
        let mut functions = CorrectionFunctions::new(model, &law)?;
        // the tables and the operator are independent
        let (_, operator) = both(
            || functions.tabulate_within(nu, max_order.min(TABULATED_ORDER), TABLE_BUDGET),
            || galerkin_operator(model, Variant::Exact, max_order, nu),
        );
        let operator = operator?;
        Ok(BacklashHbm {
            model,
            law,
            nu,
            operator,
            functions,
            force: ForceHarmonics::Exact,
            newton: NewtonOptions::default(),
        })
    }

    /// The model.
    pub fn model(&self) -> &GearModel {
        self.model
    }

    /// The contact law.
    pub fn law(&self) -> &Backlash {
        &self.law
    }

    /// Subharmonic index `ν`.
    pub fn subharmonic(&self) -> usize {
        self.nu
    }

    /// Largest order.
    pub fn max_order(&self) -> usize {
        self.operator.order
    }

    fn check(&self, n: usize, t_c: f64, delta: &DVector<f64>) -> Result<()> {
        if n == 0 || n > self.operator.order {
            return Err(Error::invalid(
                "solver.order",
                format!("order {n} is outside 1..={}", self.operator.order),
            ));
        }
        if delta.len() != 2 * n + 1 {
            return Err(Error::invalid(
                "dte",
                format!(
                    "{} coefficients for order {n} (need {})",
                    delta.len(),
                    2 * n + 1
                ),
            ));
        }
        if !(t_c.is_finite() && t_c > 0.0) {
            return Err(Error::invalid("speed_rpm", format!("mesh period {t_c} s")));
        }
        if !delta.iter().all(|v| v.is_finite()) {
            return Err(Error::convergence(
                "nonlinear harmonic balance",
                "the iterate has non-finite coefficients",
            ));
        }
        Ok(())
    }

    /// The correction's harmonics for `Δ` at order `n`.
    pub fn correction(&self, n: usize, delta: &DVector<f64>) -> Correction {
        let dte = Series::from_slice(delta.as_slice());
        let defl = Deflection::new(&dte, self.nu, self.model.static_error.as_ref());
        match self.force {
            ForceHarmonics::Exact => {
                let iv = defl.intervals(self.law.backlash);
                self.functions.exact(&iv, self.nu, n)
            }
            ForceHarmonics::Aft { oversampling } => {
                let m = oversampling.max(1) * (2 * n + 1);
                self.functions.aft(&defl, self.nu, n, m)
            }
        }
    }

    /// `R`, `∂R/∂Δ`, `∂R/∂f` at order `n`, mesh period `t_c` (s).
    pub fn linearize(&self, n: usize, t_c: f64, delta: &DVector<f64>) -> Result<HbmLinearization> {
        Ok(self.linearize_homotopy(n, t_c, delta, 1.0)?.0)
    }

    /// The same for the homotopy `R_θ = R_linear + θ (R − R_linear)` from the linear model
    /// (`θ = 0`) to the backlash model (`θ = 1`), and `∂R_θ/∂θ = R − R_linear` (the
    /// projected contact correction).
    pub fn linearize_homotopy(
        &self,
        n: usize,
        t_c: f64,
        delta: &DVector<f64>,
        theta: f64,
    ) -> Result<(HbmLinearization, DVector<f64>)> {
        self.check(n, t_c, delta)?;
        let sys = self.operator.at_order(n, t_c);
        let mut jac = sys.matrix;
        let nu = self.nu as f64;
        let w = core::f64::consts::TAU / (nu * t_c);
        let dim = 2 * n + 1;
        // ∂R/∂Ω_f Δ: the linear P[C] D Δ plus θ P[γ] D Δ
        let mut damping_rate = self.operator.damping.view((0, 0), (dim, dim)) * delta;
        let mut residual = &jac * delta - &sys.rhs;
        let corr = self.correction(n, delta);
        let mut dtheta = DVector::zeros(dim);
        let mut extra_rate = DVector::zeros(dim);
        if corr.active {
            // P[κ] + Ω_f P[γ] D in one pass
            let mut cj = harmonic_matrix(
                n,
                &|q| corr.stiffness.coef(q),
                &|q| corr.damping.coef(q),
                w,
                0.0,
            );
            let dte = Series::from_slice(delta.as_slice());
            let gamma_rate = corr
                .damping
                .product(&dte.derivative(), n)
                .scaled(1.0 / core::f64::consts::TAU);
            extra_rate = DVector::from_vec(corr.force_rate.to_vec());
            dtheta = &cj * delta + DVector::from_vec(corr.force.to_vec()) + &extra_rate / t_c;
            for &(s, jump) in &corr.jumps {
                let coef = jump / (nu * t_c);
                let mut phi = DVector::zeros(dim);
                phi[0] = 1.0;
                for q in 1..=n {
                    let x = core::f64::consts::TAU * q as f64 * s;
                    phi[2 * q - 1] = libm::cos(x);
                    phi[2 * q] = libm::sin(x);
                }
                let mut psi = &phi * 2.0;
                psi[0] = 1.0;
                cj.ger(coef, &psi, &phi, 1.0);
            }
            // in place: K_h of order 64 is 129 × 129
            jac.zip_apply(&cj, |a, b| *a += theta * b);
            damping_rate += DVector::from_vec(gamma_rate.to_vec()) * theta;
            residual += &dtheta * theta;
            extra_rate *= theta;
        }
        // ∂R/∂f: Ω_f = 2π f/ν
        let dwdf = core::f64::consts::TAU / nu;
        let mut d_frequency = damping_rate * dwdf;
        for q in 1..=n {
            let m = 2.0 * self.operator.m_e * w * dwdf * (q * q) as f64;
            d_frequency[2 * q - 1] -= m * delta[2 * q - 1];
            d_frequency[2 * q] -= m * delta[2 * q];
        }
        d_frequency -= self.operator.rhs_rate.rows(0, dim);
        d_frequency += &extra_rate;
        if !residual.iter().all(|v| v.is_finite()) {
            return Err(Error::convergence(
                "nonlinear harmonic balance",
                "the residual is not finite",
            ));
        }
        Ok((
            HbmLinearization {
                residual,
                jacobian: jac,
                d_frequency,
                contact_loss: corr.active,
            },
            dtheta,
        ))
    }

    /// The linear (no separation) Galerkin solution at order `n`.
    pub fn linear_solution(&self, n: usize, t_c: f64) -> Result<DVector<f64>> {
        let s = self.operator.at_order(n, t_c).solve()?;
        Ok(DVector::from_vec(s.to_vec()))
    }

    /// Newton's method at order `n` from `start`, with a backtracking line search on
    /// `‖R‖₂` (the residual is only piecewise smooth, and far from the solution a full
    /// step may overshoot a switching instant). An [`Error::Convergence`] when it does
    /// not converge, an [`Error::Singular`] when the Jacobian is singular.
    pub fn solve_from(&self, n: usize, t_c: f64, start: &DVector<f64>) -> Result<NewtonSolution> {
        let mut x = start.clone();
        let mut lin = self.linearize(n, t_c, &x)?;
        let mut norm = lin.residual.norm();
        let mut last_step = f64::INFINITY;
        for it in 1..=self.newton.max_iterations {
            let dx = solve_checked(lin.jacobian.clone(), &(-&lin.residual), "Jacobian")?;
            let step = inf_norm(&dx);
            let scale = inf_norm(&x).max(f64::MIN_POSITIVE);
            if step <= self.newton.tolerance * scale {
                x += &dx;
                return Ok(NewtonSolution {
                    delta: x,
                    iterations: it,
                    residual: inf_norm(&lin.residual),
                });
            }
            let mut alpha = 1.0;
            let (next, next_lin) = loop {
                let trial = &x + &dx * alpha;
                match self.linearize(n, t_c, &trial) {
                    Ok(l)
                        if l.residual.norm() <= (1.0 - 1e-4 * alpha) * norm
                            || alpha < 1.0 / 64.0 =>
                    {
                        break (trial, l);
                    }
                    Ok(_) | Err(Error::Convergence { .. }) if alpha >= 1.0 / 64.0 => alpha *= 0.5,
                    Ok(l) => break (trial, l),
                    Err(e) => return Err(e),
                }
            };
            last_step = alpha * step / scale;
            x = next;
            lin = next_lin;
            norm = lin.residual.norm();
        }
        Err(Error::convergence(
            "nonlinear harmonic balance",
            format!(
                "Newton did not converge in {} iterations at order {n}, t_c = {t_c:.6e} s (last relative step {last_step:.3e}, residual {:.3e} N)",
                self.newton.max_iterations,
                inf_norm(&lin.residual)
            ),
        ))
    }

    /// Newton from the linear solution at order `n`.
    pub fn solve(&self, n: usize, t_c: f64) -> Result<NewtonSolution> {
        let start = self.linear_solution(n, t_c)?;
        self.solve_from(n, t_c, &start)
    }
}

/// `Δ` padded with zeros (or truncated) to order `n`.
pub fn resize(delta: &DVector<f64>, n: usize) -> DVector<f64> {
    DVector::from_fn(2 * n + 1, |i, _| delta.get(i).copied().unwrap_or(0.0))
}

/// `Δ` as a [`Series`].
pub fn to_series(delta: &DVector<f64>) -> Series {
    Series::from_slice(delta.as_slice())
}
