//! The minimum of a scalar of the periodic orbit, `d(τ) = wᵀx(τ) − e(τ)`, and the share
//! of the period where `d ≤ 0`, taken on the shooting reference's own collocation
//! polynomials ([`super::periodic_steady_state_watched`]).
//!
//! On every step of the second pass the orbit is the step's collocation polynomial (of
//! degree `s`, as accurate as the stage values). `d` is taken at the step's start, its
//! stages (where the polynomial's values are the stage values the Fourier sums use
//! anyway) and its end; a sign change between two of them is a root of the polynomial
//! ([`poly_root`]). The step with the lowest value (and its neighbour, where that value
//! is a step's end) is searched for the minimiser of the polynomial, the root of its
//! slope, and the value there is computed by a full-order partial step from the step's
//! start. So the minimum is that of the orbit to the integrator's accuracy, not that of a
//! truncated Fourier series of it: from the 8 harmonics of a response whose harmonics
//! decay as `q⁻³`, a generated pair's minimum at 300 rpm came out 2.99e-6 m against the
//! orbit's 1.30e-6 m (38 % of its mean deflection).

use alloc::vec;
use alloc::vec::Vec;

use super::GaussLegendre;
use super::TimeError;
use super::gauss::MAX_STAGES;
use super::grid::{Grid, Step};
use super::integrate::{Stepper, apply};
use super::switched::Extremum;
use super::switched::events::{StepPoly, poly_root};
use super::system::PeriodicLinearSystem;

/// The scalar watched over the orbit: `d(τ) = v(τ) − e(τ)`, `v` one of the outputs.
pub struct Watch<'a> {
    /// Index of `v` in the outputs of the solve.
    pub output: usize,
    /// `(e(τ), e′(τ))`: smooth between the system's breakpoints and, like the orbit,
    /// resolved by the integrator's steps (a piecewise-linear `e` with its nodes among the
    /// breakpoints is; content much faster than the steps is not seen between the values
    /// taken per step).
    pub offset: &'a dyn Fn(f64) -> (f64, f64),
}

/// What the watch found over one period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Watched {
    /// `min_τ d(τ)` and where (`τ ∈ [0, 1)`).
    pub min: Extremum,
    /// Share of the period with `d(τ) ≤ 0`.
    pub nonpositive_fraction: f64,
}

/// The second pass, step by step: each step's start state and the watched output's
/// stage values.
pub(super) struct Recorder {
    weights: Vec<f64>,
    s: usize,
    starts: Vec<f64>,
    stage_values: Vec<f64>,
}

/// A step's `d` and `dd/dθ` at one value point (`θ` the step fraction).
#[derive(Clone, Copy)]
struct Point {
    theta: f64,
    d: f64,
    slope: f64,
}

/// Where an interior extremum of `d` may lie: a sub-interval of a step between two value
/// points whose slopes have opposite signs, with the bound of how far past its ends' values
/// it can reach (as `Deflection`'s scan: twice the width times the larger end slope).
#[derive(Clone, Copy)]
struct Candidate {
    step: usize,
    a: f64,
    b: f64,
    bound: f64,
}

impl Recorder {
    /// For the output `v = wᵀx` (`w = weights`) and `s` stages.
    pub(super) fn new(weights: &[f64], s: usize, steps: usize) -> Self {
        Recorder {
            weights: weights.to_vec(),
            s,
            starts: Vec::with_capacity(steps * weights.len()),
            stage_values: Vec::with_capacity(steps * s),
        }
    }

    /// Records a step from `x` with the output's stage values `v(X_j)`.
    pub(super) fn push(&mut self, x: &[f64], stage_values: &[f64]) {
        self.starts.extend_from_slice(x);
        self.stage_values.extend_from_slice(stage_values);
    }

    fn start(&self, k: usize) -> &[f64] {
        let n = self.weights.len();
        &self.starts[k * n..(k + 1) * n]
    }

    fn wx(&self, k: usize) -> f64 {
        self.weights
            .iter()
            .zip(self.start(k))
            .map(|(a, b)| a * b)
            .sum()
    }

    /// The step's collocation polynomial of `v`: its stage values are `v(X_j) = wᵀx_0 +
    /// Σ_l a_jl wᵀK̃_l`, so the weighted increments are `A⁻¹ (v(X_j) − wᵀx_0)` (`ainv`
    /// row-major, `A` the Gauss–Legendre matrix).
    fn poly(&self, k: usize, step: &Step, ainv: &[f64]) -> StepPoly {
        let s = self.s;
        let wx = self.wx(k);
        let v = &self.stage_values[k * s..(k + 1) * s];
        let mut wk = [0.0; MAX_STAGES];
        for (l, w) in wk.iter_mut().enumerate().take(s) {
            *w = (0..s).map(|j| ainv[l * s + j] * (v[j] - wx)).sum();
        }
        StepPoly {
            wx,
            wk,
            s,
            map: step.map,
            u0: step.u0,
            du: step.u1 - step.u0,
        }
    }

    /// The minimum of `d` and the share of the period with `d ≤ 0` over the recorded
    /// steps of `grid`.
    ///
    /// On each step `d` and its slope are taken at the start, the stages and the end of
    /// the collocation polynomial (the slope at stage `j` is `wᵀK̃_j`, the value the
    /// stage value). Between two such points a sign change of `d` is a root; a sign change
    /// of the slope is an interior extremum, refined (the root of the slope) where it
    /// could reach below the lowest value found or across zero. The lowest minimum's
    /// value is then taken by a full-order partial step.
    pub(super) fn finish<S: PeriodicLinearSystem + ?Sized>(
        &self,
        sys: &S,
        gl: &GaussLegendre,
        grid: &Grid,
        watch: &Watch<'_>,
    ) -> Result<Watched, TimeError> {
        let s = self.s;
        let ainv = gauss_inverse(gl)?;
        // Lagrange weights of the slope at the ends, dense weights of the value at θ = 1
        let (mut l0, mut l1) = ([0.0; MAX_STAGES], [0.0; MAX_STAGES]);
        gl.lagrange(0.0, &mut l0[..s]);
        gl.lagrange(1.0, &mut l1[..s]);
        let b = gl.weights();
        let mut theta = [0.0; MAX_STAGES + 2];
        theta[1..=s].copy_from_slice(gl.nodes());
        theta[s + 1] = 1.0;
        let theta = &theta[..s + 2];
        // the offset's slope just inside the ends: at a breakpoint `e′` may jump
        const INSIDE: f64 = 1e-9;

        let steps = grid.steps.len();
        let mut polys = Vec::with_capacity(steps);
        let mut candidates: Vec<Candidate> = Vec::new();
        // (step, a, b, whether the window is of d ≤ 0 inside a sub-interval above zero)
        let mut windows: Vec<(usize, f64, f64, bool)> = Vec::new();
        // the lowest step start (a full-order value: its step and value) and the lowest
        // value point
        let mut low_start = (0usize, f64::INFINITY);
        let mut best = (0usize, 0.0f64, f64::INFINITY);
        let mut below = 0.0;
        let mut pts = [Point {
            theta: 0.0,
            d: 0.0,
            slope: 0.0,
        }; MAX_STAGES + 2];
        for (k, step) in grid.steps.iter().enumerate() {
            let poly = self.poly(k, step, &ainv);
            let du = step.u1 - step.u0;
            let dtau = |t: f64| step.map.dtau(step.u0 + t * du) * du;
            for (i, &t) in theta.iter().enumerate() {
                let (v, dv) = match i {
                    0 => (poly.wx, (0..s).map(|l| poly.wk[l] * l0[l]).sum::<f64>()),
                    i if i <= s => (self.stage_values[k * s + i - 1], poly.wk[i - 1]),
                    _ => (
                        poly.wx + (0..s).map(|l| poly.wk[l] * b[l]).sum::<f64>(),
                        (0..s).map(|l| poly.wk[l] * l1[l]).sum::<f64>(),
                    ),
                };
                // one evaluation just inside the ends, where `e′` may jump at a breakpoint
                // (the value moves by `e′` times 1e-9 of the step: nothing)
                let (e, de) = (watch.offset)(poly.tau(t.clamp(INSIDE, 1.0 - INSIDE)));
                let (d, slope) = (v - e, dv - de * dtau(t));
                if !(d.is_finite() && slope.is_finite()) {
                    return Err(TimeError::NonFinite { tau: poly.tau(t) });
                }
                pts[i] = Point { theta: t, d, slope };
                if d < best.2 {
                    best = (k, t, d);
                }
            }
            if pts[0].d < low_start.1 {
                low_start = (k, pts[0].d);
            }
            for w in pts[..s + 2].windows(2) {
                let (p, q) = (w[0], w[1]);
                let (ta, tb) = (poly.tau(p.theta), poly.tau(q.theta));
                let dip = 2.0 * (q.theta - p.theta) * p.slope.abs().max(q.slope.abs());
                let turning_down = p.slope > 0.0 && q.slope < 0.0;
                let turning_up = p.slope < 0.0 && q.slope > 0.0;
                if turning_up {
                    candidates.push(Candidate {
                        step: k,
                        a: p.theta,
                        b: q.theta,
                        bound: p.d.min(q.d) - dip,
                    });
                }
                match (p.d <= 0.0, q.d <= 0.0) {
                    (true, true) => {
                        below += tb - ta;
                        // a bump above zero inside: its two roots bound a positive window
                        if turning_down && p.d.max(q.d) + dip > 0.0 {
                            windows.push((k, p.theta, q.theta, false));
                        }
                    }
                    (false, false) => {
                        // a dip to zero or below inside
                        if turning_up && p.d.min(q.d) - dip <= 0.0 {
                            windows.push((k, p.theta, q.theta, true));
                        }
                    }
                    _ => below += below_between(&poly, gl, watch, p.theta, q.theta),
                }
            }
            polys.push(poly);
        }
        // the windows inside sub-intervals whose ends are on one side of zero
        for (k, a, b, of_below) in windows {
            let poly = &polys[k];
            let value = |t: f64| poly.value(gl, watch.offset, t);
            let slope = |t: f64| poly.slope(gl, watch.offset, t);
            // the extremum: the root of the slope
            let m = poly_root(&slope, a, b, 0.0);
            if (value(m) <= 0.0) == of_below {
                let (ra, rb) = (poly_root(&value, a, m, 0.0), poly_root(&value, m, b, 0.0));
                let width = poly.tau(rb) - poly.tau(ra);
                below += if of_below { width } else { -width };
            }
        }
        // every interior minimum that could lie below the lowest value found, lowest
        // bound first
        candidates.sort_by(|x, y| x.bound.total_cmp(&y.bound));
        for c in candidates {
            if c.bound >= best.2 {
                break;
            }
            let poly = &polys[c.step];
            let value = |t: f64| poly.value(gl, watch.offset, t);
            let slope = |t: f64| poly.slope(gl, watch.offset, t);
            let m = poly_root(&slope, c.a, c.b, 0.0);
            let vm = value(m);
            if vm < best.2 {
                best = (c.step, m, vm);
            }
        }
        // the value there by a full-order step from the step's start
        let (k, t, _) = best;
        let step = &grid.steps[k];
        let part = Step {
            u1: step.u0 + t * (step.u1 - step.u0),
            ..*step
        };
        let n = self.weights.len();
        let mut x = self.start(k).to_vec();
        if part.u1 > part.u0 {
            let mut st = Stepper::with_method(sys, gl.clone());
            st.solve(&part)?;
            let (mut smat, mut g, mut tmp) = (vec![0.0; n * n], vec![0.0; n], vec![0.0; n]);
            st.propagator(&mut smat, &mut g);
            apply(&smat, &g, &mut x, &mut tmp);
        }
        let tau = part.tau1();
        let wx: f64 = self.weights.iter().zip(&x).map(|(a, b)| a * b).sum();
        let mut min = Extremum {
            tau: if tau >= 1.0 { tau - 1.0 } else { tau },
            value: wx - (watch.offset)(tau).0,
        };
        if !min.value.is_finite() {
            return Err(TimeError::NonFinite { tau });
        }
        // never above a step's start, a value of the same (full) order
        if low_start.1 < min.value {
            min = Extremum {
                tau: grid.steps[low_start.0].tau0(),
                value: low_start.1,
            };
        }
        Ok(Watched {
            min,
            nonpositive_fraction: below.clamp(0.0, 1.0),
        })
    }
}

/// `A⁻¹` of the Gauss–Legendre matrix, row-major (`A` is invertible for every `s`).
fn gauss_inverse(gl: &GaussLegendre) -> Result<Vec<f64>, TimeError> {
    let s = gl.stages();
    let a = nalgebra::DMatrix::from_fn(s, s, |j, l| gl.a(j, l));
    let inv = a
        .try_inverse()
        .ok_or(TimeError::SingularStage { tau: 0.0 })?;
    Ok((0..s * s).map(|q| inv[(q / s, q % s)]).collect())
}

/// The `τ`-length of `[a, b]` with `d ≤ 0`, where the value points' signs differ: from the
/// root of the polynomial. Its own values at the ends agree with the points to
/// round-off; where their signs do not differ (a root within round-off of an end), the
/// whole sub-interval or none of it, as the polynomial says.
fn below_between(poly: &StepPoly, gl: &GaussLegendre, watch: &Watch<'_>, a: f64, b: f64) -> f64 {
    let value = |t: f64| poly.value(gl, watch.offset, t);
    let (fa, fb) = (value(a), value(b));
    match (fa <= 0.0, fb <= 0.0) {
        (true, false) => poly.tau(poly_root(&value, a, b, 0.0)) - poly.tau(a),
        (false, true) => poly.tau(b) - poly.tau(poly_root(&value, a, b, 0.0)),
        (true, true) => poly.tau(b) - poly.tau(a),
        (false, false) => 0.0,
    }
}
