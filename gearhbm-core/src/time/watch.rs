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
    /// `(e(τ), e′(τ))`, smooth between the system's breakpoints.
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
    /// Σ_l a_jl wᵀK̃_l`, so the weighted increments are `A⁻¹ (v(X_j) − wᵀx_0)` (`A` the
    /// Gauss–Legendre matrix, factored once in `lu`).
    fn poly(
        &self,
        k: usize,
        step: &Step,
        lu: &nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
    ) -> StepPoly {
        let s = self.s;
        let wx = self.wx(k);
        let rhs = nalgebra::DVector::from_iterator(
            s,
            self.stage_values[k * s..(k + 1) * s].iter().map(|v| v - wx),
        );
        let mut wk = [0.0; MAX_STAGES];
        if let Some(sol) = lu.solve(&rhs) {
            wk[..s].copy_from_slice(sol.as_slice());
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
    pub(super) fn finish<S: PeriodicLinearSystem + ?Sized>(
        &self,
        sys: &S,
        gl: &GaussLegendre,
        grid: &Grid,
        watch: &Watch<'_>,
    ) -> Result<Watched, TimeError> {
        let s = self.s;
        let lu = nalgebra::DMatrix::from_fn(s, s, |j, l| gl.a(j, l)).lu();
        let steps = grid.steps.len();
        // the step fractions of the values: start, stages, end
        let mut theta = [0.0; MAX_STAGES + 2];
        theta[1..=s].copy_from_slice(gl.nodes());
        theta[s + 1] = 1.0;
        let theta = &theta[..s + 2];
        let (mut low, mut low_at) = (f64::INFINITY, (0, 0));
        let mut below = 0.0;
        let mut d = [0.0; MAX_STAGES + 2];
        for (k, step) in grid.steps.iter().enumerate() {
            let du = step.u1 - step.u0;
            let tau = |t: f64| step.map.tau(step.u0 + t * du);
            let end = self.wx((k + 1) % steps);
            for (i, &t) in theta.iter().enumerate() {
                let v = match i {
                    0 => self.wx(k),
                    i if i <= s => self.stage_values[k * s + i - 1],
                    _ => end,
                };
                d[i] = v - (watch.offset)(tau(t)).0;
                if d[i] < low {
                    (low, low_at) = (d[i], (k, i));
                }
            }
            let mut poly = None;
            for i in 0..=s {
                let (ta, tb) = (tau(theta[i]), tau(theta[i + 1]));
                match (d[i] <= 0.0, d[i + 1] <= 0.0) {
                    (true, true) => below += tb - ta,
                    (false, false) => {}
                    (a_below, _) => {
                        let p: &StepPoly = poly.get_or_insert_with(|| self.poly(k, step, &lu));
                        let value = |t: f64| p.value(gl, watch.offset, t);
                        let r = p.tau(poly_root(&value, theta[i], theta[i + 1], 0.0));
                        below += if a_below { r - ta } else { tb - r };
                    }
                }
            }
        }
        // the minimiser near the lowest value, on its step, and where that value is the
        // step's start or end, on the neighbour's across it too
        let (k0, i0) = low_at;
        let mut candidates = vec![(k0, i0)];
        if i0 == 0 {
            candidates.push(((k0 + steps - 1) % steps, s + 1));
        } else if i0 == s + 1 {
            candidates.push(((k0 + 1) % steps, 0));
        }
        let mut best: Option<(usize, f64, f64, usize)> = None;
        for (k, i) in candidates {
            let step = &grid.steps[k];
            let poly = self.poly(k, step, &lu);
            let value = |t: f64| poly.value(gl, watch.offset, t);
            let slope = |t: f64| poly.slope(gl, watch.offset, t);
            let (a, b) = (theta[i.saturating_sub(1)], theta[(i + 1).min(s + 1)]);
            // poly_min's minimiser, with the slope's root by the Illinois method instead
            // of bisection (a few evaluations instead of sixty)
            let (sa, sb) = (slope(a), slope(b));
            let t = if sa < 0.0 && sb > 0.0 {
                poly_root(&slope, a, b, 0.0)
            } else if value(a) <= value(b) {
                a
            } else {
                b
            };
            let v = value(t);
            if best.is_none_or(|(_, _, bv, _)| v < bv) {
                // the sub-interval of the values that holds the minimiser
                let sub = theta.windows(2).position(|w| t <= w[1]).unwrap_or(s);
                best = Some((k, t, v, sub));
            }
        }
        let Some((k, t, v_poly, sub)) = best else {
            return Err(TimeError::NonFinite { tau: 0.0 });
        };
        // the value by a full-order step from the step's start to the minimiser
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
        let value = wx - (watch.offset)(tau).0;
        // a dip below zero between two values that are both above it: the two roots
        // around the minimiser on the polynomial
        if v_poly < 0.0 {
            let poly = self.poly(k, step, &lu);
            let f = |t: f64| poly.value(gl, watch.offset, t);
            let (a, b) = (theta[sub], theta[sub + 1]);
            if f(a) > 0.0 && f(b) > 0.0 {
                let (ra, rb) = (poly_root(&f, a, t, 0.0), poly_root(&f, t, b, 0.0));
                below += poly.tau(rb) - poly.tau(ra);
            }
        }
        Ok(Watched {
            min: Extremum {
                tau: if tau >= 1.0 { tau - 1.0 } else { tau },
                value,
            },
            nonpositive_fraction: below.clamp(0.0, 1.0),
        })
    }
}
