//! An independent time-domain reference for the backlash model, written straight from the
//! equation of motion of docs/model.md §11 and sharing nothing with the harmonic balance
//! but the model's coefficient functions `k_i`, `c_i`, `s_i`, `f0 s_i`, `ε`:
//!
//! - classical fixed-step RK4 in `τ` with `x = (δ, dδ/dτ)`, steps aligned with the
//!   coefficient knots and `M` uniform points per mesh cycle, the contact state frozen in
//!   each step and the switching instants (`d = 0`, `d = −b_l`) located by the Illinois
//!   method on the step length (so the global error stays `O(h⁴)`);
//! - the period map over `ν` mesh cycles, its fixed point by Newton with a
//!   finite-difference Jacobian, the monodromy by central differences of the period map;
//! - the harmonics of `δ` from the `M ν` uniform samples of the period (trapezoid rule,
//!   `O(h²)` because `δ″` jumps).

use gearhbm_core::model::GearModel;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Mode {
    Drive,
    Separated,
    Back,
}

pub struct Reference<'a> {
    pub model: &'a GearModel,
    pub backlash: f64,
    pub damping_always: bool,
    pub t_c: f64,
    /// Uniform steps per mesh cycle.
    pub steps: usize,
    /// Step ends of one mesh cycle: the uniform points and the coefficient knots.
    grid: Vec<f64>,
    /// Index in `grid` of each uniform point `j/M`.
    uniform: Vec<usize>,
}

pub struct Period {
    /// State at the end.
    pub end: [f64; 2],
    /// `δ` at the uniform points `j/M` of each cycle (`M ν` values, from `τ = 0`).
    pub samples: Vec<f64>,
}

impl<'a> Reference<'a> {
    pub fn new(
        model: &'a GearModel,
        backlash: f64,
        damping_always: bool,
        rpm: f64,
        steps: usize,
    ) -> Self {
        let mut grid: Vec<f64> = (0..=steps).map(|j| j as f64 / steps as f64).collect();
        grid.extend(model.knots().iter().copied());
        grid.sort_by(f64::total_cmp);
        grid.dedup_by(|a, b| (*a - *b).abs() < 1e-13);
        let uniform = (0..steps)
            .map(|j| {
                let t = j as f64 / steps as f64;
                grid.iter().position(|g| (g - t).abs() < 1e-13).unwrap()
            })
            .collect();
        Reference {
            model,
            backlash,
            damping_always,
            t_c: model.mesh_period_rpm(rpm),
            steps,
            grid,
            uniform,
        }
    }

    fn eps(&self, tau: f64) -> (f64, f64) {
        match &self.model.static_error {
            None => (0.0, 0.0),
            Some((e, de)) => (e.eval(tau), de.eval(tau)),
        }
    }

    fn mode_of(&self, d: f64) -> Mode {
        if d > 0.0 {
            Mode::Drive
        } else if d > -self.backlash {
            Mode::Separated
        } else {
            Mode::Back
        }
    }

    /// `d²δ/dτ²` with the coefficients read at `tc` (inside the current step).
    fn accel(&self, tc: f64, x: [f64; 2], mode: Mode) -> f64 {
        let m = self.model;
        let (e, de) = self.eps(tc);
        let d = x[0] - e;
        let dd = (x[1] - de) / self.t_c; // dd/dt
        let mut force = 0.0;
        for p in &m.pairs {
            let k = p.k.eval(tc);
            let c = p.c.eval(tc);
            force += match mode {
                Mode::Drive => {
                    let g = 1.0 + p.a * p.s.eval(tc) + m.b * p.f0s.eval(tc);
                    g * (k * d + c * dd)
                }
                Mode::Separated => {
                    if self.damping_always {
                        c * dd
                    } else {
                        0.0
                    }
                }
                Mode::Back => k * (d + self.backlash) + c * dd,
            };
        }
        self.t_c * self.t_c / m.m_e * (m.f_e - force)
    }

    /// One RK4 step of length `h` from `t0` inside the smooth step `[a, b]`.
    fn rk4(&self, a: f64, b: f64, t0: f64, h: f64, x: [f64; 2], mode: Mode) -> [f64; 2] {
        let inside = |t: f64| t.clamp(a + 1e-12 * (b - a), b - 1e-12 * (b - a));
        let f = |t: f64, y: [f64; 2]| [y[1], self.accel(inside(t), y, mode)];
        let k1 = f(t0, x);
        let k2 = f(
            t0 + 0.5 * h,
            [x[0] + 0.5 * h * k1[0], x[1] + 0.5 * h * k1[1]],
        );
        let k3 = f(
            t0 + 0.5 * h,
            [x[0] + 0.5 * h * k2[0], x[1] + 0.5 * h * k2[1]],
        );
        let k4 = f(t0 + h, [x[0] + h * k3[0], x[1] + h * k3[1]]);
        [
            x[0] + h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]),
            x[1] + h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]),
        ]
    }

    fn d_at(&self, tau: f64, x: [f64; 2]) -> f64 {
        x[0] - self.eps(tau).0
    }

    /// Integrates one smooth step `[a, b]`, locating every switch.
    fn step(&self, a: f64, b: f64, mut x: [f64; 2], mut mode: Mode) -> ([f64; 2], Mode) {
        let mut t = a;
        for _ in 0..8 {
            let h = b - t;
            if h <= 0.0 {
                break;
            }
            let y = self.rk4(a, b, t, h, x, mode);
            let d_end = self.d_at(b - 1e-15, y);
            if self.mode_of(d_end) == mode {
                return (y, mode);
            }
            let level = match mode {
                Mode::Drive => 0.0,
                Mode::Back => -self.backlash,
                Mode::Separated => {
                    if d_end > 0.0 {
                        0.0
                    } else {
                        -self.backlash
                    }
                }
            };
            let g = |th: f64| {
                let z = self.rk4(a, b, t, th, x, mode);
                self.d_at(t + th, z) - level
            };
            let (mut lo, mut glo) = (0.0, self.d_at(t, x) - level);
            let (mut hi, mut ghi) = (h, g(h));
            if glo == 0.0 {
                // starting exactly on the level: the frozen mode is already the new one
                mode = if ghi > 0.0 { up(mode) } else { down(mode) };
                continue;
            }
            let mut side = 0;
            for _ in 0..200 {
                let mut c = hi - ghi * (hi - lo) / (ghi - glo);
                if !(c > lo && c < hi) {
                    c = 0.5 * (lo + hi);
                }
                let gc = g(c);
                if gc == 0.0 || hi - lo < 1e-15 {
                    lo = c;
                    hi = c;
                    break;
                }
                if (gc > 0.0) == (glo > 0.0) {
                    lo = c;
                    glo = gc;
                    if side == -1 {
                        ghi *= 0.5;
                    }
                    side = -1;
                } else {
                    hi = c;
                    ghi = gc;
                    if side == 1 {
                        glo *= 0.5;
                    }
                    side = 1;
                }
            }
            let th = 0.5 * (lo + hi);
            x = self.rk4(a, b, t, th, x, mode);
            t += th;
            mode = if level == 0.0 {
                if mode == Mode::Drive {
                    Mode::Separated
                } else {
                    Mode::Drive
                }
            } else if mode == Mode::Back {
                Mode::Separated
            } else {
                Mode::Back
            };
        }
        (x, mode)
    }

    /// Integrates `cycles` mesh cycles from `x0` at `τ = 0`.
    pub fn integrate(&self, x0: [f64; 2], cycles: usize) -> Period {
        let mut x = x0;
        let mut mode = self.mode_of(self.d_at(0.0, x));
        let mut samples = Vec::with_capacity(cycles * self.steps);
        for _ in 0..cycles {
            let mut next_uniform = 0;
            for (i, w) in self.grid.windows(2).enumerate() {
                if next_uniform < self.uniform.len() && self.uniform[next_uniform] == i {
                    samples.push(x[0]);
                    next_uniform += 1;
                }
                let (y, m) = self.step(w[0], w[1], x, mode);
                x = y;
                mode = m;
            }
        }
        Period { end: x, samples }
    }

    /// `P(x0) − x0` over `nu` cycles.
    pub fn map_residual(&self, x0: [f64; 2], nu: usize) -> [f64; 2] {
        let e = self.integrate(x0, nu).end;
        [e[0] - x0[0], e[1] - x0[1]]
    }

    /// The monodromy matrix by central differences of the period map (steps `h_δ`,
    /// `h_v` relative to the state scale).
    pub fn monodromy(&self, x0: [f64; 2], nu: usize) -> [[f64; 2]; 2] {
        let s = x0[0]
            .abs()
            .max(x0[1].abs() / std::f64::consts::TAU)
            .max(1e-12);
        let scale = [s, s * std::f64::consts::TAU];
        let mut m = [[0.0; 2]; 2];
        for j in 0..2 {
            let h = 1e-6 * scale[j];
            let mut xp = x0;
            let mut xm = x0;
            xp[j] += h;
            xm[j] -= h;
            let (ep, em) = (self.integrate(xp, nu).end, self.integrate(xm, nu).end);
            for i in 0..2 {
                m[i][j] = (ep[i] - em[i]) / (2.0 * h);
            }
        }
        m
    }

    /// The periodic orbit over `nu` cycles near `x0` by Newton on `P(x) − x` with a
    /// forward-difference Jacobian; `None` if it does not converge.
    pub fn periodic(&self, mut x: [f64; 2], nu: usize) -> Option<[f64; 2]> {
        for _ in 0..30 {
            let r = self.map_residual(x, nu);
            // one scale for both components (dδ/dτ ≈ 2π δ): a component that happens to
            // be near zero must not ask for an accuracy below the map's round-off
            let s = x[0]
                .abs()
                .max(x[1].abs() / std::f64::consts::TAU)
                .max(1e-12);
            let scale = [s, s * std::f64::consts::TAU];
            let mut j = [[0.0; 2]; 2];
            for c in 0..2 {
                let h = 1e-7 * scale[c];
                let mut xp = x;
                xp[c] += h;
                let rp = self.map_residual(xp, nu);
                for i in 0..2 {
                    j[i][c] = (rp[i] - r[i]) / h;
                }
            }
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            let dx = [
                -(j[1][1] * r[0] - j[0][1] * r[1]) / det,
                -(-j[1][0] * r[0] + j[0][0] * r[1]) / det,
            ];
            x = [x[0] + dx[0], x[1] + dx[1]];
            if dx[0].abs() <= 1e-12 * scale[0] && dx[1].abs() <= 1e-12 * scale[1] {
                return Some(x);
            }
        }
        None
    }

    /// `(A_q, B_q)`, `q = 0..=h`, of `δ` over the period of `nu` cycles from `x0`.
    pub fn harmonics(&self, x0: [f64; 2], nu: usize, h: usize) -> Vec<(f64, f64)> {
        let s = self.integrate(x0, nu).samples;
        let m = s.len() as f64;
        (0..=h)
            .map(|q| {
                let (mut a, mut b) = (0.0, 0.0);
                for (j, v) in s.iter().enumerate() {
                    let x = std::f64::consts::TAU * (q * j) as f64 / m;
                    a += v * x.cos();
                    b += v * x.sin();
                }
                if q == 0 {
                    (a / m, 0.0)
                } else {
                    (2.0 * a / m, 2.0 * b / m)
                }
            })
            .collect()
    }
}

fn up(mode: Mode) -> Mode {
    match mode {
        Mode::Back => Mode::Separated,
        _ => Mode::Drive,
    }
}

fn down(mode: Mode) -> Mode {
    match mode {
        Mode::Drive => Mode::Separated,
        _ => Mode::Back,
    }
}

/// Eigenvalues of a 2 × 2 matrix.
pub fn eig2(m: [[f64; 2]; 2]) -> [(f64, f64); 2] {
    let tr = m[0][0] + m[1][1];
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    let disc = 0.25 * tr * tr - det;
    if disc >= 0.0 {
        let r = disc.sqrt();
        [(0.5 * tr + r, 0.0), (0.5 * tr - r, 0.0)]
    } else {
        let r = (-disc).sqrt();
        [(0.5 * tr, r), (0.5 * tr, -r)]
    }
}

/// The periodic-orbit condition `P(x) − x = 0` of the RK4 period map as a continuation
/// problem in speed, with forward-difference derivatives: `u = (δ(0)/s, dδ/dτ(0)/(2π s))`,
/// `λ = rpm/rpm_1`.
pub struct ShootingProblem<'a> {
    pub model: &'a GearModel,
    pub backlash: f64,
    pub damping_always: bool,
    pub steps: usize,
    pub nu: usize,
    pub scale: f64,
    pub rpm_1: f64,
}

impl ShootingProblem<'_> {
    pub fn state(&self, u: &nalgebra::DVector<f64>) -> [f64; 2] {
        [u[0] * self.scale, u[1] * self.scale * std::f64::consts::TAU]
    }

    pub fn unknowns(&self, x: [f64; 2]) -> nalgebra::DVector<f64> {
        nalgebra::DVector::from_vec(vec![
            x[0] / self.scale,
            x[1] / (self.scale * std::f64::consts::TAU),
        ])
    }

    fn reference(&self, lambda: f64) -> Reference<'_> {
        Reference::new(
            self.model,
            self.backlash,
            self.damping_always,
            lambda * self.rpm_1,
            self.steps,
        )
    }

    fn scaled_residual(
        &self,
        r: &Reference<'_>,
        u: &nalgebra::DVector<f64>,
    ) -> nalgebra::DVector<f64> {
        let e = r.map_residual(self.state(u), self.nu);
        self.unknowns(e)
    }
}

impl gearhbm_core::continuation::ContinuationProblem for ShootingProblem<'_> {
    fn dim(&self) -> usize {
        2
    }

    fn residual(
        &mut self,
        u: &nalgebra::DVector<f64>,
        lambda: f64,
    ) -> gearhbm_core::error::Result<nalgebra::DVector<f64>> {
        Ok(self.scaled_residual(&self.reference(lambda), u))
    }

    fn linearize(
        &mut self,
        u: &nalgebra::DVector<f64>,
        lambda: f64,
    ) -> gearhbm_core::error::Result<gearhbm_core::continuation::Linearization> {
        let r = self.reference(lambda);
        let f = self.scaled_residual(&r, u);
        let h = 1e-7;
        let mut du = nalgebra::DMatrix::zeros(2, 2);
        for j in 0..2 {
            let mut up = u.clone();
            up[j] += h;
            du.set_column(j, &((self.scaled_residual(&r, &up) - &f) / h));
        }
        let rl = self.reference(lambda + h);
        let dlambda = (self.scaled_residual(&rl, u) - &f) / h;
        Ok(gearhbm_core::continuation::Linearization {
            residual: f,
            du,
            dlambda,
        })
    }
}
