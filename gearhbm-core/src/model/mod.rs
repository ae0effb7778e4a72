//! The SDOF gear pair model in the dynamic transmission error (docs/model.md §2–§4):
//! constants, per-pair periodic coefficient functions, and the coefficients `K(τ)`, `C(τ)`.

use alloc::format;
use alloc::vec::Vec;

use crate::error::{Error, Result};
use crate::geometry::{Geometry, PairInput, non_negative, positive};
use crate::limits;
use crate::periodic::PeriodicFn;
use crate::stiffness::{StiffnessInput, pair_stiffness};

/// Everything that defines one gear pair case, SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct GearInput {
    /// Geometry.
    pub pair: PairInput,
    /// Pinion polar inertia `J_p`, kg m².
    pub inertia_pinion: f64,
    /// Gear polar inertia `J_g`, kg m².
    pub inertia_gear: f64,
    /// Pinion driving torque `T̄_p`, N m.
    pub torque_pinion: f64,
    /// Gear resisting torque `T̄_g`, N m; `None` means `u T̄_p`.
    pub torque_gear: Option<f64>,
    /// Sliding friction coefficient `μ`.
    pub friction_coefficient: f64,
    /// Mesh damping ratio `ζ` of `c_i = 2ζ sqrt(k_i m_e)`.
    pub damping_ratio: f64,
    /// Per-pair stiffness.
    pub stiffness: StiffnessInput,
    /// Unloaded static transmission error `ε(τ)`, nodes `(τ_j, ε_j)` in m; continuous.
    pub static_error: Option<(Vec<f64>, Vec<f64>)>,
}

/// The periodic coefficient functions of one tooth pair `i`.
#[derive(Clone, Debug, PartialEq)]
pub struct PairFunctions {
    /// `k_i(τ)`, N/m.
    pub k: PeriodicFn,
    /// `c_i(τ) = 2ζ sqrt(k_i m_e)`, N s/m (Eq. 6a).
    pub c: PeriodicFn,
    /// Sliding direction `s_i(τ) = sgn(p_i − L_AP)` (Eq. 4c).
    pub s: PeriodicFn,
    /// `f0(τ) s_i(τ)`.
    pub f0s: PeriodicFn,
    /// `a_i` of the friction factor `g_i = 1 + s_i (a_i + b f0)`.
    pub a: f64,
}

/// A gear pair ready for any solver: geometry, effective mass and force, and the
/// periodic coefficients of
/// `(m_e/t_c²) δ″ + (1/t_c) C(τ) δ′ + K(τ) δ = F_e + (1/t_c) C ε′ + K ε`.
#[derive(Clone, Debug, PartialEq)]
pub struct GearModel {
    /// The input it was built from.
    pub input: GearInput,
    /// Line-of-action geometry.
    pub geometry: Geometry,
    /// `J_b = J_g r_bp² + J_p r_bg²`, kg² m² (Eq. 1c).
    pub j_b: f64,
    /// Effective mass `m_e = J_p J_g / J_b`, kg (Eq. 3e).
    pub m_e: f64,
    /// Effective force `F_e = (T̄_p J_g r_bp + T̄_g J_p r_bg)/J_b`, N (Eq. 3f).
    pub f_e: f64,
    /// `b = (μ/J_b) λ (J_g r_bp − J_p r_bg)`, speed independent.
    pub b: f64,
    /// Per-pair functions, `i = 0..=S`.
    pub pairs: Vec<PairFunctions>,
    /// `K(τ) = Σ_i k_i g_i`, N/m.
    pub k_total: PeriodicFn,
    /// `C(τ) = Σ_i c_i g_i`, N s/m.
    pub c_total: PeriodicFn,
    /// `ε(τ)` and `ε′(τ) = dε/dτ`, m, when given.
    pub static_error: Option<(PeriodicFn, PeriodicFn)>,
    /// Mean mesh stiffness `k_m = mean(Σ k_i)`, N/m (every speed's range check uses it:
    /// kept, not recomputed from tables of many nodes).
    pub k_m: f64,
    /// `K(τ) ε(τ)` (N) and `C(τ) ε′(τ)` (N s/m · m): the static error's forcing, formed
    /// once here because every exact series and every order needs it.
    pub static_forcing: Option<(PeriodicFn, PeriodicFn)>,
}

impl GearModel {
    /// Builds and checks the model.
    pub fn new(input: &GearInput) -> Result<Self> {
        let g = Geometry::new(&input.pair)?;
        positive("pair.inertia_pinion", input.inertia_pinion)?;
        positive("pair.inertia_gear", input.inertia_gear)?;
        limits::INERTIA.check("pair.inertia_pinion", input.inertia_pinion)?;
        limits::INERTIA.check("pair.inertia_gear", input.inertia_gear)?;
        if input.torque_pinion < 0.0 {
            return Err(Error::invalid(
                "load.torque_pinion",
                "a negative torque (reversed driving flank) is not modelled",
            ));
        }
        positive("load.torque_pinion", input.torque_pinion)?;
        limits::TORQUE.check("load.torque_pinion", input.torque_pinion)?;
        let tg = match input.torque_gear {
            Some(t) => {
                if t < 0.0 {
                    return Err(Error::invalid(
                        "load.torque_gear",
                        "a negative torque (reversed driving flank) is not modelled",
                    ));
                }
                positive("load.torque_gear", t)?;
                limits::TORQUE.check("load.torque_gear", t)?;
                t
            }
            None => g.ratio * input.torque_pinion,
        };
        non_negative("mesh.friction_coefficient", input.friction_coefficient)?;
        non_negative("mesh.damping_ratio", input.damping_ratio)?;
        limits::FRICTION.check("mesh.friction_coefficient", input.friction_coefficient)?;
        limits::DAMPING_RATIO.check("mesh.damping_ratio", input.damping_ratio)?;

        let (jp, jg) = (input.inertia_pinion, input.inertia_gear);
        let (rbp, rbg) = (input.pair.base_radius_pinion, input.pair.base_radius_gear);
        let j_b = jg * rbp * rbp + jp * rbg * rbg;
        let m_e = jp * jg / j_b;
        let f_e = (input.torque_pinion * jg * rbp + tg * jp * rbg) / j_b;
        let mu = input.friction_coefficient;
        let lambda = g.base_pitch;
        let b = mu / j_b * lambda * (jg * rbp - jp * rbg);

        let ks = pair_stiffness(&g, &input.stiffness)?;
        let f0 = PeriodicFn::sawtooth();
        let mut pairs = Vec::with_capacity(ks.len());
        let mut k_total = PeriodicFn::constant(0.0);
        let mut c_total = PeriodicFn::constant(0.0);
        let damping = 2.0 * input.damping_ratio * libm::sqrt(m_e);
        for (i, k) in ks.into_iter().enumerate() {
            let a = mu / j_b
                * (g.l_xa * jg * rbp
                    + g.l_ya * jp * rbg
                    + (g.s - i) as f64 * lambda * (jg * rbp - jp * rbg));
            let s = sliding_sign(&g, i);
            let f0s = f0.mul(&s)?;
            let c = k.sqrt_scaled(damping)?;
            let gi = PeriodicFn::constant(1.0)
                .add(&s.scaled(a))
                .add(&f0s.scaled(b));
            k_total = k_total.add(&k.mul(&gi)?);
            c_total = c_total.add(&c.mul(&gi)?);
            pairs.push(PairFunctions { k, c, s, f0s, a });
        }
        let static_error = match &input.static_error {
            None => None,
            Some((tau, e)) => Some(static_error(tau, e, g.base_pitch)?),
        };
        let static_forcing = match &static_error {
            None => None,
            Some((e, de)) => Some((k_total.mul(e)?, c_total.mul(de)?)),
        };
        let k_m = pairs.iter().map(|p| p.k.mean()).sum();
        Ok(GearModel {
            k_m,
            input: input.clone(),
            geometry: g,
            j_b,
            m_e,
            f_e,
            b,
            pairs,
            k_total,
            c_total,
            static_error,
            static_forcing,
        })
    }

    /// Friction factor `g_i(τ) = 1 + s_i (a_i + b f0)` of pair `i`.
    pub fn friction_factor(&self, i: usize) -> PeriodicFn {
        let p = &self.pairs[i];
        PeriodicFn::constant(1.0)
            .add(&p.s.scaled(p.a))
            .add(&p.f0s.scaled(self.b))
    }

    /// Mesh period `t_c` in s at pinion speed `rpm`.
    pub fn mesh_period_rpm(&self, rpm: f64) -> f64 {
        self.geometry.mesh_period(rpm_to_rad(rpm))
    }

    /// Checks a pinion speed `rpm` for this pair: positive and finite, a pitch-line
    /// velocity `Ω r_bp / cos α_wt` of at most
    /// [`MAX_PITCH_LINE_VELOCITY`](limits::MAX_PITCH_LINE_VELOCITY), and a mesh frequency
    /// of at least [`MIN_MESH_TO_NATURAL`](limits::MIN_MESH_TO_NATURAL) times the natural
    /// frequency `sqrt(k_m/m_e)/2π`. `key` names the speed (a case key or a flag).
    pub fn check_speed(&self, key: &str, rpm: f64) -> Result<()> {
        check_speed(key, rpm)?;
        let g = &self.geometry;
        let pitch_radius = g.input.base_radius_pinion / libm::cos(g.input.pressure_angle);
        let per_rpm = rpm_to_rad(1.0) * pitch_radius;
        let max_rpm = limits::MAX_PITCH_LINE_VELOCITY / per_rpm;
        if rpm > max_rpm {
            return Err(Error::invalid(
                key,
                format!(
                    "{rpm:?} rpm gives a pitch-line velocity of {:.3e} m/s; above {} m/s the rim of a steel gear bursts (hoop stress ρv² = 7.8 GPa), turbo gears run below 200 m/s: the largest speed for this pair is {max_rpm:.6e} rpm",
                    rpm * per_rpm,
                    limits::MAX_PITCH_LINE_VELOCITY
                ),
            ));
        }
        let f_n = libm::sqrt(self.mean_mesh_stiffness() / self.m_e) / core::f64::consts::TAU;
        let mesh_per_rpm = f64::from(g.input.pinion_teeth) / 60.0;
        let min_rpm = limits::MIN_MESH_TO_NATURAL * f_n / mesh_per_rpm;
        if rpm < min_rpm {
            return Err(Error::invalid(
                key,
                format!(
                    "{rpm:?} rpm gives a mesh frequency of {:.3e} Hz, below {:e} of the natural frequency {f_n:.4e} Hz: the response is quasi-static (the loaded static transmission error), and resolving it would take more than 10^4 harmonics; the smallest speed for this case is {min_rpm:.6e} rpm",
                    rpm * mesh_per_rpm,
                    limits::MIN_MESH_TO_NATURAL
                ),
            ));
        }
        Ok(())
    }

    /// Mean mesh stiffness `k_m = mean(Σ k_i)`, N/m.
    pub fn mean_mesh_stiffness(&self) -> f64 {
        self.k_m
    }

    /// `(ε(τ), dε/dτ)` of the static transmission error, m and m per mesh period (zero
    /// without one): the offset of the mesh deflection `d = δ − ε`.
    pub fn static_error_at(&self, tau: f64) -> (f64, f64) {
        self.static_error
            .as_ref()
            .map_or((0.0, 0.0), |(e, de)| (e.eval(tau), de.eval(tau)))
    }

    /// All knots of the coefficients (contact limits, sign switches, table nodes), the
    /// breakpoints where the time integrator must stop.
    pub fn knots(&self) -> Vec<f64> {
        let mut k = crate::periodic::merge_knots(self.k_total.knots(), self.c_total.knots());
        if let Some((e, de)) = &self.static_error {
            k = crate::periodic::merge_knots(&k, e.knots());
            k = crate::periodic::merge_knots(&k, de.knots());
        }
        k
    }
}

/// `s_i(τ)`: −1 before the pitch point, +1 after; switches at `τ_{P,i}` when inside the cycle.
fn sliding_sign(g: &Geometry, i: usize) -> PeriodicFn {
    let tp = g.pitch_crossing(i);
    if tp <= 0.0 {
        PeriodicFn::constant(1.0)
    } else if tp >= 1.0 {
        PeriodicFn::constant(-1.0)
    } else {
        PeriodicFn::step(tp, -1.0, 1.0)
    }
}

/// `ε(τ)` from a continuous periodic table and its derivative.
fn static_error(tau: &[f64], e: &[f64], base_pitch: f64) -> Result<(PeriodicFn, PeriodicFn)> {
    let key = "mesh.static_error";
    crate::periodic::check_table(&format!("{key}.tau"), tau, &format!("{key}.e"), e)?;
    let limit = crate::limits::STATIC_ERROR_PER_PITCH * base_pitch;
    if let Some(j) = e.iter().position(|v| v.abs() > limit) {
        return Err(Error::invalid(
            format!("{key}.e"),
            format!(
                "entry {j} is {:?} m, more than {} of the base pitch ({limit:.3e} m): a static transmission error is of the order of micrometres (a profile error of a tenth of a pitch is no longer a gear tooth)",
                e[j],
                crate::limits::STATIC_ERROR_PER_PITCH
            ),
        ));
    }
    if let Some(w) = tau.windows(2).find(|w| w[0] == w[1]) {
        return Err(Error::invalid(
            format!("{key}.tau"),
            format!(
                "tau = {} is repeated: the static error must be continuous (a jump would put an impulse into its derivative)",
                w[0]
            ),
        ));
    }
    if tau.last() == Some(&1.0) && tau.len() > 1 && e[e.len() - 1] != e[0] {
        return Err(Error::invalid(
            format!("{key}.e"),
            "the value at tau = 1 must equal the value at tau = 0 (the static error is continuous and periodic)",
        ));
    }
    let f = PeriodicFn::from_table(&format!("{key}.tau"), tau, e)?;
    let d = f.derivative()?;
    Ok((f, d))
}

/// `Ω = 2π n / 60`, rad/s.
pub fn rpm_to_rad(rpm: f64) -> f64 {
    rpm * core::f64::consts::TAU / 60.0
}

/// Checks a pinion speed in rpm.
pub fn check_speed(key: &str, rpm: f64) -> Result<()> {
    positive(key, rpm).map_err(|_| {
        Error::invalid(
            key,
            format!("the speed must be a positive finite number of rpm, got {rpm}"),
        )
    })
}

#[cfg(test)]
pub(crate) mod tests;
