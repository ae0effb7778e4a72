//! An independent transient integrator of the backlash gear pair: adaptive
//! Dormand–Prince 5(4) on the equation of docs/model.md §11 written out per pair,
//!
//! ```text
//! (m_e/t_c²) δ″ + Σ_i G_i(τ, d) [k_i(τ) h(d) + (c_i(τ)/t_c) w(d) d′] = F_e,   d = δ − ε
//! ```
//!
//! with hard stops at the coefficient knots (so no step straddles a stiffness jump; a
//! stage at the end of a step takes the left limit) and contact switches found by
//! bisection on the step length, the step then restarting just past the switch. It
//! shares no code with the collocation shooting of `gearhbm_core::time`.

use gearhbm_core::contact::{Backlash, ContactState};
use gearhbm_core::model::GearModel;
use gearhbm_core::periodic::PeriodicFn;

// Dormand & Prince (1980), RK5(4)7M.
const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
const B: [f64; 7] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
    0.0,
];
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// The right-hand side at one speed.
pub struct Pair<'m> {
    model: &'m GearModel,
    law: Backlash,
    g: Vec<PeriodicFn>,
    t_c: f64,
    /// Knots of the coefficients within one period, 0 and 1 included.
    pub knots: Vec<f64>,
}

impl<'m> Pair<'m> {
    pub fn new(model: &'m GearModel, law: Backlash, rpm: f64) -> Self {
        Pair {
            model,
            law,
            g: (0..model.pairs.len())
                .map(|i| model.friction_factor(i))
                .collect(),
            t_c: model.mesh_period_rpm(rpm),
            knots: model.knots(),
        }
    }

    fn eval(f: &PeriodicFn, tau: f64, left: bool) -> f64 {
        if left { f.eval_left(tau) } else { f.eval(tau) }
    }

    /// `d = δ − ε(τ)`.
    pub fn deflection(&self, tau: f64, y: [f64; 2]) -> f64 {
        y[0] - self
            .model
            .static_error
            .as_ref()
            .map_or(0.0, |(e, _)| e.eval(tau))
    }

    /// `(δ′, δ″)`; `left`: the coefficients' limits from the left at `τ`.
    pub fn rhs(&self, tau: f64, y: [f64; 2], left: bool) -> [f64; 2] {
        let m = self.model;
        let (e, de) = m.static_error.as_ref().map_or((0.0, 0.0), |(e, de)| {
            (Self::eval(e, tau, left), Self::eval(de, tau, left))
        });
        let d = y[0] - e;
        let dd = y[1] - de;
        let state = self.law.state(d);
        let h = self.law.h(d);
        let w = self.law.damping_weight(state);
        let mut force = 0.0;
        for (i, p) in m.pairs.iter().enumerate() {
            let gi = if state == ContactState::Drive {
                Self::eval(&self.g[i], tau, left)
            } else {
                1.0
            };
            let k = Self::eval(&p.k, tau, left);
            let c = Self::eval(&p.c, tau, left);
            force += gi * (k * h + c * w * dd / self.t_c);
        }
        [y[1], self.t_c * self.t_c / m.m_e * (m.f_e - force)]
    }

    /// One Dormand–Prince step from `(t, y)` of length `h`; the stages at the end of the
    /// step use left limits when `end_is_knot`. Returns the 5th-order solution and the
    /// error estimate.
    fn step(&self, t: f64, y: [f64; 2], h: f64, end_is_knot: bool) -> ([f64; 2], [f64; 2]) {
        let mut k = [[0.0; 2]; 7];
        for s in 0..7 {
            let mut ys = y;
            for (l, kl) in k.iter().enumerate().take(s) {
                for q in 0..2 {
                    ys[q] += h * A[s][l] * kl[q];
                }
            }
            let ts = t + C[s] * h;
            k[s] = self.rhs(wrap(ts), ys, end_is_knot && C[s] == 1.0);
        }
        let mut y1 = y;
        let mut err = [0.0; 2];
        for s in 0..7 {
            for q in 0..2 {
                y1[q] += h * B[s] * k[s][q];
                err[q] += h * E[s] * k[s][q];
            }
        }
        (y1, err)
    }
}

fn wrap(t: f64) -> f64 {
    t - t.floor()
}

/// Adaptive integration settings and counters.
pub struct Integrator<'p, 'm> {
    pub pair: &'p Pair<'m>,
    pub rtol: f64,
    /// Absolute tolerance per component (`rtol` times the scale of `δ`, `δ′`).
    pub atol: [f64; 2],
    pub max_step: f64,
    h: f64,
    pub steps: usize,
    pub events: usize,
}

impl<'p, 'm> Integrator<'p, 'm> {
    pub fn new(pair: &'p Pair<'m>, rtol: f64, scale: [f64; 2]) -> Self {
        Integrator {
            pair,
            rtol,
            atol: [rtol * scale[0], rtol * scale[1]],
            max_step: 1.0 / 64.0,
            h: 1e-3,
            steps: 0,
            events: 0,
        }
    }

    fn error_norm(&self, y0: [f64; 2], y1: [f64; 2], err: [f64; 2]) -> f64 {
        let mut s = 0.0;
        for q in 0..2 {
            let tol = self.atol[q] + self.rtol * y0[q].abs().max(y1[q].abs());
            s += (err[q] / tol).powi(2);
        }
        (s / 2.0).sqrt()
    }

    /// Integrates from `t0` to `t1` (no knot strictly inside), locating contact switches.
    fn segment(&mut self, t0: f64, t1: f64, mut y: [f64; 2]) -> [f64; 2] {
        let p = self.pair;
        let mut t = t0;
        while t < t1 {
            let mut h = self.h.min(self.max_step);
            let last = t + h >= t1 - 1e-14;
            if last {
                h = t1 - t;
            }
            let (y1, err) = p.step(t, y, h, last);
            let en = self.error_norm(y, y1, err);
            if en > 1.0 {
                self.h = h * (0.9 * en.powf(-0.2)).max(0.2);
                continue;
            }
            self.steps += 1;
            let s0 = p.law.state(p.deflection(wrap(t), y));
            let s1 = p.law.state(p.deflection(wrap(t + h), y1));
            if s0 != s1 {
                // bisection on the step length: the first instant in the new state
                let (mut lo, mut hi) = (0.0, 1.0);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    let (ym, _) = p.step(t, y, mid * h, false);
                    if p.law.state(p.deflection(wrap(t + mid * h), ym)) == s0 {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                let (ye, _) = p.step(t, y, hi * h, last && hi == 1.0);
                y = ye;
                t += hi * h;
                self.events += 1;
            } else {
                y = y1;
                t = if last { t1 } else { t + h };
            }
            let grow = if en > 0.0 {
                (0.9 * en.powf(-0.2)).min(5.0)
            } else {
                5.0
            };
            if !last {
                self.h = h * grow;
            }
        }
        y
    }

    /// One mesh period from `y` (`τ` measured in periods), stopping at every knot and at
    /// the `samples` uniform times `k/samples` (recording `δ` there when given).
    pub fn period(&mut self, y: [f64; 2], samples: usize, out: Option<&mut Vec<f64>>) -> [f64; 2] {
        let mut stops: Vec<f64> = self.pair.knots.clone();
        for k in 1..samples {
            stops.push(k as f64 / samples as f64);
        }
        stops.sort_by(f64::total_cmp);
        stops.dedup_by(|a, b| (*a - *b).abs() < 1e-13);
        let mut y = y;
        let mut rec = out;
        if let Some(r) = rec.as_deref_mut() {
            r.push(y[0]);
        }
        for w in stops.windows(2) {
            y = self.segment(w[0], w[1], y);
            if let Some(r) = rec.as_deref_mut() {
                let k = w[1] * samples as f64;
                if (k - k.round()).abs() < 1e-9 && w[1] < 1.0 {
                    r.push(y[0]);
                }
            }
        }
        y
    }
}
