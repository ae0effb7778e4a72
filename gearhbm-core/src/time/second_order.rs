//! The monodromy of a scalar second-order equation `x″ = α(τ) x + β(τ) x′ + g(τ)`, i.e.
//! the 2-state system with `A = [[0, 1], [α, β]]` and `f = [0, g]` (the SDOF gear
//! equation of docs/model.md §7), by the same Gauss–Legendre method and step grid as
//! [`super::monodromy`], with the stage system reduced from `2s` to `s` unknowns.
//!
//! With `G = a · diag(d)` (`a` the Butcher matrix, `d_j` the stage step factors) the
//! stage values obey `X1 = x01 1 + G X2` and `X2 = x02 1 + G (α X1 + β X2 + g)`
//! (products with `α`, `β`, `g` taken stage by stage), so
//!
//! ```text
//! (I − G diag(α) G − G diag(β)) X2 = (G α) x01 + 1 x02 + G g
//! ```
//!
//! an `s × s` system with three right-hand sides instead of the `2s × 2s` one of the
//! general stepper. The step map follows from `x1 ← x01 + Σ_j b_j d_j X2_j` and
//! `x2 ← x02 + Σ_j b_j d_j (α_j X1_j + β_j X2_j + g_j)`. Same method, same grid: the
//! result equals the general stepper's to round-off, at a fraction of the cost.
//!
//! Steps much shorter than the step rule asks for (a segment of a finely sampled table
//! takes at least `min_steps_per_segment` steps however short it is) take fewer stages:
//! the local error of the `s`-stage method on a step with `hρ = z` is about
//! `c_s z^{2s+1}`, `c_s = (s!)² / ((2s)! (2s+1)!)` (the Padé error of `e^z`), so a step
//! uses the fewest stages `s ≥ 2` whose error per unit of `z`, `c_s z^{2s}`, stays below
//! a sixteenth of what the full rule allows on a full step, `c_S σ^{2S}` (`S = stages`,
//! `σ = min(step_scale, 1)`). The error per unit time, and with it the error over the period,
//! is then no larger than with `S` stages everywhere. Steps of a `sqrt` zone (integrated
//! in `u`) always take `S` stages.

use super::gauss::GaussLegendre;
use super::grid::{self, eval_checked};
use super::{Monodromy, PeriodicLinearSystem, ShootingOptions, TimeError};
use alloc::vec;
use alloc::vec::Vec;
use nalgebra::{DMatrix, DVector};

/// The one-period map `x(1) = Φ x(0) + ψ` of a system of the form above (checked at
/// every stage: anything else is refused), as [`super::monodromy`] computes it.
pub fn monodromy_second_order<S: PeriodicLinearSystem + ?Sized>(
    sys: &S,
    opts: &ShootingOptions,
) -> Result<Monodromy, TimeError> {
    if sys.dim() != 2 {
        return Err(TimeError::Dimension {
            what: "second-order system (two states)",
            expected: 2,
            got: sys.dim(),
        });
    }
    let grid = grid::build(sys, opts, &[])?;
    let full = opts.stages;
    // the rules by stage count, each built when a step first needs it (most grids use
    // one or two of them)
    let mut rules: Vec<Option<GaussLegendre>> = vec![None; full + 1];
    let limits = stage_limits(full, opts.step_scale);
    let (mut a, mut f) = (DMatrix::zeros(2, 2), DVector::zeros(2));
    let (mut alpha, mut beta, mut g, mut d) = (
        vec![0.0; full],
        vec![0.0; full],
        vec![0.0; full],
        vec![0.0; full],
    );
    let mut gm = vec![0.0; full * full];
    let mut m = vec![0.0; full * full];
    let mut piv = vec![0; full];
    let mut rhs = vec![0.0; 3 * full];
    let mut x1 = vec![0.0; 3 * full];
    let mut phi = [[1.0, 0.0], [0.0, 1.0]];
    let mut psi = [0.0, 0.0];
    for step in &grid.steps {
        let s = match step.map {
            grid::Map::Linear { .. } => {
                let z = (step.tau1() - step.tau0()).abs() * step.rate;
                limits
                    .iter()
                    .position(|&zmax| z <= zmax)
                    .map_or(full, |i| i + MIN_STAGES)
            }
            _ => full,
        };
        let gl = match &mut rules[s] {
            Some(gl) => &*gl,
            slot => slot.insert(GaussLegendre::new(s)?),
        };
        let du = step.u1 - step.u0;
        for j in 0..s {
            let u = step.u0 + gl.nodes()[j] * du;
            let tau = step.map.tau(u);
            d[j] = du * step.map.dtau(u);
            eval_checked(sys, tau, &mut a, &mut f, 2)?;
            if a[(0, 0)] != 0.0 || a[(0, 1)] != 1.0 || f[0] != 0.0 {
                return Err(TimeError::InvalidOption {
                    name: "system",
                    reason: "not a second-order equation: A = [[0, 1], [α, β]], f = [0, g] required",
                });
            }
            alpha[j] = a[(1, 0)];
            beta[j] = a[(1, 1)];
            g[j] = f[1];
        }
        for j in 0..s {
            for l in 0..s {
                gm[j * s + l] = gl.a(j, l) * d[l];
            }
        }
        // M = I − G diag(α) G − G diag(β), row-major; right-hand sides column by column
        for j in 0..s {
            for l in 0..s {
                let mut acc = 0.0;
                for k in 0..s {
                    acc += gm[j * s + k] * alpha[k] * gm[k * s + l];
                }
                m[j * s + l] = -acc - gm[j * s + l] * beta[l] + if j == l { 1.0 } else { 0.0 };
            }
            let (mut ga, mut gg) = (0.0, 0.0);
            for l in 0..s {
                ga += gm[j * s + l] * alpha[l];
                gg += gm[j * s + l] * g[l];
            }
            rhs[j] = ga;
            rhs[s + j] = 1.0;
            rhs[2 * s + j] = gg;
        }
        if !super::lu::factor(&mut m[..s * s], s, &mut piv) {
            return Err(TimeError::SingularStage { tau: step.tau0() });
        }
        super::lu::solve(&m[..s * s], s, &piv, &mut rhs[..3 * s], 3);
        // X1 = x01 1 + G X2, as coefficients of (x01, x02, 1)
        for c in 0..3 {
            for j in 0..s {
                let mut acc = if c == 0 { 1.0 } else { 0.0 };
                for l in 0..s {
                    acc += gm[j * s + l] * rhs[c * s + l];
                }
                x1[c * s + j] = acc;
            }
        }
        let mut sm = [[1.0, 0.0], [0.0, 1.0]];
        let mut gv = [0.0, 0.0];
        for j in 0..s {
            let w = gl.weights()[j] * d[j];
            let (y0, y1, y2) = (rhs[j], rhs[s + j], rhs[2 * s + j]);
            sm[0][0] += w * y0;
            sm[0][1] += w * y1;
            gv[0] += w * y2;
            sm[1][0] += w * (alpha[j] * x1[j] + beta[j] * y0);
            sm[1][1] += w * (alpha[j] * x1[s + j] + beta[j] * y1);
            gv[1] += w * (alpha[j] * x1[2 * s + j] + beta[j] * y2 + g[j]);
        }
        let p = phi;
        for r in 0..2 {
            for c in 0..2 {
                phi[r][c] = sm[r][0] * p[0][c] + sm[r][1] * p[1][c];
            }
        }
        let q = psi;
        for r in 0..2 {
            psi[r] = sm[r][0] * q[0] + sm[r][1] * q[1] + gv[r];
        }
    }
    Ok(Monodromy {
        phi: DMatrix::from_row_slice(2, 2, &[phi[0][0], phi[0][1], phi[1][0], phi[1][1]]),
        psi: DVector::from_column_slice(&psi),
        steps: grid.steps.len(),
    })
}

/// Fewest stages a shortened step takes.
const MIN_STAGES: usize = 2;

/// `c_s = (s!)² / ((2s)! (2s+1)!)` (finite in `f64` for every `s ≤ 32`).
fn pade_constant(s: usize) -> f64 {
    let factorial = |n: usize| (1..=n).fold(1.0, |p, k| p * k as f64);
    factorial(s) * factorial(s) / (factorial(2 * s) * factorial(2 * s + 1))
}

/// For `s = MIN_STAGES..full` (index `s − MIN_STAGES`), the largest `z = hρ` at which
/// `s` stages keep `c_s z^{2s} ≤ c_full σ^{2·full} / 16`.
fn stage_limits(full: usize, sigma: f64) -> Vec<f64> {
    // a step scale above 1 (steps set by `min_steps_per_segment` alone) does not loosen
    // the budget: it stays that of the default rule
    let budget = pade_constant(full) * libm::pow(sigma.min(1.0), (2 * full) as f64) / 16.0;
    (MIN_STAGES..full)
        .map(|s| libm::pow(budget / pade_constant(s), 1.0 / (2 * s) as f64))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pade_constants() {
        // e^z − R_{s,s}(z) ≈ c_s z^{2s+1}: 1/12 for the midpoint rule, 1/720 at s = 2,
        // about 2.2e-19 at s = 8 (the value the step rule is documented with)
        assert!((pade_constant(1) - 1.0 / 12.0).abs() < 1e-17);
        assert!((pade_constant(2) - 1.0 / 720.0).abs() < 1e-18);
        assert!((pade_constant(8) / 2.18e-19 - 1.0).abs() < 0.01);
    }

    #[test]
    fn stage_limits_grow_with_stages() {
        let l = stage_limits(8, 1.0);
        assert_eq!(l.len(), 6);
        assert!(l.windows(2).all(|w| w[0] < w[1] && w[1] < 1.0));
    }
}
