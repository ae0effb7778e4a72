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

use super::gauss::GaussLegendre;
use super::grid::{self, eval_checked};
use super::{Monodromy, PeriodicLinearSystem, ShootingOptions, TimeError};
use alloc::vec;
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
    let gl = GaussLegendre::new(opts.stages)?;
    let s = gl.stages();
    let (mut a, mut f) = (DMatrix::zeros(2, 2), DVector::zeros(2));
    let (mut alpha, mut beta, mut g, mut d) =
        (vec![0.0; s], vec![0.0; s], vec![0.0; s], vec![0.0; s]);
    let mut gm = vec![0.0; s * s];
    let mut m = vec![0.0; s * s];
    let mut piv = vec![0; s];
    let mut rhs = vec![0.0; 3 * s];
    let mut x1 = vec![0.0; 3 * s];
    let mut phi = [[1.0, 0.0], [0.0, 1.0]];
    let mut psi = [0.0, 0.0];
    for step in &grid.steps {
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
        if !super::lu::factor(&mut m, s, &mut piv) {
            return Err(TimeError::SingularStage { tau: step.tau0() });
        }
        super::lu::solve(&m, s, &piv, &mut rhs, 3);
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
