//! Periodic steady state by shooting over one period, its Floquet multipliers, its
//! Fourier coefficients, and dense sampling (docs/model.md §7).

use super::floquet::Floquet;
use super::grid::{self, Grid, Step};
use super::integrate::{Stepper, apply, mat_mul_left};
use super::watch::{Recorder, Watch, Watched};
use super::{Output, PeriodicLinearSystem, ShootingOptions, TimeError};
use alloc::vec;
use alloc::vec::Vec;
use core::f64::consts::PI;
use nalgebra::{DMatrix, DVector};
use num_complex::Complex;

/// Fourier coefficients of one output over the period τ ∈ [0, 1) (docs/model.md §4):
///
/// ```text
/// v(τ) = A_0 + Σ_{n=1..H} (A_n cos 2πnτ + B_n sin 2πnτ)
/// A_0 = ∫₀¹ v dτ,  A_n = 2∫₀¹ v cos(2πnτ) dτ,  B_n = 2∫₀¹ v sin(2πnτ) dτ
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Harmonics {
    /// `a[n] = A_n`, `n = 0..=H` (`a[0]` is the mean).
    pub a: Vec<f64>,
    /// `b[n] = B_n`, `n = 0..=H` (`b[0] = 0`).
    pub b: Vec<f64>,
}

impl Harmonics {
    /// The mean `A_0`.
    pub fn mean(&self) -> f64 {
        self.a[0]
    }
    /// Highest harmonic `H`.
    pub fn order(&self) -> usize {
        self.a.len() - 1
    }
    /// `|v_n| = sqrt(A_n² + B_n²)`.
    pub fn amplitude(&self, n: usize) -> f64 {
        libm::hypot(self.a[n], self.b[n])
    }
    /// `φ_n = arg(A_n − iB_n)`, so the term is `|v_n| cos(2πnτ + φ_n)`.
    pub fn phase(&self, n: usize) -> f64 {
        libm::atan2(-self.b[n], self.a[n])
    }
    /// `A_n − iB_n`.
    pub fn complex(&self, n: usize) -> Complex<f64> {
        Complex::new(self.a[n], -self.b[n])
    }

    /// From the integrals `c_n = ∫ v e^{−2πinτ} dτ` over the period, `n = 0..=H`:
    /// `A_0 = Re c_0`, `A_n = 2 Re c_n`, `B_n = −2 Im c_n`.
    pub(crate) fn from_fourier(c: &[Complex<f64>]) -> Self {
        let mut a = Vec::with_capacity(c.len());
        let mut b = Vec::with_capacity(c.len());
        for (n, z) in c.iter().enumerate() {
            let f = if n == 0 { 1.0 } else { 2.0 };
            a.push(f * z.re);
            b.push(if n == 0 { 0.0 } else { -2.0 * z.im });
        }
        Harmonics { a, b }
    }
}

/// The second pass's quadrature nodes over the period, with the values of the outputs
/// there ([`periodic_steady_state_recorded`]): node `j` lies at `τ_j`, inside one grid
/// step (never on a breakpoint of the system), and
///
/// ```text
/// Σ_j w_j f(τ_j) = ∫₀¹ f dτ
/// ```
///
/// to the order `2s` of the Gauss–Legendre rule on every step, for `f` smooth on each
/// step. So the Fourier integrals of any smooth function of the state and `τ` (a load
/// `k(τ) x_0 + c(τ) x_1`) follow to the integrator's accuracy, not only those of the
/// outputs whose harmonics the pass computes.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct OrbitNodes {
    /// `τ_j ∈ [0, P)`, increasing, in mesh periods.
    pub tau: Vec<f64>,
    /// `w_j` (their sum is 1: the mean over the `P` periods).
    pub weight: Vec<f64>,
    /// `e^{−2πiτ_j/P}`, for Fourier integrals without a sine and cosine per node.
    pub phase: Vec<Complex<f64>>,
    /// Values of the outputs, those with harmonics first, then the recorded ones:
    /// `values[j * outputs + o]`.
    pub values: Vec<f64>,
    /// Outputs per node.
    pub outputs: usize,
    /// `P`, the mesh periods the nodes span: 1 for the linear model's orbit (whose
    /// period is one mesh cycle whatever `ν`), `ν` for a period-`ν` orbit of the backlash
    /// model; 0 (the default) counts as 1.
    pub periods: usize,
}

impl OrbitNodes {
    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.tau.len()
    }

    /// No nodes.
    pub fn is_empty(&self) -> bool {
        self.tau.is_empty()
    }

    /// The outputs at node `j`.
    pub fn at(&self, j: usize) -> &[f64] {
        &self.values[j * self.outputs..(j + 1) * self.outputs]
    }

    /// The same nodes with only the outputs `keep` (indices, in that order).
    pub fn select(&self, keep: &[usize]) -> OrbitNodes {
        let mut values = Vec::with_capacity(self.len() * keep.len());
        for j in 0..self.len() {
            let v = self.at(j);
            values.extend(keep.iter().map(|&o| v[o]));
        }
        OrbitNodes {
            tau: self.tau.clone(),
            weight: self.weight.clone(),
            phase: self.phase.clone(),
            values,
            outputs: keep.len(),
            periods: self.periods,
        }
    }
}

/// The one-period affine map of the ODE: `x(1) = Φ x(0) + ψ`.
#[derive(Debug, Clone, PartialEq)]
pub struct Monodromy {
    /// Monodromy matrix Φ (`n×n`): `x(1) = Φ x(0)` for `f = 0`.
    pub phi: DMatrix<f64>,
    /// Forced response over one period from rest, `ψ = x(1)` for `x(0) = 0`.
    pub psi: DVector<f64>,
    /// Runge–Kutta steps per period.
    pub steps: usize,
}

/// The periodic steady state found by shooting.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicSolution {
    /// `x(0) = x(1) = (I − Φ)⁻¹ ψ`.
    pub x0: DVector<f64>,
    /// Φ and ψ of the period.
    pub monodromy: Monodromy,
    /// Floquet multipliers (eigenvalues of Φ) and stability, `stable = max|μ| < 1`. The
    /// periodic solution is reported whether it is stable or not.
    pub floquet: Floquet,
    /// Fourier coefficients of each requested output, up to `harmonics`.
    pub harmonics: Vec<Harmonics>,
    /// `‖x(1) − x(0)‖_∞ / max(‖x(0)‖_∞, ‖ψ‖_∞)` of the second pass (round-off times the
    /// amplification of unstable modes).
    pub closure: f64,
}

impl PeriodicSolution {
    /// All Floquet multipliers.
    pub fn multipliers(&self) -> &[Complex<f64>] {
        &self.floquet.multipliers
    }
    /// `max |μ|`.
    pub fn max_multiplier(&self) -> f64 {
        self.floquet.max_modulus
    }
    /// `max |μ| < 1`.
    pub fn stable(&self) -> bool {
        self.floquet.stable
    }
}

/// Per-step data of the first pass, reused by the harmonic pass.
struct StepCache {
    /// `S_k` (row-major n×n) then `g_k` (n), per step.
    maps: Vec<f64>,
    /// Per step, per output, per stage: n + 1 affine coefficients of the stage value.
    outs: Vec<f64>,
    /// Per step, per stage: quadrature weight `b_j d_j` and `e^{−2πiτ_j}`.
    quad: Vec<(f64, Complex<f64>)>,
    /// Per step, per stage: `τ_j`.
    taus: Vec<f64>,
    /// The Gauss–Legendre method of the pass (for a [`Watch`]'s polynomials).
    method: super::GaussLegendre,
}

pub(crate) fn check_x0(n: usize, x0: &[f64]) -> Result<(), TimeError> {
    if x0.len() != n {
        return Err(TimeError::Dimension {
            what: "initial state x0",
            expected: n,
            got: x0.len(),
        });
    }
    if x0.iter().any(|v| !v.is_finite()) {
        return Err(TimeError::NonFinite { tau: 0.0 });
    }
    Ok(())
}

/// First pass: Φ, ψ over the grid, optionally caching the step maps and output stages.
fn first_pass<S: PeriodicLinearSystem + ?Sized>(
    sys: &S,
    opts: &ShootingOptions,
    grid: &Grid,
    weights: Option<&[Vec<f64>]>,
) -> Result<(Monodromy, Option<StepCache>), TimeError> {
    let n = sys.dim();
    let mut st = Stepper::new(sys, opts.stages)?;
    let s = st.stages();
    let nsteps = grid.steps.len();
    let mut phi = vec![0.0; n * n];
    for p in 0..n {
        phi[p * n + p] = 1.0;
    }
    let mut psi = vec![0.0; n];
    let mut smat = vec![0.0; n * n];
    let mut g = vec![0.0; n];
    let mut tmp = vec![0.0; n * n];
    let mut tmpv = vec![0.0; n];
    let mut cache = weights.map(|w| StepCache {
        maps: Vec::with_capacity(nsteps * (n * n + n)),
        outs: vec![0.0; nsteps * w.len() * s * (n + 1)],
        quad: Vec::with_capacity(nsteps * s),
        taus: Vec::with_capacity(nsteps * s),
        method: st.method().clone(),
    });
    let per_step_out = weights.map_or(0, |w| w.len() * s * (n + 1));
    for (k, step) in grid.steps.iter().enumerate() {
        st.solve(step)?;
        st.propagator(&mut smat, &mut g);
        // Φ ← S Φ, ψ ← S ψ + g.
        mat_mul_left(&smat, &mut phi, &mut tmp, n);
        apply(&smat, &g, &mut psi, &mut tmpv);
        if let (Some(c), Some(ws)) = (cache.as_mut(), weights) {
            c.maps.extend_from_slice(&smat);
            c.maps.extend_from_slice(&g);
            let base = k * per_step_out;
            for (o, w) in ws.iter().enumerate() {
                let off = base + o * s * (n + 1);
                st.stage_output(w, &mut c.outs[off..off + s * (n + 1)]);
            }
            for j in 0..s {
                c.taus.push(st.tau(j));
                let ang = -2.0 * PI * st.tau(j);
                c.quad.push((
                    st.quad_weight(j),
                    Complex::new(libm::cos(ang), libm::sin(ang)),
                ));
            }
        }
    }
    let mono = Monodromy {
        phi: DMatrix::from_row_slice(n, n, &phi),
        psi: DVector::from_column_slice(&psi),
        steps: nsteps,
    };
    Ok((mono, cache))
}

/// The one-period map `x(1) = Φ x(0) + ψ` of `x' = A(τ)x + f(τ)`, integrated segment by
/// segment with the s-stage Gauss–Legendre method (order 2s) on the grid of
/// [`ShootingOptions`]. Enough for stability sweeps (see [`Floquet::of`]).
pub fn monodromy<S: PeriodicLinearSystem + ?Sized>(
    sys: &S,
    opts: &ShootingOptions,
) -> Result<Monodromy, TimeError> {
    let grid = grid::build(sys, opts, &[])?;
    Ok(first_pass(sys, opts, &grid, None)?.0)
}

/// Solves `(I − Φ) x0 = ψ`; an error when a Floquet multiplier is 1 to round-off.
pub(crate) fn fixed_point(mono: &Monodromy, floquet: &Floquet) -> Result<DVector<f64>, TimeError> {
    let n = mono.psi.len();
    let scale = mono.phi.iter().fold(1.0f64, |m, v| m.max(libm::fabs(*v)));
    let one = Complex::new(1.0, 0.0);
    let closest = floquet
        .multipliers
        .iter()
        .copied()
        .min_by(|a, b| (a - one).norm().total_cmp(&(b - one).norm()));
    let singular = TimeError::SingularMonodromy {
        multiplier: closest.unwrap_or(one),
    };
    if let Some(mu) = closest
        && (mu - one).norm() <= 1e-12 * scale * n as f64
    {
        return Err(singular);
    }
    let m = DMatrix::identity(n, n) - &mono.phi;
    let x0 = m.lu().solve(&mono.psi).ok_or(singular.clone())?;
    if x0.iter().any(|v| !v.is_finite()) {
        return Err(singular);
    }
    Ok(x0)
}

/// The periodic steady state of `x' = A(τ)x + f(τ)` (period 1 in the dimensionless time
/// τ) by shooting:
///
/// 1. first pass: `x(1) = Φ x(0) + ψ` (Gauss–Legendre, order 2s);
/// 2. `x(0) = (I − Φ)⁻¹ ψ`, an error if `I − Φ` is singular (multiplier 1);
///    the Floquet multipliers are the eigenvalues of Φ;
/// 3. second pass from `x(0)`: the Fourier integrals of each output `v = wᵀx` as
///    augmented states `q_n' = v e^{−2πinτ}`, integrated by the same Runge–Kutta method,
///    `q_n += Σ_j b_j d_j v(X_j) e^{−2πinτ_j}` with the stage values `X_j` (order 2s);
///    `A_0 = Re q_0`, `A_n = 2 Re q_n`, `B_n = −2 Im q_n`.
///
/// The step rule also resolves the highest harmonic (`h·2πH ≤ 2·step_scale`). The solution
/// is returned when unstable too (`floquet.stable = false`).
pub fn periodic_steady_state<S: PeriodicLinearSystem + ?Sized>(
    sys: &S,
    opts: &ShootingOptions,
    outputs: &[Output],
) -> Result<PeriodicSolution, TimeError> {
    Ok(steady_state(sys, opts, outputs, &[], None)?.0)
}

/// [`periodic_steady_state`] with the minimum of `d(τ) = v(τ) − e(τ)` over the orbit, `v`
/// one of the `outputs`, and the share of the period where `d ≤ 0` ([`Watch`]): found on
/// the second pass's collocation polynomials and evaluated by a full-order partial step,
/// so to the integrator's accuracy whatever number of harmonics is reported.
pub fn periodic_steady_state_watched<S: PeriodicLinearSystem + ?Sized>(
    sys: &S,
    opts: &ShootingOptions,
    outputs: &[Output],
    watch: &Watch<'_>,
) -> Result<(PeriodicSolution, Watched), TimeError> {
    let (sol, watched, _) = steady_state(sys, opts, outputs, &[], Some(watch))?;
    match watched {
        Some(w) => Ok((sol, w)),
        None => unreachable!("steady_state watches whenever a watch is given"),
    }
}

/// [`periodic_steady_state_watched`] that also returns the second pass's quadrature
/// nodes with the values there of the `outputs` and then of the `recorded` outputs
/// ([`OrbitNodes`]; no harmonics are computed for the recorded ones), so that the caller
/// can integrate functions of the state and `τ` over the orbit to the integrator's
/// accuracy.
pub fn periodic_steady_state_recorded<S: PeriodicLinearSystem + ?Sized>(
    sys: &S,
    opts: &ShootingOptions,
    outputs: &[Output],
    recorded: &[Output],
    watch: &Watch<'_>,
) -> Result<(PeriodicSolution, Watched, OrbitNodes), TimeError> {
    let (sol, watched, nodes) = steady_state(sys, opts, outputs, recorded, Some(watch))?;
    match (watched, nodes) {
        (Some(w), Some(nodes)) => Ok((sol, w, nodes)),
        _ => unreachable!("steady_state watches and records whenever asked"),
    }
}

/// An output's value at a stage from its affine map of the step's start state,
/// `coef = [c_0, …, c_{n−1}, c_n]`: `c_n + Σ_q c_q x_q`.
fn stage_value(coef: &[f64], x: &[f64]) -> f64 {
    let (lin, constant) = coef.split_at(x.len());
    lin.iter().zip(x).fold(constant[0], |v, (c, xq)| v + c * xq)
}

type SteadyState = (PeriodicSolution, Option<Watched>, Option<OrbitNodes>);

fn steady_state<S: PeriodicLinearSystem + ?Sized>(
    sys: &S,
    opts: &ShootingOptions,
    outputs: &[Output],
    recorded: &[Output],
    watch: Option<&Watch<'_>>,
) -> Result<SteadyState, TimeError> {
    let n = sys.dim();
    let grid = grid::build(sys, opts, &[])?;
    // the recorded outputs after the Fourier ones: their stage values are formed the same
    // way, only not transformed
    let mut weights = output_weights(outputs, n)?;
    let nout = weights.len();
    weights.extend(output_weights(recorded, n)?);
    if let Some(w) = watch
        && w.output >= nout
    {
        return Err(TimeError::Dimension {
            what: "watched output (an index into the outputs)",
            expected: nout,
            got: w.output,
        });
    }
    let (mono, cache) = first_pass(sys, opts, &grid, Some(&weights))?;
    let floquet = Floquet::of(&mono.phi)?;
    let x0 = fixed_point(&mono, &floquet)?;
    let Some(cache) = cache else {
        unreachable!("first_pass caches when weights are given")
    };

    // Second pass: x ← S_k x + g_k and the Fourier quadrature at the stages.
    let s = opts.stages;
    let h = opts.harmonics;
    let nall = weights.len();
    let mut acc = vec![Complex::new(0.0, 0.0); nout * (h + 1)];
    let mut nodes = (!recorded.is_empty()).then(|| OrbitNodes {
        tau: cache.taus.clone(),
        weight: cache.quad.iter().map(|q| q.0).collect(),
        phase: cache.quad.iter().map(|q| q.1).collect(),
        values: vec![0.0; cache.taus.len() * nall],
        outputs: nall,
        periods: 1,
    });
    let mut x: Vec<f64> = x0.iter().copied().collect();
    let mut tmp = vec![0.0; n];
    let per_step_out = nall * s * (n + 1);
    let w = n + 1;
    let mut recorder = watch.map(|w| Recorder::new(&weights[w.output], s, grid.steps.len()));
    let mut stage_values = [0.0; super::MAX_STAGES];
    for k in 0..grid.steps.len() {
        if let Some(nd) = nodes.as_mut() {
            for o in nout..nall {
                let outs =
                    &cache.outs[k * per_step_out + o * s * w..k * per_step_out + (o + 1) * s * w];
                for j in 0..s {
                    nd.values[(k * s + j) * nall + o] = stage_value(&outs[j * w..(j + 1) * w], &x);
                }
            }
        }
        for o in 0..nout {
            let outs =
                &cache.outs[k * per_step_out + o * s * w..k * per_step_out + (o + 1) * s * w];
            let a = &mut acc[o * (h + 1)..(o + 1) * (h + 1)];
            for j in 0..s {
                let v = stage_value(&outs[j * w..(j + 1) * w], &x);
                stage_values[j] = v;
                if let Some(nd) = nodes.as_mut() {
                    nd.values[(k * s + j) * nall + o] = v;
                }
                let (bw, z) = cache.quad[k * s + j];
                let mut term = Complex::new(bw * v, 0.0);
                a[0] += term;
                for an in a.iter_mut().skip(1) {
                    term *= z;
                    *an += term;
                }
            }
            if let (Some(r), Some(wt)) = (recorder.as_mut(), watch)
                && wt.output == o
            {
                r.push(&x, &stage_values[..s]);
            }
        }
        let m = &cache.maps[k * (n * n + n)..(k + 1) * (n * n + n)];
        apply(&m[..n * n], &m[n * n..], &mut x, &mut tmp);
    }
    let harmonics = (0..nout)
        .map(|o| Harmonics::from_fourier(&acc[o * (h + 1)..(o + 1) * (h + 1)]))
        .collect();
    let norm = x0
        .iter()
        .chain(mono.psi.iter())
        .fold(f64::MIN_POSITIVE, |m, v| m.max(libm::fabs(*v)));
    let closure = x
        .iter()
        .zip(x0.iter())
        .fold(0.0f64, |m, (a, b)| m.max(libm::fabs(a - b)))
        / norm;
    let watched = match (recorder, watch) {
        (Some(r), Some(wt)) => Some(r.finish(sys, &cache.method, &grid, wt)?),
        _ => None,
    };
    Ok((
        PeriodicSolution {
            x0,
            monodromy: mono,
            floquet,
            harmonics,
            closure,
        },
        watched,
        nodes,
    ))
}

pub(crate) fn output_weights(outputs: &[Output], n: usize) -> Result<Vec<Vec<f64>>, TimeError> {
    outputs
        .iter()
        .map(|o| {
            o.weights(n).ok_or(match o {
                Output::State(i) => TimeError::Dimension {
                    what: "output state index (must be below n)",
                    expected: n,
                    got: *i,
                },
                Output::Linear(w) => TimeError::Dimension {
                    what: "output weights (length n, finite)",
                    expected: n,
                    got: w.len(),
                },
            })
        })
        .collect()
}

/// States `x(τ_i)` of the trajectory from `x(0) = x0` at the given τ ∈ [0, 1] (any order),
/// with the same integrator and grid: the grid step containing `τ_i` is integrated from
/// its start to `τ_i` by one extra Gauss–Legendre step, so the samples have the full
/// order 2s. For the periodic solution pass its `x0`.
pub fn sample<S: PeriodicLinearSystem + ?Sized>(
    sys: &S,
    opts: &ShootingOptions,
    x0: &DVector<f64>,
    taus: &[f64],
) -> Result<Vec<DVector<f64>>, TimeError> {
    let n = sys.dim();
    let grid = grid::build(sys, opts, &[])?;
    check_x0(n, x0.as_slice())?;
    for &t in taus {
        if !(t.is_finite() && (0.0..=1.0).contains(&t)) {
            return Err(TimeError::SampleTime { tau: t });
        }
    }
    let mut order: Vec<usize> = (0..taus.len()).collect();
    order.sort_by(|&i, &j| taus[i].total_cmp(&taus[j]));
    let mut out = vec![DVector::zeros(n); taus.len()];
    let mut st = Stepper::new(sys, opts.stages)?;
    let mut x: Vec<f64> = x0.iter().copied().collect();
    let mut xs = vec![0.0; n];
    let mut smat = vec![0.0; n * n];
    let mut g = vec![0.0; n];
    let mut tmp = vec![0.0; n];
    let mut next = 0;
    let last = grid.steps.len() - 1;
    for (k, step) in grid.steps.iter().enumerate() {
        while next < order.len() && (taus[order[next]] < step.tau1() || k == last) {
            let t = taus[order[next]];
            let u = step.map.u_of(t).max(step.u0);
            xs.copy_from_slice(&x);
            if u > step.u0 {
                let part = Step { u1: u, ..*step };
                st.solve(&part)?;
                st.propagator(&mut smat, &mut g);
                apply(&smat, &g, &mut xs, &mut tmp);
            }
            out[order[next]] = DVector::from_column_slice(&xs);
            next += 1;
        }
        if next == order.len() {
            break;
        }
        st.solve(step)?;
        st.propagator(&mut smat, &mut g);
        apply(&smat, &g, &mut x, &mut tmp);
    }
    Ok(out)
}
