//! The pseudo-arclength solver: start correction, predictor–corrector steps, tangents,
//! step control, fold location and the end on a bound.

use alloc::format;
use alloc::vec::Vec;
use nalgebra::{DMatrix, DVector};

use super::factor::Factored;
use super::leading_block::LeadingBlock;
use super::{
    Branch, BranchPoint, ContinuationOptions, ContinuationProblem, Linearization, StopReason,
};
use crate::error::{Error, Result};

/// A step whose tangent turned too far is taken as a corner of the branch when halving it
/// leaves the turn above this share of the turn before: along a smooth branch the turn
/// falls in proportion to the step (to 0.5), across a corner it stays.
const CORNER: f64 = 0.75;

/// Illinois iterations of the fold search; each halves the bracket at worst.
const FOLD_ITERATIONS: usize = 60;
/// A fold is located when `|dλ/ds|` is below this (the tangent has unit length), or the
/// bracket is below this fraction of the step.
const FOLD_TOLERANCE: f64 = 1e-10;

fn stack(u: &DVector<f64>, lambda: f64) -> DVector<f64> {
    let n = u.len();
    DVector::from_fn(n + 1, |i, _| if i < n { u[i] } else { lambda })
}

fn split(x: &DVector<f64>) -> (DVector<f64>, f64) {
    let n = x.len() - 1;
    (x.rows(0, n).into_owned(), x[n])
}

fn inf_norm(v: &DVector<f64>) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// `[R_u R_λ; borderᵀ]`.
fn bordered(lin: &Linearization, border: &DVector<f64>) -> DMatrix<f64> {
    let n = lin.residual.len();
    let mut a = DMatrix::zeros(n + 1, n + 1);
    a.view_mut((0, 0), (n, n)).copy_from(&lin.du);
    a.view_mut((0, n), (n, 1)).copy_from(&lin.dlambda);
    for j in 0..=n {
        a[(n, j)] = border[j];
    }
    a
}

/// LU solve; `None` for a singular matrix or a non-finite result.
fn lu_solve(a: DMatrix<f64>, b: &DVector<f64>) -> Option<DVector<f64>> {
    Factored::new(a).solve(b)
}

fn check_linearization(lin: &Linearization, n: usize) -> bool {
    lin.residual.len() == n
        && lin.du.nrows() == n
        && lin.du.ncols() == n
        && lin.dlambda.len() == n
        && lin.residual.iter().all(|v| v.is_finite())
}

/// Newton's method on `R(u, λ) = 0` at fixed `λ`, from `u0`. Returns the solution and
/// the iterations taken; an [`Error::Convergence`] when it does not converge within
/// `2 · max_iterations` (the start may be further from the branch than a predictor).
pub fn correct_fixed<P: ContinuationProblem + ?Sized>(
    problem: &mut P,
    u0: &DVector<f64>,
    lambda: f64,
    opts: &ContinuationOptions,
) -> Result<(DVector<f64>, usize)> {
    let n = problem.dim();
    let mut u = u0.clone();
    let mut last = f64::INFINITY;
    for it in 1..=2 * opts.max_iterations {
        let lin = problem.linearize(&u, lambda)?;
        if !check_linearization(&lin, n) {
            return Err(Error::invalid(
                "continuation problem",
                "the linearization has the wrong size or non-finite entries",
            ));
        }
        let du = lu_solve(lin.du, &(-lin.residual)).ok_or_else(|| {
            Error::convergence(
                "continuation start",
                format!("singular Jacobian at λ = {lambda} (a fold or a bifurcation point)"),
            )
        })?;
        u += &du;
        last = inf_norm(&du);
        if last <= opts.tolerance * (1.0 + inf_norm(&u)) {
            return Ok((u, it));
        }
    }
    Err(Error::convergence(
        "continuation start",
        format!(
            "Newton at λ = {lambda} did not converge in {} iterations (last step {last:.3e})",
            2 * opts.max_iterations
        ),
    ))
}

/// A corrected point with the linearization of its last Newton iterate (within the
/// Newton tolerance of the point, so good for the tangent).
struct Corrected {
    x: DVector<f64>,
    lin: Linearization,
    iterations: usize,
    /// `[R_u R_λ; borderᵀ]⁻¹ e_{n+1}` from the last iterate's factorisation: the
    /// (unnormalised) tangent for the same border, at no extra factorisation.
    tangent: Option<DVector<f64>>,
}

/// How [`correct_on_plane`] solves its bordered Newton systems.
#[derive(Clone, Copy, Debug)]
enum Systems {
    /// By the LU ([`Factored`]).
    Dense,
    /// By GMRES preconditioned by the leading block of this many unknowns and `λ`
    /// ([`LeadingBlock`]), by the LU where that fails.
    Leading(usize),
}

/// Newton on `R(x) = 0`, `border · (x − x_p) = 0` from `x_p`. `None` when it fails,
/// when an iterate cannot be evaluated, or when it drifts further than `reach` from `x_p`
/// (it would be converging to another part of the branch).
fn correct_on_plane<P: ContinuationProblem + ?Sized>(
    problem: &mut P,
    x_p: &DVector<f64>,
    border: &DVector<f64>,
    reach: f64,
    opts: &ContinuationOptions,
    systems: Systems,
) -> Option<Corrected> {
    let n = problem.dim();
    let mut x = x_p.clone();
    let mut systems = systems;
    for it in 1..=opts.max_iterations {
        let (u, lambda) = split(&x);
        let lin = problem.linearize(&u, lambda).ok()?;
        if !check_linearization(&lin, n) {
            return None;
        }
        let mut f = DVector::zeros(n + 1);
        f.rows_mut(0, n).copy_from(&lin.residual);
        f[n] = border.dot(&(&x - x_p));
        let a = bordered(&lin, border);
        let iterative = match systems {
            Systems::Leading(l) => LeadingBlock::new(&a, l).and_then(|p| p.solve(&a, &(-&f))),
            Systems::Dense => None,
        };
        // the LU is kept for the tangent where it was needed anyway
        let (dx, lu) = match iterative {
            Some(dx) => (dx, None),
            None => {
                // the next iterates' systems are as hard: the LU for the rest of them
                // instead of another failing GMRES each
                systems = Systems::Dense;
                let lu = Factored::new(a);
                (lu.solve(&(-f))?, Some(lu))
            }
        };
        x += &dx;
        if (&x - x_p).norm() > reach {
            return None;
        }
        if inf_norm(&dx) <= opts.tolerance * (1.0 + inf_norm(&x)) {
            let mut e = DVector::zeros(n + 1);
            e[n] = 1.0;
            let tangent = lu.and_then(|lu| lu.solve(&e));
            return Some(Corrected {
                x,
                lin,
                iterations: it,
                tangent,
            });
        }
    }
    None
}

/// Newton on `R(u, λ) = 0` with the constraint `border · ((u, λ) − x_p) = 0` from
/// `x_p = (u_p, λ_p)`: the point of the branch on a hyperplane (for example the point of
/// a nearby branch normal to a known tangent). Returns `(u, λ)` and the iterations, or an
/// [`Error::Convergence`].
pub fn correct_on_hyperplane<P: ContinuationProblem + ?Sized>(
    problem: &mut P,
    u_p: &DVector<f64>,
    lambda_p: f64,
    border: &DVector<f64>,
    opts: &ContinuationOptions,
) -> Result<(DVector<f64>, f64, usize)> {
    hyperplane(problem, u_p, lambda_p, border, opts, Systems::Dense)
}

/// [`correct_on_hyperplane`] for a point of a lower truncation carried to a higher one:
/// the first `leading` unknowns of `u` are those of the lower truncation and the rest
/// come in pairs (for harmonic balance, the cosine and sine of each added harmonic).
/// Each Newton system is solved by GMRES preconditioned by its leading block (those
/// unknowns and `λ`, factored) and the `2 × 2` block of each pair, to a relative
/// residual of 1e-12, and by the LU where that does not converge in 30 iterations (and
/// then for the rest of this correction); the answer is that of [`correct_on_hyperplane`]
/// to within that residual, which it is outright when `leading` leaves no unknowns
/// beyond the block. Cheaper where the added unknowns couple weakly (harmonics above the
/// natural frequency): 5–6 iterations on average and about a quarter of the LU's time at
/// 130 unknowns, measured.
pub fn correct_on_hyperplane_from_lower<P: ContinuationProblem + ?Sized>(
    problem: &mut P,
    u_p: &DVector<f64>,
    lambda_p: f64,
    border: &DVector<f64>,
    leading: usize,
    opts: &ContinuationOptions,
) -> Result<(DVector<f64>, f64, usize)> {
    hyperplane(
        problem,
        u_p,
        lambda_p,
        border,
        opts,
        Systems::Leading(leading),
    )
}

fn hyperplane<P: ContinuationProblem + ?Sized>(
    problem: &mut P,
    u_p: &DVector<f64>,
    lambda_p: f64,
    border: &DVector<f64>,
    opts: &ContinuationOptions,
    systems: Systems,
) -> Result<(DVector<f64>, f64, usize)> {
    let x_p = stack(u_p, lambda_p);
    if border.len() != x_p.len() {
        return Err(Error::invalid(
            "continuation",
            format!(
                "the border has {} entries, (u, λ) {}",
                border.len(),
                x_p.len()
            ),
        ));
    }
    let c =
        correct_on_plane(problem, &x_p, border, f64::INFINITY, opts, systems).ok_or_else(|| {
            Error::convergence(
                "continuation corrector",
                format!("Newton on the hyperplane through λ = {lambda_p} did not converge"),
            )
        })?;
    let (u, lambda) = split(&c.x);
    Ok((u, lambda, c.iterations))
}

/// The unit tangent at a point, oriented like `previous`.
fn tangent(lin: &Linearization, previous: &DVector<f64>) -> Option<DVector<f64>> {
    let n = lin.residual.len();
    let mut rhs = DVector::zeros(n + 1);
    rhs[n] = 1.0;
    orient(&lu_solve(bordered(lin, previous), &rhs)?, previous)
}

/// `t/|t|` with the orientation of `previous`.
fn orient(t: &DVector<f64>, previous: &DVector<f64>) -> Option<DVector<f64>> {
    let norm = t.norm();
    if !(norm.is_finite() && norm > 0.0) {
        return None;
    }
    let t = t / norm;
    Some(if t.dot(previous) < 0.0 { -t } else { t })
}

/// The tangent at the start: `[R_u R_λ] t = 0` with `t_λ` of sign `direction`; from the
/// bordering `e_λ` where `R_u` is regular, else from the null space of `[R_u R_λ; 0]`.
fn start_tangent(lin: &Linearization, direction: f64) -> Option<DVector<f64>> {
    let n = lin.residual.len();
    let mut e = DVector::zeros(n + 1);
    e[n] = direction;
    if let Some(t) = tangent(lin, &e) {
        return Some(t);
    }
    let mut a = DMatrix::zeros(n + 1, n + 1);
    a.view_mut((0, 0), (n, n)).copy_from(&lin.du);
    a.view_mut((0, n), (n, 1)).copy_from(&lin.dlambda);
    let svd = a.svd(false, true);
    let vt = svd.v_t?;
    let (k, _) = svd
        .singular_values
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))?;
    let t: DVector<f64> = vt.row(k).transpose();
    let t = if t[n] * direction < 0.0 { -t } else { t };
    Some(t)
}

fn point(c: Corrected, t: DVector<f64>, arclength: f64, fold: bool) -> BranchPoint {
    let (u, lambda) = split(&c.x);
    BranchPoint {
        u,
        lambda,
        tangent: t,
        arclength,
        iterations: c.iterations,
        fold,
    }
}

/// Locates the fold between `a` (tangent `t_a`) and a point at arclength coordinate
/// `sigma_b = t_a·(x_b − x_a)` whose tangent has `dλ/ds = g_b` of the opposite sign to
/// `t_a`'s: Illinois iteration on `g(σ) = dλ/ds` at the point of the hyperplane
/// `t_a·(x − x_a) = σ`.
fn locate_fold<P: ContinuationProblem + ?Sized>(
    problem: &mut P,
    a: &BranchPoint,
    sigma_b: f64,
    g_b: f64,
    opts: &ContinuationOptions,
) -> Option<(Corrected, DVector<f64>)> {
    let x_a = stack(&a.u, a.lambda);
    let t_a = &a.tangent;
    let (mut lo, mut g_lo) = (0.0, a.dlambda_ds());
    let (mut hi, mut g_hi) = (sigma_b, g_b);
    let mut side = 0i8;
    let mut best: Option<(Corrected, DVector<f64>)> = None;
    for _ in 0..FOLD_ITERATIONS {
        let mut s = hi - g_hi * (hi - lo) / (g_hi - g_lo);
        if !(s > lo && s < hi) {
            s = 0.5 * (lo + hi);
        }
        let x_p = &x_a + t_a * s;
        let c = correct_on_plane(problem, &x_p, t_a, sigma_b, opts, Systems::Dense)?;
        let t = tangent(&c.lin, t_a)?;
        let g = t[t.len() - 1];
        best = Some((c, t));
        if g.abs() <= FOLD_TOLERANCE || hi - lo <= FOLD_TOLERANCE * sigma_b {
            break;
        }
        if (g > 0.0) == (g_lo > 0.0) {
            lo = s;
            g_lo = g;
            if side == -1 {
                g_hi *= 0.5;
            }
            side = -1;
        } else {
            hi = s;
            g_hi = g;
            if side == 1 {
                g_lo *= 0.5;
            }
            side = 1;
        }
    }
    best
}

/// Follows the branch of `R(u, λ) = 0` through `(u0, λ0)` in the direction
/// `opts.direction` of `λ` (see the module documentation for the method).
///
/// The start is first corrected at fixed `λ0` (an error if that fails). The branch ends
/// when `λ` leaves `[lambda_min, lambda_max]` (the last point corrected onto the bound),
/// after `max_points` points, when the corrector fails at the smallest step, or when
/// `progress` (called with every accepted point, the start included) returns `false`.
/// Folds are located and inserted as points with `fold = true`.
pub fn continue_branch<P: ContinuationProblem + ?Sized>(
    problem: &mut P,
    u0: &DVector<f64>,
    lambda0: f64,
    opts: &ContinuationOptions,
    progress: &mut dyn FnMut(&BranchPoint) -> bool,
) -> Result<Branch> {
    opts.validate()?;
    let n = problem.dim();
    if u0.len() != n {
        return Err(Error::invalid(
            "continuation start",
            format!("u0 has {} entries, the problem {n}", u0.len()),
        ));
    }
    if !(lambda0 >= opts.lambda_min && lambda0 <= opts.lambda_max) {
        return Err(Error::invalid(
            "continuation start",
            format!(
                "λ0 = {lambda0} is outside [{}, {}]",
                opts.lambda_min, opts.lambda_max
            ),
        ));
    }
    let (u, iterations) = correct_fixed(problem, u0, lambda0, opts)?;
    let lin = problem.linearize(&u, lambda0)?;
    let t = start_tangent(&lin, opts.direction).ok_or_else(|| {
        Error::convergence(
            "continuation start",
            format!("no tangent at λ = {lambda0} (the Jacobian has rank below n)"),
        )
    })?;
    let start = BranchPoint {
        u,
        lambda: lambda0,
        tangent: t,
        arclength: 0.0,
        iterations,
        fold: false,
    };
    let mut points: Vec<BranchPoint> = Vec::new();
    let keep_going = progress(&start);
    points.push(start);
    if !keep_going {
        return Ok(Branch {
            points,
            stop: StopReason::Cancelled,
        });
    }
    let mut ds = opts.step;
    // the tangent's turn of the last step that converged but turned too far, at this
    // point: a turn that does not shrink with the step is a corner of a piecewise-smooth
    // branch (where a contact interval appears or vanishes the Jacobian jumps), not
    // curvature the step should resolve
    let mut turned: Option<f64> = None;
    let stop = loop {
        if points.len() >= opts.max_points {
            break StopReason::MaxPoints;
        }
        let last = points
            .last()
            .cloned()
            .ok_or_else(|| Error::invalid("continuation", "the branch lost its points"))?;
        let x_k = stack(&last.u, last.lambda);
        let t_k = &last.tangent;
        let x_p = &x_k + t_k * ds;
        let corrected =
            correct_on_plane(problem, &x_p, t_k, ds, opts, Systems::Dense).and_then(|c| {
                let t = match &c.tangent {
                    Some(t) => orient(t, t_k),
                    None => tangent(&c.lin, t_k),
                };
                t.map(|t| (c, t))
            });
        let turn = corrected
            .as_ref()
            .map(|(_, t)| libm::acos(t.dot(t_k).clamp(-1.0, 1.0)));
        let corner = matches!((turn, turned), (Some(a), Some(b)) if a > CORNER * b);
        let accepted = corrected
            .filter(|_| ds <= opts.min_step || corner || turn.is_some_and(|a| a <= opts.max_turn));
        let Some((c, t)) = accepted else {
            turned = turn.filter(|&a| a > opts.max_turn);
            ds *= 0.5;
            if ds < opts.min_step {
                break StopReason::StepTooSmall {
                    lambda: last.lambda,
                };
            }
            continue;
        };
        turned = None;
        let iterations = c.iterations;
        let chord = (&c.x - &x_k).norm();
        let lambda_new = c.x[n];
        let mut new = point(c, t, last.arclength + chord, false);
        if opts.locate_folds && new.dlambda_ds() * last.dlambda_ds() < 0.0 {
            let sigma_b = t_k.dot(&(stack(&new.u, new.lambda) - &x_k));
            if let Some((fc, ft)) = locate_fold(problem, &last, sigma_b, new.dlambda_ds(), opts) {
                let fchord = (&fc.x - &x_k).norm();
                let fold = point(fc, ft, last.arclength + fchord, true);
                new.arclength = fold.arclength
                    + (stack(&new.u, new.lambda) - stack(&fold.u, fold.lambda)).norm();
                if fold.lambda >= opts.lambda_min && fold.lambda <= opts.lambda_max {
                    let go = progress(&fold);
                    points.push(fold);
                    if !go {
                        break StopReason::Cancelled;
                    }
                }
            }
        }
        if !(lambda_new >= opts.lambda_min && lambda_new <= opts.lambda_max) {
            let bound = if lambda_new < opts.lambda_min {
                opts.lambda_min
            } else {
                opts.lambda_max
            };
            let inside = points.last().cloned().unwrap_or(last);
            let x_in = stack(&inside.u, inside.lambda);
            let x_out = stack(&new.u, new.lambda);
            let f = (bound - inside.lambda) / (new.lambda - inside.lambda);
            let x_b = &x_in + (&x_out - &x_in) * f;
            let mut e = DVector::zeros(n + 1);
            e[n] = 1.0;
            if let Some(cb) = correct_on_plane(problem, &x_b, &e, ds, opts, Systems::Dense)
                && let Some(tb) = tangent(&cb.lin, &inside.tangent)
            {
                let chord = (&cb.x - &x_in).norm();
                let end = point(cb, tb, inside.arclength + chord, false);
                progress(&end);
                points.push(end);
            }
            break StopReason::Bound { lambda: bound };
        }
        let go = progress(&new);
        points.push(new);
        if !go {
            break StopReason::Cancelled;
        }
        if iterations <= opts.easy_iterations {
            ds = (ds * opts.growth).min(opts.max_step);
        }
    };
    Ok(Branch { points, stop })
}
