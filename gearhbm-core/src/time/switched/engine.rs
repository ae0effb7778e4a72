//! The event-driven integrator of a [`SwitchedSystem`]: one step grid for all modes, one
//! Gauss–Legendre stepper per mode, events located on the collocation polynomial and
//! refined by Newton on true partial steps, saltation matrices in the monodromy.

use super::super::floquet::spectral_radius;
use super::super::gauss::MAX_STAGES;
use super::super::grid::{self, Grid, Step};
use super::super::integrate::{Stepper, apply, mat_mul_left};
use super::super::shooting::{Harmonics, OrbitNodes, check_x0};
use super::super::{GaussLegendre, PeriodicLinearSystem, ShootingOptions, TimeError};
use super::events::{Exit, StepPoly, first_exit, poly_min, poly_root, saltation};
use super::flow::{Extremum, SwitchedFlow, SwitchingEvent};
use super::{SwitchedSystem, mode_at};
use alloc::vec;
use alloc::vec::Vec;
use core::f64::consts::PI;
use nalgebra::{DMatrix, DVector};
use num_complex::Complex;

/// More events than this within one grid step is refused as chattering.
const MAX_EVENTS_PER_STEP: usize = 64;
/// Newton iterations on the true partial step at an event.
const MAX_EVENT_NEWTON: usize = 12;

/// For the step grid: at each τ the mode with the largest spectral radius of `A`, so the
/// step rule of [`ShootingOptions`] holds in every mode; a `sqrt` end where any mode has
/// one.
struct Envelope<'a, S: ?Sized> {
    sys: &'a S,
}

impl<S: SwitchedSystem + ?Sized> PeriodicLinearSystem for Envelope<'_, S> {
    fn dim(&self) -> usize {
        self.sys.dim()
    }
    fn breakpoints(&self) -> Vec<f64> {
        self.sys.breakpoints()
    }
    fn eval(&self, tau: f64, a: &mut DMatrix<f64>, f: &mut DVector<f64>) {
        let n = self.sys.dim();
        let mut ta = DMatrix::zeros(n, n);
        let mut tf = DVector::zeros(n);
        let mut best = -1.0;
        for j in 0..=self.sys.thresholds().len() {
            self.sys.mode(j).eval(tau, &mut ta, &mut tf);
            let r = spectral_radius(&ta);
            // A non-finite mode wins, so that the grid builder reports it.
            if r.is_nan() || r > best {
                best = r;
                a.copy_from(&ta);
                f.copy_from(&tf);
            }
        }
    }
    fn sqrt_ends(&self, segment: usize) -> (bool, bool) {
        (0..=self.sys.thresholds().len()).fold((false, false), |(l, r), j| {
            let (a, b) = self.sys.mode(j).sqrt_ends(segment);
            (l || a, r || b)
        })
    }
}

/// The smallest sampled value of the switching variable and the (sub)step it is on.
struct MinRecord {
    value: f64,
    mode: usize,
    step: Step,
    period: usize,
    x: Vec<f64>,
}

/// Accumulators of one flow.
struct Acc {
    /// `Φ` row-major.
    phi: Vec<f64>,
    events: Vec<SwitchingEvent>,
    mode_time: Vec<f64>,
    /// Per output, `c_q = (1/ν) ∫ v e^{−2πiqτ/ν} dτ`, `q = 0..=H`.
    fourier: Vec<Complex<f64>>,
    min: Option<MinRecord>,
    steps: usize,
    /// The stages' nodes and output values, when asked for ([`Engine::run_recorded`]).
    nodes: Option<OrbitNodes>,
}

/// Integrator state for one switched system, reused across flows (Newton iterations).
pub(crate) struct Engine<'a, S: SwitchedSystem + ?Sized> {
    sys: &'a S,
    steppers: Vec<Stepper<'a, dyn PeriodicLinearSystem + 'a>>,
    grid: Grid,
    n: usize,
    s: usize,
    w: Vec<f64>,
    thr: Vec<f64>,
    /// Sample fractions of the dense scan, `θ_i = i/M`, and the dense weights `L_j(θ_i)`
    /// and Lagrange values `ℓ_j(θ_i)` at them (row `i`, length s).
    theta: Vec<f64>,
    dense: Vec<f64>,
    lag: Vec<f64>,
    kinc: Vec<f64>,
    vs: Vec<f64>,
    dvs: Vec<f64>,
    smat: Vec<f64>,
    g: Vec<f64>,
    tmp: Vec<f64>,
    phitmp: Vec<f64>,
    stage: Vec<f64>,
    am: DMatrix<f64>,
    fm: DVector<f64>,
    /// Apply saltation matrices (switched off only to test that they matter).
    pub(crate) saltation: bool,
}

impl<'a, S: SwitchedSystem + ?Sized> Engine<'a, S> {
    pub(crate) fn new(sys: &'a S, opts: &ShootingOptions) -> Result<Self, TimeError> {
        opts.validate()?;
        let n = sys.dim();
        let thr = sys.thresholds().to_vec();
        if thr.iter().any(|t| t.is_nan() || *t == f64::INFINITY)
            || thr.windows(2).any(|w| w[0] >= w[1])
        {
            return Err(TimeError::InvalidOption {
                name: "thresholds",
                reason: "must be sorted, strictly increasing and below +inf",
            });
        }
        let w = sys.switching_weights().to_vec();
        if w.len() != n || w.iter().any(|v| !v.is_finite()) {
            return Err(TimeError::Dimension {
                what: "switching weights (length n, finite)",
                expected: n,
                got: w.len(),
            });
        }
        for j in 0..=thr.len() {
            let d = sys.mode(j).dim();
            if d != n {
                return Err(TimeError::Dimension {
                    what: "mode dimension",
                    expected: n,
                    got: d,
                });
            }
        }
        let grid = grid::build(&Envelope { sys }, opts, &[])?;
        let gl = GaussLegendre::new(opts.stages)?;
        let steppers: Vec<_> = (0..=thr.len())
            .map(|j| Stepper::with_method(sys.mode(j), gl.clone()))
            .collect();
        let s = opts.stages;
        let m = (2 * s).max(4);
        let theta: Vec<f64> = (0..=m).map(|i| i as f64 / m as f64).collect();
        let mut dense = vec![0.0; (m + 1) * s];
        let mut lag = vec![0.0; (m + 1) * s];
        for (i, &t) in theta.iter().enumerate() {
            gl.dense_weights(t, &mut dense[i * s..(i + 1) * s]);
            gl.lagrange(t, &mut lag[i * s..(i + 1) * s]);
        }
        Ok(Engine {
            sys,
            steppers,
            grid,
            n,
            s,
            w,
            thr,
            theta,
            dense,
            lag,
            kinc: vec![0.0; s * n],
            vs: vec![0.0; m + 1],
            dvs: vec![0.0; m + 1],
            smat: vec![0.0; n * n],
            g: vec![0.0; n],
            tmp: vec![0.0; n],
            phitmp: vec![0.0; n * n],
            stage: vec![0.0; n],
            am: DMatrix::zeros(n, n),
            fm: DVector::zeros(n),
            saltation: true,
        })
    }

    /// `(lo, hi]` of mode `j`.
    fn interval(&self, j: usize) -> (f64, f64) {
        let lo = if j == 0 {
            f64::NEG_INFINITY
        } else {
            self.thr[j - 1]
        };
        let hi = if j == self.thr.len() {
            f64::INFINITY
        } else {
            self.thr[j]
        };
        (lo, hi)
    }

    fn switching_value(&self, x: &[f64], tau: f64) -> f64 {
        let wx: f64 = self.w.iter().zip(x).map(|(a, b)| a * b).sum();
        wx - self.sys.switching_offset(tau).0
    }

    /// `f(x, τ) = A_j(τ) x + f_j(τ)` of mode `j` into `out`.
    fn field(&mut self, j: usize, tau: f64, x: &[f64], out: &mut [f64]) -> Result<(), TimeError> {
        grid::eval_checked(self.sys.mode(j), tau, &mut self.am, &mut self.fm, self.n)?;
        for p in 0..self.n {
            let mut acc = self.fm[p];
            for q in 0..self.n {
                acc += self.am[(p, q)] * x[q];
            }
            out[p] = acc;
        }
        Ok(())
    }

    /// The switching variable's polynomial on the step just solved in mode `j` from `x`.
    fn step_poly(&mut self, j: usize, step: &Step, x: &[f64]) -> StepPoly {
        let (n, s) = (self.n, self.s);
        self.steppers[j].stage_increments(x, &mut self.kinc);
        let mut wk = [0.0; MAX_STAGES];
        for (l, wkl) in wk.iter_mut().enumerate().take(s) {
            *wkl = (0..n).map(|p| self.w[p] * self.kinc[l * n + p]).sum();
        }
        StepPoly {
            wx: self.w.iter().zip(x).map(|(a, b)| a * b).sum(),
            wk,
            s,
            map: step.map,
            u0: step.u0,
            du: step.u1 - step.u0,
        }
    }

    /// Samples the polynomial and finds the first exit from mode `j`.
    fn scan(&mut self, j: usize, poly: &StepPoly) -> Option<Exit> {
        let s = self.s;
        for i in 0..self.theta.len() {
            let u = poly.u0 + self.theta[i] * poly.du;
            let tau = poly.map.tau(u);
            let (e, de) = self.sys.switching_offset(tau);
            let row = &self.dense[i * s..(i + 1) * s];
            let lrow = &self.lag[i * s..(i + 1) * s];
            let mut v = poly.wx - e;
            let mut dv = -de * poly.map.dtau(u) * poly.du;
            for l in 0..s {
                v += poly.wk[l] * row[l];
                dv += poly.wk[l] * lrow[l];
            }
            self.vs[i] = v;
            self.dvs[i] = dv;
        }
        let (lo, hi) = self.interval(j);
        let gl = self.steppers[j].method();
        let off = |t: f64| self.sys.switching_offset(t);
        let value = |t: f64| poly.value(gl, &off, t);
        let slope = |t: f64| poly.slope(gl, &off, t);
        first_exit(&self.vs, &self.dvs, &self.theta, lo, hi, &value, &slope)
    }

    /// Locates the crossing of `level` on `[exit.a, exit.b]`: a root of the polynomial,
    /// then Newton on `G(θ) = v(x(θ), τ(θ)) − level` with `x(θ)` one Gauss–Legendre step
    /// of length `θ`. Leaves the stepper of mode `j` solved for the partial step, whose
    /// end fraction is returned.
    fn locate(
        &mut self,
        j: usize,
        cur: &Step,
        x: &[f64],
        poly: &StepPoly,
        exit: Exit,
        level: f64,
    ) -> Result<f64, TimeError> {
        let mut theta = {
            let gl = self.steppers[j].method();
            let off = |t: f64| self.sys.switching_offset(t);
            let value = |t: f64| poly.value(gl, &off, t);
            poly_root(&value, exit.a, exit.b, level)
        };
        let du = cur.u1 - cur.u0;
        let mut xt = vec![0.0; self.n];
        let mut fv = vec![0.0; self.n];
        for it in 0..MAX_EVENT_NEWTON {
            let part = partial(cur, theta);
            self.steppers[j].solve(&part)?;
            self.steppers[j].propagator(&mut self.smat, &mut self.g);
            xt.copy_from_slice(x);
            apply(&self.smat, &self.g, &mut xt, &mut self.tmp);
            if it + 1 == MAX_EVENT_NEWTON {
                break;
            }
            let tau = part.tau1();
            let gv = self.switching_value(&xt, tau) - level;
            self.field(j, tau, &xt, &mut fv)?;
            let de = self.sys.switching_offset(tau).1;
            let rate: f64 = self.w.iter().zip(&fv).map(|(a, b)| a * b).sum::<f64>() - de;
            let dg = rate * cur.map.dtau(part.u1) * du;
            if gv == 0.0 || dg == 0.0 || !dg.is_finite() {
                break;
            }
            let next = (theta - gv / dg).clamp(0.0, 1.0);
            if (next - theta).abs() <= 2.0 * f64::EPSILON {
                break;
            }
            theta = next;
        }
        Ok(theta)
    }

    /// Takes the (sub)step just solved in mode `j` from `x`: outputs, minimum, time in
    /// mode, `x ← S x + g`, `Φ ← S Φ`.
    #[allow(clippy::too_many_arguments)]
    fn accept(
        &mut self,
        j: usize,
        step: &Step,
        period: usize,
        periods: usize,
        x: &mut [f64],
        outputs: &[Vec<f64>],
        harmonics: usize,
        acc: &mut Acc,
    ) {
        let (n, s) = (self.n, self.s);
        self.steppers[j].stage_increments(x, &mut self.kinc);
        let mut stage = core::mem::take(&mut self.stage);
        let mut min_here = f64::INFINITY;
        let nu = periods as f64;
        for jj in 0..s {
            // X_j = x + Σ_l a_jl K̃_l
            let arow = self.steppers[j].method().a_row(jj);
            for p in 0..n {
                let mut v = x[p];
                for l in 0..s {
                    v += arow[l] * self.kinc[l * n + p];
                }
                stage[p] = v;
            }
            let tau = self.steppers[j].tau(jj);
            min_here = min_here.min(self.switching_value(&stage, tau));
            if !outputs.is_empty() {
                let bw = self.steppers[j].quad_weight(jj) / nu;
                let ang = -2.0 * PI * (period as f64 + tau) / nu;
                let z = Complex::new(libm::cos(ang), libm::sin(ang));
                if let Some(nd) = acc.nodes.as_mut() {
                    nd.tau.push(period as f64 + tau);
                    nd.weight.push(bw);
                    nd.phase.push(z);
                }
                for (o, wo) in outputs.iter().enumerate() {
                    let v: f64 = wo.iter().zip(&stage).map(|(a, b)| a * b).sum();
                    if let Some(nd) = acc.nodes.as_mut() {
                        nd.values.push(v);
                    }
                    let row = &mut acc.fourier[o * (harmonics + 1)..(o + 1) * (harmonics + 1)];
                    let mut term = Complex::new(bw * v, 0.0);
                    row[0] += term;
                    for c in row.iter_mut().skip(1) {
                        term *= z;
                        *c += term;
                    }
                }
            }
        }
        self.stage = stage;
        self.steppers[j].propagator(&mut self.smat, &mut self.g);
        let start = x.to_vec();
        apply(&self.smat, &self.g, x, &mut self.tmp);
        min_here = min_here
            .min(self.switching_value(&start, step.tau0()))
            .min(self.switching_value(x, step.tau1()));
        if acc.min.as_ref().is_none_or(|m| min_here < m.value) {
            acc.min = Some(MinRecord {
                value: min_here,
                mode: j,
                step: *step,
                period,
                x: start,
            });
        }
        mat_mul_left(&self.smat, &mut acc.phi, &mut self.phitmp, n);
        acc.mode_time[j] += step.tau1() - step.tau0();
        acc.steps += 1;
    }

    /// The flow over `periods` periods from `x0` (see [`SwitchedFlow`]).
    pub(crate) fn run(
        &mut self,
        x0: &[f64],
        periods: usize,
        outputs: &[Vec<f64>],
        harmonics: usize,
    ) -> Result<SwitchedFlow, TimeError> {
        let (x, mut acc) = self.integrate(x0, periods, outputs, harmonics, false)?;
        let n = self.n;
        let min_switching = self.refine_min(acc.min.take())?;
        let harmonics = (0..outputs.len())
            .map(|o| {
                Harmonics::from_fourier(
                    &acc.fourier[o * (harmonics + 1)..(o + 1) * (harmonics + 1)],
                )
            })
            .collect();
        Ok(SwitchedFlow {
            periods,
            x_end: DVector::from_column_slice(&x),
            phi: DMatrix::from_row_slice(n, n, &acc.phi),
            events: acc.events,
            mode_time: acc.mode_time,
            harmonics,
            min_switching,
            steps: acc.steps,
        })
    }

    /// The state after `periods` periods from `x0`, the end of [`Engine::run`]'s flow
    /// without the refined minimum of the switching variable (a solve and a search per
    /// call, a sixth of an attractor census that follows starts period by period).
    pub(crate) fn advance(&mut self, x0: &[f64], periods: usize) -> Result<Vec<f64>, TimeError> {
        Ok(self.integrate(x0, periods, &[], 0, false)?.0)
    }

    /// The end state after `periods` periods from `x0` and the quadrature nodes of the
    /// flow with the values of `outputs` there ([`OrbitNodes`], spanning `periods`
    /// periods): every stage of every (sub)step, so the nodes lie strictly inside one
    /// contact state and between the breakpoints, where a force law of the state is
    /// smooth and the Gauss–Legendre rule integrates it to the integrator's order.
    pub(crate) fn run_recorded(
        &mut self,
        x0: &[f64],
        periods: usize,
        outputs: &[Vec<f64>],
    ) -> Result<(Vec<f64>, OrbitNodes), TimeError> {
        let (x, acc) = self.integrate(x0, periods, outputs, 0, true)?;
        let mut nodes = acc.nodes.unwrap_or_default();
        nodes.outputs = outputs.len();
        nodes.periods = periods;
        Ok((x, nodes))
    }

    /// The end state and the accumulators of the flow over `periods` periods from `x0`.
    fn integrate(
        &mut self,
        x0: &[f64],
        periods: usize,
        outputs: &[Vec<f64>],
        harmonics: usize,
        record: bool,
    ) -> Result<(Vec<f64>, Acc), TimeError> {
        let n = self.n;
        check_x0(n, x0)?;
        if periods == 0 {
            return Err(TimeError::InvalidOption {
                name: "periods",
                reason: "must be at least 1",
            });
        }
        let nmodes = self.thr.len() + 1;
        let mut acc = Acc {
            phi: identity(n),
            events: Vec::new(),
            mode_time: vec![0.0; nmodes],
            fourier: vec![Complex::new(0.0, 0.0); outputs.len() * (harmonics + 1)],
            min: None,
            steps: 0,
            nodes: record.then(OrbitNodes::default),
        };
        let mut x = x0.to_vec();
        let mut mode = mode_at(&self.thr, self.switching_value(&x, 0.0));
        let mut fm = vec![0.0; n];
        let mut fp = vec![0.0; n];
        for period in 0..periods {
            for k in 0..self.grid.steps.len() {
                let mut cur = self.grid.steps[k];
                let mut count = 0;
                loop {
                    if count == 0 {
                        let slots = self.grid.steps.len();
                        self.steppers[mode].solve_kept(&cur, k, slots)?;
                    } else {
                        self.steppers[mode].solve(&cur)?;
                    }
                    let poly = self.step_poly(mode, &cur, &x);
                    let Some(exit) = self.scan(mode, &poly) else {
                        self.accept(
                            mode, &cur, period, periods, &mut x, outputs, harmonics, &mut acc,
                        );
                        break;
                    };
                    let (to, level) = if exit.up {
                        (mode + 1, self.thr[mode])
                    } else {
                        (mode - 1, self.thr[mode - 1])
                    };
                    let theta = self.locate(mode, &cur, &x, &poly, exit, level)?;
                    let part = partial(&cur, theta);
                    self.accept(
                        mode, &part, period, periods, &mut x, outputs, harmonics, &mut acc,
                    );
                    let tau = part.tau1();
                    self.field(mode, tau, &x, &mut fm)?;
                    self.field(to, tau, &x, &mut fp)?;
                    let de = self.sys.switching_offset(tau).1;
                    let rate: f64 = self.w.iter().zip(&fm).map(|(a, b)| a * b).sum::<f64>() - de;
                    if self.saltation {
                        let sm = saltation(&fm, &fp, &self.w, -de).ok_or(TimeError::Tangency {
                            tau: period as f64 + tau,
                        })?;
                        let rows: Vec<f64> = (0..n * n).map(|r| sm[(r / n, r % n)]).collect();
                        mat_mul_left(&rows, &mut acc.phi, &mut self.phitmp, n);
                    }
                    acc.events.push(SwitchingEvent {
                        tau: period as f64 + tau,
                        from: mode,
                        to,
                        rate,
                    });
                    mode = to;
                    count += 1;
                    if count > MAX_EVENTS_PER_STEP {
                        return Err(TimeError::TooManyEvents {
                            tau: period as f64 + tau,
                            max: MAX_EVENTS_PER_STEP,
                        });
                    }
                    cur = Step { u0: part.u1, ..cur };
                    if cur.u1 <= cur.u0 {
                        break;
                    }
                }
            }
        }
        if x.iter().any(|v| !v.is_finite()) {
            return Err(TimeError::NonFinite {
                tau: periods as f64,
            });
        }
        Ok((x, acc))
    }

    /// The minimum of the switching variable on the recorded (sub)step: minimiser of the
    /// collocation polynomial, value by a full-order partial step.
    fn refine_min(&mut self, rec: Option<MinRecord>) -> Result<Extremum, TimeError> {
        let Some(rec) = rec else {
            return Ok(Extremum {
                tau: 0.0,
                value: f64::NAN,
            });
        };
        let j = rec.mode;
        self.steppers[j].solve(&rec.step)?;
        let poly = self.step_poly(j, &rec.step, &rec.x);
        let _ = self.scan(j, &poly);
        let (mut best, mut at) = (f64::INFINITY, 0);
        for (i, &v) in self.vs.iter().enumerate() {
            if v < best {
                best = v;
                at = i;
            }
        }
        let a = self.theta[at.saturating_sub(1)];
        let b = self.theta[(at + 1).min(self.theta.len() - 1)];
        let theta = {
            let gl = self.steppers[j].method();
            let off = |t: f64| self.sys.switching_offset(t);
            let value = |t: f64| poly.value(gl, &off, t);
            let slope = |t: f64| poly.slope(gl, &off, t);
            let left = poly_min(&slope, &value, a, self.theta[at]);
            let right = poly_min(&slope, &value, self.theta[at], b);
            if value(left) <= value(right) {
                left
            } else {
                right
            }
        };
        let part = partial(&rec.step, theta);
        self.steppers[j].solve(&part)?;
        self.steppers[j].propagator(&mut self.smat, &mut self.g);
        let mut xt = rec.x.clone();
        apply(&self.smat, &self.g, &mut xt, &mut self.tmp);
        let tau = part.tau1();
        let value = self.switching_value(&xt, tau);
        Ok(Extremum {
            tau: rec.period as f64 + tau,
            value,
        })
    }
}

/// The part `[u0, u0 + θ(u1 − u0)]` of a step.
fn partial(step: &Step, theta: f64) -> Step {
    let u1 = if theta >= 1.0 {
        step.u1
    } else {
        step.u0 + theta * (step.u1 - step.u0)
    };
    Step { u1, ..*step }
}

fn identity(n: usize) -> Vec<f64> {
    let mut m = vec![0.0; n * n];
    for p in 0..n {
        m[p * n + p] = 1.0;
    }
    m
}
