//! The 6DOF gear pair on its bearings (docs/model.md §9) as a periodic linear system for
//! the shooting machinery of [`crate::time`], the numerical check of the one-way coupling
//! of section 8.
//!
//! Coordinates `q = (δ_t, x_p, x_g, y_p, y_g)` in m, with `δ_t = r_bp θ_p − r_bg θ_g` (the
//! rigid-body rotation drops out: the paper's "5DOF"), the composite DTE
//! `δ_c = δ_t + x_p − x_g`, and per pair `N_i = k_i (δ_c − ε) + c_i (δ̇_c − ε̇)`,
//! `F_fi = μ s_i N_i`:
//!
//! ```text
//! m_e δ̈_t = F_e − Σ_i g_i N_i
//! m_p ẍ_p + c_px ẋ_p + K_px x_p = −Σ N_i        m_g ẍ_g + c_gx ẋ_g + K_gx x_g = +Σ N_i
//! m_p ÿ_p + c_py ẏ_p + K_py y_p = +Σ F_fi       m_g ÿ_g + c_gy ẏ_g + K_gy y_g = −Σ F_fi
//! ```
//!
//! with `g_i = 1 + μ s_i (X_pi J_g r_bp + X_gi J_p r_bg)/J_b` (the friction moment arms of
//! both gears, divided through as in section 3) and `c = 2ζ_B sqrt(K m)`. The state is
//! `x = (q, q′)` (10 entries) in `τ = t/t_c`, `′ = d/dτ`, so `q̇ = q′/t_c`.
//!
//! `y` never feeds back into the mesh; `x` does, through `δ_c`. With `x = y = 0` this is the
//! SDOF equation of section 3.

use alloc::sync::Arc;
use alloc::vec::Vec;
use nalgebra::{DMatrix, DVector};

use crate::bearings::{BearingMotion, Bearings};
use crate::contact::ContactSummary;
use crate::error::{Error, Result};
use crate::hbm::Method;
use crate::model::GearModel;
use crate::series::Series;
use crate::solution::{Solution, Stability};
use crate::time::{
    Harmonics, OrbitNodes, Output, PeriodicLinearSystem, ShootingOptions, Watch,
    periodic_steady_state_recorded,
};

/// State indices of the 6DOF system: displacements, then their τ-derivatives at `+5`.
pub mod state {
    /// `δ_t = r_bp θ_p − r_bg θ_g`, m.
    pub const DELTA_T: usize = 0;
    /// Pinion LOA displacement `x_p`, m.
    pub const XP: usize = 1;
    /// Gear LOA displacement `x_g`, m.
    pub const XG: usize = 2;
    /// Pinion OLOA displacement `y_p`, m.
    pub const YP: usize = 3;
    /// Gear OLOA displacement `y_g`, m.
    pub const YG: usize = 4;
    /// Offset of the velocities `d/dτ`.
    pub const VEL: usize = 5;
}

/// `x′ = A(τ) x + f(τ)` of the 6DOF model at mesh period `t_c` (s).
pub struct SixDofSystem<'a> {
    model: &'a GearModel,
    bearings: &'a Bearings,
    t_c: f64,
    knots: Vec<f64>,
}

impl<'a> SixDofSystem<'a> {
    /// The system at mesh period `t_c` (s).
    pub fn new(model: &'a GearModel, bearings: &'a Bearings, t_c: f64) -> Self {
        SixDofSystem {
            model,
            bearings,
            t_c,
            knots: model.knots(),
        }
    }
}

/// Viscous bearing damping `c = 2ζ sqrt(K m)`, N s/m.
fn damping(k: f64, m: f64, zeta: f64) -> f64 {
    2.0 * zeta * libm::sqrt(k * m)
}

impl PeriodicLinearSystem for SixDofSystem<'_> {
    fn dim(&self) -> usize {
        10
    }

    fn breakpoints(&self) -> Vec<f64> {
        self.knots[1..self.knots.len() - 1].to_vec()
    }

    fn eval(&self, tau: f64, a: &mut DMatrix<f64>, f: &mut DVector<f64>) {
        use state::*;
        let m = self.model;
        let b = self.bearings;
        let t_c = self.t_c;
        let mu = m.input.friction_coefficient;
        // Σ k_i, Σ c_i (normal load), Σ s_i k_i, Σ s_i c_i (friction), Σ g_i k_i, Σ g_i c_i
        let (mut kn, mut cn, mut ks, mut cs) = (0.0, 0.0, 0.0, 0.0);
        for p in &m.pairs {
            let (k, c, s) = (p.k.eval(tau), p.c.eval(tau), p.s.eval(tau));
            kn += k;
            cn += c;
            ks += s * k;
            cs += s * c;
        }
        let (kg, cg) = (m.k_total.eval(tau), m.c_total.eval(tau));
        let (e, de) = match &m.static_error {
            Some((e, de)) => (e.eval(tau), de.eval(tau)),
            None => (0.0, 0.0),
        };
        a.fill(0.0);
        f.fill(0.0);
        for i in 0..5 {
            a[(i, VEL + i)] = 1.0;
        }
        // δ_c = vᵀ q with v = (1, 1, −1, 0, 0); δ_c′ likewise on the velocities.
        let v = [(DELTA_T, 1.0), (XP, 1.0), (XG, -1.0)];
        // Row r gets −(t_c²/mass)·[k (δ_c − ε) + (c/t_c)(δ_c′ − ε′)] scaled by `sign`.
        let mut mesh = |row: usize, scale: f64, k: f64, c: f64| {
            for &(j, w) in &v {
                a[(row, j)] -= scale * k * w;
                a[(row, VEL + j)] -= scale * c / t_c * w;
            }
            f[row] += scale * (k * e + c / t_c * de);
        };
        let se = t_c * t_c / m.m_e;
        let sp = t_c * t_c / b.mass_pinion;
        let sg = t_c * t_c / b.mass_gear;
        // m_e δ̈_t = F_e − Σ g_i N_i
        mesh(VEL + DELTA_T, se, kg, cg);
        // m_p ẍ_p = −Σ N_i …, m_g ẍ_g = +Σ N_i …
        mesh(VEL + XP, sp, kn, cn);
        mesh(VEL + XG, -sg, kn, cn);
        // m_p ÿ_p = +μ Σ s_i N_i …, m_g ÿ_g = −μ Σ s_i N_i …
        mesh(VEL + YP, -sp, mu * ks, mu * cs);
        mesh(VEL + YG, sg, mu * ks, mu * cs);
        f[VEL + DELTA_T] += se * m.f_e;
        // bearing springs and dampers
        let (mp, mg) = (b.mass_pinion, b.mass_gear);
        let (zp, zg) = (b.damping_ratio_pinion, b.damping_ratio_gear);
        for (j, k, s, c) in [
            (
                XP,
                b.stiffness_x_pinion,
                sp,
                damping(b.stiffness_x_pinion, mp, zp),
            ),
            (
                XG,
                b.stiffness_x_gear,
                sg,
                damping(b.stiffness_x_gear, mg, zg),
            ),
            (
                YP,
                b.stiffness_y_pinion,
                sp,
                damping(b.stiffness_y_pinion, mp, zp),
            ),
            (
                YG,
                b.stiffness_y_gear,
                sg,
                damping(b.stiffness_y_gear, mg, zg),
            ),
        ] {
            a[(VEL + j, j)] -= s * k;
            a[(VEL + j, VEL + j)] -= s * c / t_c;
        }
    }

    fn sqrt_ends(&self, segment: usize) -> (bool, bool) {
        let (t0, t1) = (self.knots[segment], self.knots[segment + 1]);
        self.model.c_total.sqrt_zero_ends(t0, t1)
    }
}

/// The periodic steady state of the 6DOF model at one speed, harmonics of the mesh
/// frequency `1/t_c` (the same shapes as the one-way outputs of section 8).
#[derive(Clone, Debug, PartialEq)]
pub struct SixDofResponse {
    /// Pinion speed, rpm.
    pub speed_rpm: f64,
    /// Mesh period `t_c`, s.
    pub mesh_period: f64,
    /// Order `N` of the DTE harmonics.
    pub order: usize,
    /// Composite DTE `δ_c = δ_t + x_p − x_g`, m, `N` harmonics: what the SDOF `δ`
    /// approximates.
    pub dte_composite: Series,
    /// Rotational DTE `δ_t = r_bp θ_p − r_bg θ_g`, m, `N` harmonics.
    pub dte_rotational: Series,
    /// Bearing displacements, m: `x_p, x_g` to `2N`, `y_p, y_g` to `3N` harmonics.
    pub motion: BearingMotion,
    /// Floquet multipliers of the 10-state monodromy matrix.
    pub stability: Stability,
    /// Contact metrics of the orbit's mesh deflection `d = δ_c − ε` (linear model), taken
    /// on the orbit rather than on its `N` harmonics
    /// ([`crate::time::periodic_steady_state_watched`]).
    pub contact: ContactSummary,
    /// The orbit at the integrator's nodes, `δ_c` and `δ_c′ = dδ_c/dτ` (m), on which the
    /// mesh loads and friction forces are integrated ([`crate::loads::forces_on_orbit`];
    /// [`Solution::orbit`]).
    pub orbit: Arc<OrbitNodes>,
}

impl SixDofResponse {
    /// As a [`Solution`] of method `time` whose `dte` is the composite `δ_c` (what the
    /// SDOF `δ` stands for), with the Floquet stability of the 6DOF model.
    pub fn solution(&self) -> Solution {
        Solution {
            speed_rpm: self.speed_rpm,
            mesh_period: self.mesh_period,
            method: Method::Time,
            variant: None,
            order: self.order,
            subharmonic: 1,
            dte: self.dte_composite.clone(),
            error_estimate: None,
            converged: None,
            stability: Some(self.stability.clone()),
            orbit: Some(self.orbit.clone()),
        }
    }
}

fn to_series(h: &Harmonics, n: usize) -> Series {
    let mut s = Series::zeros(n);
    s.mean = h.mean();
    for q in 1..=n.min(h.order()) {
        s.cos[q - 1] = h.a[q];
        s.sin[q - 1] = h.b[q];
    }
    s
}

/// Periodic steady state of the 6DOF model at pinion speed `rpm` by shooting over one mesh
/// period (docs/model.md §7 and §9), with DTE order `order ≥ 1`; `opts.harmonics` is
/// overridden by `3·order`.
pub fn solve_sixdof(
    model: &GearModel,
    bearings: &Bearings,
    rpm: f64,
    order: usize,
    opts: &ShootingOptions,
) -> Result<SixDofResponse> {
    use state::*;
    model.check_speed("speed_rpm", rpm)?;
    if order == 0 {
        return Err(Error::invalid("solver.order", "must be at least 1"));
    }
    bearings.validate()?;
    let t_c = model.mesh_period_rpm(rpm);
    let sys = SixDofSystem::new(model, bearings, t_c);
    let mut o = opts.clone();
    o.harmonics = 3 * order;
    let mut wc = alloc::vec![0.0; 10];
    wc[DELTA_T] = 1.0;
    wc[XP] = 1.0;
    wc[XG] = -1.0;
    let outs = [
        Output::Linear(wc),
        Output::State(DELTA_T),
        Output::State(XP),
        Output::State(XG),
        Output::State(YP),
        Output::State(YG),
    ];
    let offset = |tau: f64| model.static_error_at(tau);
    // output 0 is δ_c, the deflection the mesh force acts on
    let watch = Watch {
        output: 0,
        offset: &offset,
    };
    let mut vc = alloc::vec![0.0; 10];
    vc[VEL + DELTA_T] = 1.0;
    vc[VEL + XP] = 1.0;
    vc[VEL + XG] = -1.0;
    let recorded = [Output::Linear(vc)];
    let (sol, watched, nodes) = periodic_steady_state_recorded(&sys, &o, &outs, &recorded, &watch)?;
    // δ_c (output 0) and δ_c′ (the recorded one, after the six)
    let nodes = nodes.select(&[0, outs.len()]);
    let h = &sol.harmonics;
    Ok(SixDofResponse {
        speed_rpm: rpm,
        mesh_period: t_c,
        order,
        dte_composite: to_series(&h[0], order),
        dte_rotational: to_series(&h[1], order),
        motion: BearingMotion {
            xp: to_series(&h[2], 2 * order),
            xg: to_series(&h[3], 2 * order),
            yp: to_series(&h[4], 3 * order),
            yg: to_series(&h[5], 3 * order),
        },
        stability: Stability::linear(sol.multipliers().to_vec(), sol.max_multiplier()),
        contact: ContactSummary::of_linear_orbit(watched.min.value, watched.nonpositive_fraction),
        orbit: Arc::new(nodes),
    })
}
