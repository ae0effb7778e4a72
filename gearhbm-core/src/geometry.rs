//! Spur gear pair geometry along the line of action (docs/model.md §1).

use alloc::format;

use crate::error::{Error, Result};

/// Relative tolerance on the consistency of base pitches and centre distance.
pub const CONSISTENCY_TOLERANCE: f64 = 1e-6;

/// What a user gives of the pair's geometry (SI units, angles in radians).
#[derive(Clone, Debug, PartialEq)]
pub struct PairInput {
    /// Teeth of the pinion `z_p`.
    pub pinion_teeth: u32,
    /// Teeth of the gear `z_g`.
    pub gear_teeth: u32,
    /// Base radius of the pinion `r_bp`, m.
    pub base_radius_pinion: f64,
    /// Base radius of the gear `r_bg`, m.
    pub base_radius_gear: f64,
    /// Outside (tip) radius of the pinion `r_ap`, m.
    pub outside_radius_pinion: f64,
    /// Outside (tip) radius of the gear `r_ag`, m.
    pub outside_radius_gear: f64,
    /// Centre distance `l`, m.
    pub center_distance: f64,
    /// Transverse operating pressure angle `α_wt`, rad.
    pub pressure_angle: f64,
}

/// The pair's line of action: the points X (pinion base tangency), A (start of contact,
/// gear tip), P (pitch point), C, D (end of contact, pinion tip), Y (gear base tangency),
/// all lengths in m (docs/model.md §1, Eq. 2 with the sign of 2b corrected).
#[derive(Clone, Debug, PartialEq)]
pub struct Geometry {
    /// The inputs.
    pub input: PairInput,
    /// Gear ratio `u = z_g / z_p`.
    pub ratio: f64,
    /// Base pitch `λ = 2π r_bp / z_p`, m.
    pub base_pitch: f64,
    /// `L_XY = l sin α_wt`, m.
    pub l_xy: f64,
    /// `L_YA = sqrt(r_ag² − r_bg²)`, m.
    pub l_ya: f64,
    /// `L_XD = sqrt(r_ap² − r_bp²)`, m.
    pub l_xd: f64,
    /// `L_XA = L_XY − L_YA`, m.
    pub l_xa: f64,
    /// `L_YC = L_YA − λ`, m.
    pub l_yc: f64,
    /// `L_AP = L_YA − u L_XY / (u + 1)`, m.
    pub l_ap: f64,
    /// Contact ratio `σ = (L_XD − L_XA)/λ`.
    pub contact_ratio: f64,
    /// `S = floor(σ)`: pairs `0..=S` share the mesh cycle.
    pub s: usize,
    /// Pitch point in base pitches from A, `τ_P = L_AP / λ`.
    pub pitch_point: f64,
}

impl Geometry {
    /// Derives and checks the line-of-action geometry; refuses a pair whose contact ratio
    /// is below 1, whose base pitches or centre distance disagree, with `r_a ≤ r_b`,
    /// interference, or the pitch point outside the path of contact.
    pub fn new(p: &PairInput) -> Result<Self> {
        if p.pinion_teeth == 0 {
            return Err(Error::invalid("pair.pinion_teeth", "must be positive"));
        }
        if p.gear_teeth == 0 {
            return Err(Error::invalid("pair.gear_teeth", "must be positive"));
        }
        for (key, z) in [
            ("pair.pinion_teeth", p.pinion_teeth),
            ("pair.gear_teeth", p.gear_teeth),
        ] {
            if z > crate::limits::TEETH_MAX {
                return Err(Error::invalid(
                    key,
                    format!(
                        "{z} teeth: the limit is {} (the largest gears have a few hundred)",
                        crate::limits::TEETH_MAX
                    ),
                ));
            }
        }
        for (key, v) in [
            ("pair.base_radius_pinion", p.base_radius_pinion),
            ("pair.base_radius_gear", p.base_radius_gear),
            ("pair.outside_radius_pinion", p.outside_radius_pinion),
            ("pair.outside_radius_gear", p.outside_radius_gear),
            ("pair.center_distance", p.center_distance),
        ] {
            positive(key, v)?;
            crate::limits::LENGTH.check(key, v)?;
        }
        let alpha = p.pressure_angle;
        if !(alpha.is_finite() && alpha > 0.0 && alpha < core::f64::consts::FRAC_PI_2) {
            return Err(Error::invalid(
                "pair.pressure_angle_deg",
                format!(
                    "must lie strictly between 0 and 90 degrees, got {}",
                    shown_degrees(alpha)
                ),
            ));
        }
        if p.outside_radius_pinion <= p.base_radius_pinion {
            return Err(Error::invalid(
                "pair.outside_radius_pinion",
                format!(
                    "the outside radius ({}) must exceed the base radius ({})",
                    p.outside_radius_pinion, p.base_radius_pinion
                ),
            ));
        }
        if p.outside_radius_gear <= p.base_radius_gear {
            return Err(Error::invalid(
                "pair.outside_radius_gear",
                format!(
                    "the outside radius ({}) must exceed the base radius ({})",
                    p.outside_radius_gear, p.base_radius_gear
                ),
            ));
        }
        let zp = f64::from(p.pinion_teeth);
        let zg = f64::from(p.gear_teeth);
        let lambda = core::f64::consts::TAU * p.base_radius_pinion / zp;
        let lambda_g = core::f64::consts::TAU * p.base_radius_gear / zg;
        if (lambda - lambda_g).abs() > CONSISTENCY_TOLERANCE * lambda {
            return Err(Error::invalid(
                "pair.base_radius_gear",
                format!(
                    "base pitches differ: 2π r_bp/z_p = {lambda:.9e} m but 2π r_bg/z_g = {lambda_g:.9e} m"
                ),
            ));
        }
        let lcos = p.center_distance * libm::cos(alpha);
        let rsum = p.base_radius_pinion + p.base_radius_gear;
        if (rsum - lcos).abs() > CONSISTENCY_TOLERANCE * lcos {
            return Err(Error::invalid(
                "pair.center_distance",
                format!(
                    "r_bp + r_bg = {rsum:.9e} m must equal l cos(α_wt) = {lcos:.9e} m (check center_distance and pressure_angle_deg)"
                ),
            ));
        }
        let u = zg / zp;
        let l_xy = p.center_distance * libm::sin(alpha);
        let l_ya = sqrt_diff(p.outside_radius_gear, p.base_radius_gear);
        let l_xd = sqrt_diff(p.outside_radius_pinion, p.base_radius_pinion);
        let l_xa = l_xy - l_ya;
        if l_xa < 0.0 {
            return Err(Error::invalid(
                "pair.outside_radius_gear",
                format!(
                    "interference: contact would start beyond the pinion's base tangency point (L_XA = {l_xa:.6e} m < 0)"
                ),
            ));
        }
        if l_xd > l_xy {
            return Err(Error::invalid(
                "pair.outside_radius_pinion",
                format!(
                    "interference: contact would end beyond the gear's base tangency point (L_XD = {l_xd:.6e} m > L_XY = {l_xy:.6e} m)"
                ),
            ));
        }
        let sigma = (l_xd - l_xa) / lambda;
        if sigma.is_nan() || sigma < 1.0 {
            return Err(Error::invalid(
                "pair",
                if sigma > 0.0 {
                    format!("contact ratio {sigma:.6} is below 1: contact is lost between pairs")
                } else {
                    // L_XD <= L_XA: the tip circles do not overlap on the line of action
                    format!(
                        "no path of contact: the tip circles do not overlap on the line of action (L_XD = {l_xd:.6e} m <= L_XA = {l_xa:.6e} m; contact ratio {sigma:.6}): the outside radii are too small"
                    )
                },
            ));
        }
        let l_ap = l_ya - u * l_xy / (u + 1.0);
        let tau_p = l_ap / lambda;
        if !(0.0..=sigma).contains(&tau_p) {
            return Err(Error::invalid(
                "pair",
                format!(
                    "the pitch point ({tau_p:.6} base pitches from the start of contact) lies outside the path of contact [0, {sigma:.6}]"
                ),
            ));
        }
        Ok(Geometry {
            input: p.clone(),
            ratio: u,
            base_pitch: lambda,
            l_xy,
            l_ya,
            l_xd,
            l_xa,
            l_yc: l_ya - lambda,
            l_ap,
            contact_ratio: sigma,
            s: libm::floor(sigma) as usize,
            pitch_point: tau_p,
        })
    }

    /// Number of tooth pairs in a mesh cycle, `S + 1`.
    pub fn pairs(&self) -> usize {
        self.s + 1
    }

    /// Mesh period `t_c = 2π / (z_p Ω̄_p)` in s for the pinion speed `omega` in rad/s.
    pub fn mesh_period(&self, omega: f64) -> f64 {
        core::f64::consts::TAU / (f64::from(self.input.pinion_teeth) * omega)
    }

    /// Roll position of pair `i` in base pitches from A, `p_i/λ = f0(τ) + S − i`.
    pub fn roll(&self, i: usize, tau: f64) -> f64 {
        crate::periodic::wrap(tau) + self.s as f64 - i as f64
    }

    /// End of pair `i`'s contact within the cycle, `min(1, σ − (S − i))` in `τ`.
    pub fn contact_end(&self, i: usize) -> f64 {
        (self.contact_ratio - (self.s - i) as f64).min(1.0)
    }

    /// Where the sliding sign of pair `i` switches, `τ_{P,i} = τ_P − (S − i)`.
    pub fn pitch_crossing(&self, i: usize) -> f64 {
        self.pitch_point - (self.s - i) as f64
    }

    /// Pinion friction moment arm `X_pi = L_XA + p_i` (Eq. 1e), m.
    pub fn arm_pinion(&self, i: usize, tau: f64) -> f64 {
        self.l_xa + self.base_pitch * self.roll(i, tau)
    }

    /// Gear friction moment arm `X_gi = L_YA − p_i` (Eq. 1f generalised), m.
    pub fn arm_gear(&self, i: usize, tau: f64) -> f64 {
        self.l_ya - self.base_pitch * self.roll(i, tau)
    }
}

fn sqrt_diff(a: f64, b: f64) -> f64 {
    libm::sqrt((a - b) * (a + b))
}

/// Refuses a value that is not finite and positive.
pub(crate) fn positive(key: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            key,
            format!("must be a positive finite number, got {v:?}"),
        ))
    }
}

/// Refuses a value that is not finite and non-negative.
pub(crate) fn non_negative(key: &str, v: f64) -> Result<()> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            key,
            format!("must be a non-negative finite number, got {v:?}"),
        ))
    }
}

/// An angle of the input (rad) in degrees as a message shows it: rounded to 1e-9 degree,
/// so that the 60 a case file gave is echoed as 60, not as the 59.99999999999999 the
/// round trip through radians makes of it.
pub(crate) fn shown_degrees(rad: f64) -> f64 {
    libm::round(rad.to_degrees() * 1e9) / 1e9
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use alloc::string::ToString;

    pub(crate) fn nasa() -> PairInput {
        PairInput {
            pinion_teeth: 28,
            gear_teeth: 28,
            base_radius_pinion: 0.04176934,
            base_radius_gear: 0.04176934,
            outside_radius_pinion: 0.047625,
            outside_radius_gear: 0.047625,
            center_distance: 0.0889,
            pressure_angle: 20f64.to_radians(),
        }
    }

    /// Contact ratio and pitch point against the independent values in
    /// `shared/cases/nasa-like.expected.json` (10 significant digits).
    #[test]
    fn nasa_like_line_of_action() {
        let g = Geometry::new(&nasa()).unwrap();
        assert!((g.contact_ratio - 1.638002916).abs() < 1e-8);
        assert!((g.pitch_point - 0.8190014582).abs() < 1e-9);
        assert_eq!(g.s, 1);
        // identical gears: P is the middle of AD
        assert!((g.pitch_point - 0.5 * g.contact_ratio).abs() < 1e-12);
        // X, A, P, D, Y ordering
        assert!(g.l_xa > 0.0 && g.l_xa + g.l_ap < g.l_xd && g.l_xd < g.l_xy);
    }

    #[test]
    fn refusals_name_the_key() {
        // one change of the NASA pair each, and what its refusal must name
        type Change = fn(&mut PairInput);
        let cases: [(Change, &str); 6] = [
            (|p| p.outside_radius_gear = 0.04, "outside_radius_gear"),
            (|p| p.base_radius_gear *= 1.001, "base pitches"),
            (|p| p.center_distance = 0.0891, "center_distance"),
            // contact ratio about 0.49
            (
                |p| (p.outside_radius_pinion, p.outside_radius_gear) = (0.0453, 0.0453),
                "contact ratio 0.4",
            ),
            // the formula's contact ratio is -1.06: no path of contact
            (
                |p| (p.outside_radius_pinion, p.outside_radius_gear) = (0.0430, 0.0430),
                "no path of contact",
            ),
            (|p| p.outside_radius_pinion = 0.06, "interference"),
        ];
        for (change, expected) in cases {
            let mut p = nasa();
            change(&mut p);
            let message = Geometry::new(&p).unwrap_err().to_string();
            assert!(message.contains(expected), "{expected}: {message}");
        }
    }
}
