//! Mesh stiffness from gear geometry: the potential-energy model of a tooth pair along the
//! path of contact, tip relief, and static load sharing into the paper's effective
//! per-pair stiffness `k_i(τ) = N_s,i / (r_b θ_s,i)` (He, Rook & Singh 2008, below Eq. 1).
//!
//! Single-pair compliance at roll position `ρ` (base pitches from A), both teeth:
//!
//! ```text
//! 1/k_pair(ρ) = 1/k_h + Σ_{pinion, gear} (1/k_b + 1/k_s + 1/k_a + 1/k_f)
//! ```
//!
//! Hertz `k_h` (Yang & Lin 1987, [`hertz`]), bending `k_b`, shear `k_s`, axial `k_a`
//! (Yang & Lin 1987; Tian 2004; Chen & Shao 2011, [`energy`]) with the straight transition
//! below the base circle (Chen & Shao 2011, [`tooth`]) and the fillet foundation `k_f`
//! (Sainsot, Velex & Duverger 2004, [`foundation`]). Tip relief ([`relief`]) separates the
//! flanks; the static load sharing ([`sharing`]) gives each pair's load, the composite
//! deflection (the loaded static transmission error) and `k_i^eff = N_i / δ`.
//!
//! Not modelled: finite-element effects beyond the fitted foundation formula, the
//! trochoidal fillet shape, misalignment and lead modification, tooth-to-tooth coupling
//! through the rim, nonlinear Hertzian contact, friction in the static problem.

pub mod energy;
pub mod foundation;
pub mod hertz;
pub mod iso;
pub mod relief;
pub mod sharing;
pub mod tooth;

use alloc::format;
use alloc::vec;
use alloc::vec::Vec;
use libm::{cos, tan};

use crate::error::{Error, Result};
use crate::geometry::{Geometry, PairInput, positive};
use crate::stiffness::StiffnessInput;
use energy::{INVOLUTE_POINTS, Rule, ToothCompliance, tooth_compliance};
use relief::{Relief, TipRelief};
use tooth::{Tooth, inv, inv_inverse};

/// Default number of `τ` intervals of the generated mesh tables.
///
/// `k_pair(ρ)` is analytic between the contact limits, so piecewise-linear interpolation
/// errs by at most `h² max|k″|/8` with `h = 1/512` of a base pitch: for the NASA-like pair
/// the worst midpoint error is 6e-7 of `k` (measured in the tests), far below the model's
/// own accuracy. The jumps at the contact limits and the kinks where a relieved pair
/// starts or stops carrying load are placed exactly, so they cost nothing.
pub const DEFAULT_NODES: usize = 512;

/// One gear's blank: teeth, shift, optional tip and root radii, bore, relief.
#[derive(Clone, Debug, PartialEq)]
pub struct GearBlank {
    /// Teeth `z`.
    pub teeth: u32,
    /// Profile shift coefficient `x`.
    pub shift: f64,
    /// Tip radius `r_a`, m (default `m (z/2 + h_a* + x)`).
    pub tip_radius: Option<f64>,
    /// Root radius `r_f`, m (default `m (z/2 − h_f* + x)`).
    pub root_radius: Option<f64>,
    /// Bore (hub inner) radius, m.
    pub bore_radius: f64,
    /// Tip relief.
    pub relief: Option<TipRelief>,
}

/// Everything the geometry stiffness kind needs (SI units, angles in rad).
#[derive(Clone, Debug, PartialEq)]
pub struct GeometryInput {
    /// Module `m`, m.
    pub module: f64,
    /// Reference (generating rack) pressure angle `α_0`, rad.
    pub pressure_angle: f64,
    /// Addendum coefficient `h_a*`.
    pub addendum: f64,
    /// Dedendum coefficient `h_f*`.
    pub dedendum: f64,
    /// Face width `L`, m.
    pub face_width: f64,
    /// Young's modulus `E`, Pa.
    pub youngs_modulus: f64,
    /// Poisson's ratio `ν`.
    pub poisson_ratio: f64,
    /// Pinion.
    pub pinion: GearBlank,
    /// Gear.
    pub gear: GearBlank,
    /// `τ` intervals of the generated tables.
    pub nodes: usize,
}

const KEY: &str = "mesh.stiffness";

fn key(k: &str) -> alloc::string::String {
    format!("{KEY}.{k}")
}

impl GeometryInput {
    /// Reference radius `r = m z / 2` of a blank.
    fn reference_radius(&self, b: &GearBlank) -> f64 {
        0.5 * self.module * f64::from(b.teeth)
    }

    /// Tip radius (given, or `r + m (h_a* + x)`).
    pub fn tip_radius(&self, b: &GearBlank) -> f64 {
        b.tip_radius
            .unwrap_or(self.reference_radius(b) + self.module * (self.addendum + b.shift))
    }

    /// Root radius (given, or `r − m (h_f* − x)`).
    pub fn root_radius(&self, b: &GearBlank) -> f64 {
        b.root_radius
            .unwrap_or(self.reference_radius(b) - self.module * (self.dedendum - b.shift))
    }

    /// Operating pressure angle for zero backlash,
    /// `inv α_w = inv α_0 + 2 tan α_0 (x_1 + x_2)/(z_1 + z_2)` (ISO 21771:2007).
    pub fn operating_pressure_angle(&self) -> f64 {
        let zs = f64::from(self.pinion.teeth) + f64::from(self.gear.teeth);
        let v = inv(self.pressure_angle)
            + 2.0 * tan(self.pressure_angle) * (self.pinion.shift + self.gear.shift) / zs;
        inv_inverse(v)
    }

    /// Checks the values that are not checked by [`Geometry::new`].
    pub fn validate(&self) -> Result<()> {
        positive(&key("module"), self.module)?;
        let a = self.pressure_angle;
        if !(a.is_finite() && a > 0.0 && a < 1.0) {
            return Err(Error::invalid(
                key("pressure_angle_deg"),
                format!(
                    "must lie between 0 and 57 degrees, got {}",
                    crate::geometry::shown_degrees(a)
                ),
            ));
        }
        positive(&key("addendum_coefficient"), self.addendum)?;
        positive(&key("dedendum_coefficient"), self.dedendum)?;
        positive(&key("face_width"), self.face_width)?;
        positive(&key("youngs_modulus"), self.youngs_modulus)?;
        crate::limits::LENGTH.check(&key("module"), self.module)?;
        crate::limits::LENGTH.check(&key("face_width"), self.face_width)?;
        crate::limits::Range {
            lo: 1e6,
            hi: 1e13,
            unit: "Pa",
            why: "gear materials range from elastomers (about 1e7 Pa) over plastics (1e9 Pa) and steel (2.1e11 Pa) to diamond (1.2e12 Pa)",
        }
        .check(&key("youngs_modulus"), self.youngs_modulus)?;
        let nu = self.poisson_ratio;
        if !(nu.is_finite() && (0.0..0.5).contains(&nu)) {
            return Err(Error::invalid(
                key("poisson_ratio"),
                format!("must lie in [0, 0.5), got {nu}"),
            ));
        }
        if self.nodes < 16 {
            return Err(Error::invalid(
                key("nodes"),
                format!("needs at least 16 intervals, got {}", self.nodes),
            ));
        }
        crate::limits::check_nodes(&key("nodes"), self.nodes)?;
        for (name, b) in [("pinion", &self.pinion), ("gear", &self.gear)] {
            if !(b.shift.is_finite() && b.shift.abs() < 2.0) {
                return Err(Error::invalid(
                    key(&format!("shift_{name}")),
                    format!(
                        "must be a finite profile shift coefficient in (-2, 2), got {}",
                        b.shift
                    ),
                ));
            }
            let ra = self.tip_radius(b);
            let rf = self.root_radius(b);
            positive(&key(&format!("tip_radius_{name}")), ra)?;
            positive(&key(&format!("root_radius_{name}")), rf)?;
            if rf >= ra {
                return Err(Error::invalid(
                    key(&format!("root_radius_{name}")),
                    format!("the root radius {rf} m must be below the tip radius {ra} m"),
                ));
            }
            positive(&key(&format!("bore_radius_{name}")), b.bore_radius)?;
            if b.bore_radius >= rf {
                return Err(Error::invalid(
                    key(&format!("bore_radius_{name}")),
                    format!(
                        "the bore radius {} m must be below the root radius {rf} m",
                        b.bore_radius
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The pair geometry this blank geometry implies: base radii `m z cos α_0 / 2`, tip
    /// radii, centre distance `m (z_1 + z_2) cos α_0 / (2 cos α_w)` and the operating
    /// pressure angle `α_w`.
    pub fn pair_input(&self) -> Result<PairInput> {
        self.validate()?;
        let c0 = cos(self.pressure_angle);
        let aw = self.operating_pressure_angle();
        let rp = self.reference_radius(&self.pinion);
        let rg = self.reference_radius(&self.gear);
        Ok(PairInput {
            pinion_teeth: self.pinion.teeth,
            gear_teeth: self.gear.teeth,
            base_radius_pinion: rp * c0,
            base_radius_gear: rg * c0,
            outside_radius_pinion: self.tip_radius(&self.pinion),
            outside_radius_gear: self.tip_radius(&self.gear),
            center_distance: (rp + rg) * c0 / cos(aw),
            pressure_angle: aw,
        })
    }

    /// Builds the (load independent) compliance model.
    pub fn build(&self) -> Result<MeshStiffness> {
        let pair = self.pair_input()?;
        let geometry = Geometry::new(&pair)?;
        let tooth = |b: &GearBlank| {
            Tooth::new(
                self.module,
                b.teeth,
                self.pressure_angle,
                b.shift,
                self.tip_radius(b),
                self.root_radius(b),
                b.bore_radius,
            )
        };
        let pinion = tooth(&self.pinion);
        let gear = tooth(&self.gear);
        // contact must stay on the involute: lowest contact radii
        let low_p = libm::hypot(pinion.base_radius, geometry.l_xa);
        let low_g = libm::hypot(gear.base_radius, geometry.l_xy - geometry.l_xd);
        for (name, t, low) in [("pinion", &pinion, low_p), ("gear", &gear, low_g)] {
            if low < t.involute_start() * (1.0 - 1e-12) {
                return Err(Error::invalid(
                    key(&format!("root_radius_{name}")),
                    format!(
                        "contact reaches radius {low:.6e} m, below the start of the involute at {:.6e} m (root circle above the lowest point of contact)",
                        t.involute_start()
                    ),
                ));
            }
            if t.half_angle_base - inv(libm::acos(t.base_radius / t.tip_radius)) <= 0.0 {
                return Err(Error::invalid(
                    key(&format!("tip_radius_{name}")),
                    "the tooth is pointed below this tip radius",
                ));
            }
        }
        let relief = |b: &GearBlank, t: &Tooth, name: &str| {
            b.relief
                .as_ref()
                .map(|r| {
                    Relief::new(
                        r,
                        t.base_radius,
                        t.tip_radius,
                        &key(&format!("relief_{name}")),
                    )
                })
                .transpose()
        };
        let relief_pinion = relief(&self.pinion, &pinion, "pinion")?;
        let relief_gear = relief(&self.gear, &gear, "gear")?;
        Ok(MeshStiffness {
            input: self.clone(),
            hertz: hertz::hertz_compliance(
                self.face_width,
                self.youngs_modulus,
                self.poisson_ratio,
            ),
            geometry,
            pinion,
            gear,
            relief_pinion,
            relief_gear,
            rule: Rule::new(INVOLUTE_POINTS),
        })
    }
}

/// The compliance of one pair at one roll position, m/N.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairCompliance {
    /// Pinion tooth bending, shear, axial.
    pub pinion: ToothCompliance,
    /// Gear tooth bending, shear, axial.
    pub gear: ToothCompliance,
    /// Pinion fillet foundation.
    pub foundation_pinion: f64,
    /// Gear fillet foundation.
    pub foundation_gear: f64,
    /// Hertzian contact.
    pub hertz: f64,
}

impl PairCompliance {
    /// Sum of all terms.
    pub fn total(&self) -> f64 {
        self.pinion.total()
            + self.gear.total()
            + self.foundation_pinion
            + self.foundation_gear
            + self.hertz
    }
}

/// The compliance model of a gear pair from its geometry (load independent).
#[derive(Clone, Debug)]
pub struct MeshStiffness {
    /// The input.
    pub input: GeometryInput,
    /// The line-of-action geometry it implies.
    pub geometry: Geometry,
    /// Pinion tooth.
    pub pinion: Tooth,
    /// Gear tooth.
    pub gear: Tooth,
    relief_pinion: Option<Relief>,
    relief_gear: Option<Relief>,
    rule: Rule,
    /// Hertzian compliance, m/N.
    pub hertz: f64,
}

/// The static mesh at one torque over one mesh cycle: the effective per-pair stiffness
/// tables, the load shares and the loaded static transmission error.
#[derive(Clone, Debug, PartialEq)]
pub struct StaticMesh {
    /// `τ` nodes over `[0, 1]` (a repeated `τ` marks a jump).
    pub tau: Vec<f64>,
    /// `k[i][j] = k_i^eff(τ_j) = N_i/δ`, N/m.
    pub k: Vec<Vec<f64>>,
    /// `share[i][j] = N_i(τ_j) / W`.
    pub share: Vec<Vec<f64>>,
    /// Loaded static transmission error `δ(τ_j) = r_bp θ_s`, m.
    pub ste: Vec<f64>,
    /// Normal load `W = T_p / r_bp`, N.
    pub load: f64,
}

impl StaticMesh {
    /// The per-pair stiffness as a mesh table for [`crate::stiffness::pair_stiffness`].
    pub fn stiffness_input(&self) -> StiffnessInput {
        StiffnessInput::Table {
            tau: self.tau.clone(),
            k: self.k.clone(),
        }
    }

    /// Mean of `δ(τ)` over the cycle (trapezoidal on the piecewise-linear table), m.
    pub fn ste_mean(&self) -> f64 {
        self.tau
            .windows(2)
            .zip(self.ste.windows(2))
            .map(|(t, v)| 0.5 * (t[1] - t[0]) * (v[0] + v[1]))
            .sum()
    }
}

/// Left or right limit at a mesh position.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Side {
    Left,
    Right,
}

impl MeshStiffness {
    /// Contact radii `(r_p, r_g)` at roll position `ρ` (base pitches from A), m.
    pub fn contact_radii(&self, rho: f64) -> (f64, f64) {
        let g = &self.geometry;
        let xi_p = g.l_xa + rho * g.base_pitch;
        let xi_g = g.l_ya - rho * g.base_pitch;
        (
            libm::hypot(self.pinion.base_radius, xi_p),
            libm::hypot(self.gear.base_radius, xi_g),
        )
    }

    /// All compliance terms of one pair at roll position `ρ`.
    pub fn pair_compliance(&self, rho: f64) -> PairCompliance {
        let (rp, rg) = self.contact_radii(rho);
        let i = &self.input;
        let (l, e, nu) = (i.face_width, i.youngs_modulus, i.poisson_ratio);
        PairCompliance {
            pinion: tooth_compliance(&self.pinion, rp, l, e, nu, &self.rule),
            gear: tooth_compliance(&self.gear, rg, l, e, nu, &self.rule),
            foundation_pinion: foundation::foundation_compliance(&self.pinion, rp, l, e),
            foundation_gear: foundation::foundation_compliance(&self.gear, rg, l, e),
            hertz: self.hertz,
        }
    }

    /// Single-pair stiffness `k_pair(ρ)` without relief, N/m.
    pub fn pair_stiffness(&self, rho: f64) -> f64 {
        1.0 / self.pair_compliance(rho).total()
    }

    /// Whether both foundations lie within the range of Sainsot's fit.
    pub fn foundation_in_range(&self) -> bool {
        foundation::in_fitted_range(&self.pinion) && foundation::in_fitted_range(&self.gear)
    }

    /// Initial separation of the flanks at roll position `ρ` from both reliefs, m.
    pub fn separation(&self, rho: f64) -> f64 {
        let g = &self.geometry;
        let xi_p = g.l_xa + rho * g.base_pitch;
        let xi_g = g.l_ya - rho * g.base_pitch;
        self.relief_pinion.map_or(0.0, |r| r.at(xi_p))
            + self.relief_gear.map_or(0.0, |r| r.at(xi_g))
    }

    /// `(δ, N_i, k_i)` at `τ ∈ [0, 1]` from the given side.
    fn state(&self, tau: f64, side: Side, w: f64) -> Result<(f64, Vec<f64>, Vec<f64>)> {
        let g = &self.geometry;
        let sigma = g.contact_ratio;
        let pairs: Vec<(f64, f64)> = (0..g.pairs())
            .map(|i| {
                let rho = tau + (g.s - i) as f64;
                let inside = match side {
                    Side::Right => (0.0..sigma).contains(&rho),
                    Side::Left => rho > 0.0 && rho <= sigma,
                };
                if inside {
                    (self.pair_stiffness(rho), self.separation(rho))
                } else {
                    (0.0, 0.0)
                }
            })
            .collect();
        let (delta, loads) = sharing::share(&pairs, w)
            .ok_or_else(|| Error::invalid(KEY, format!("no tooth pair in contact at τ = {tau}")))?;
        let k = loads.iter().map(|n| n / delta).collect();
        Ok((delta, loads, k))
    }

    /// The static mesh under pinion torque `torque` (N m) on `nodes` `τ` intervals, with
    /// the jump where pair 0 leaves (`τ = σ − S`), the periodic jump at `τ = 1`, and the
    /// positions where a relieved pair starts or stops carrying load, placed exactly
    /// (bisection to 1e-13).
    pub fn static_mesh(&self, torque: f64) -> Result<StaticMesh> {
        positive("load.torque_pinion", torque)?;
        let g = &self.geometry;
        let w = torque / g.input.base_radius_pinion;
        let n = self.input.nodes;
        let exit = g.contact_ratio - g.s as f64;
        let mut grid: Vec<f64> = (0..n)
            .map(|j| j as f64 / n as f64)
            .filter(|t| (t - exit).abs() > 1e-9)
            .collect();
        grid.push(exit);
        grid.sort_by(f64::total_cmp);
        let active = |loads: &[f64]| -> Vec<bool> { loads.iter().map(|x| *x > 0.0).collect() };
        let mut nodes: Vec<(f64, f64, Vec<f64>, Vec<f64>)> = Vec::new();
        let mut push = |t: f64, s: Side| -> Result<()> {
            let (d, l, k) = self.state(t, s, w)?;
            nodes.push((t, d, l, k));
            Ok(())
        };
        for (j, &t) in grid.iter().enumerate() {
            if t == exit {
                push(t, Side::Left)?;
                push(t, Side::Right)?;
            } else {
                push(t, Side::Right)?;
            }
            // kinks inside (t, next): where the active set changes
            let next = grid.get(j + 1).copied().unwrap_or(1.0);
            let (_, l0, _) = self.state(t, Side::Right, w)?;
            let (_, l1, _) = self.state(next, Side::Left, w)?;
            let (a0, a1) = (active(&l0), active(&l1));
            if a0 != a1 {
                let (mut lo, mut hi) = (t, next);
                while hi - lo > 1e-13 {
                    let mid = 0.5 * (lo + hi);
                    let (_, lm, _) = self.state(mid, Side::Right, w)?;
                    if active(&lm) == a0 {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                let kink = 0.5 * (lo + hi);
                if kink > t + 1e-12 && kink < next - 1e-12 {
                    push(kink, Side::Right)?;
                }
            }
        }
        push(1.0, Side::Left)?;
        let pairs = g.pairs();
        let mut out = StaticMesh {
            tau: Vec::with_capacity(nodes.len()),
            k: vec![Vec::with_capacity(nodes.len()); pairs],
            share: vec![Vec::with_capacity(nodes.len()); pairs],
            ste: Vec::with_capacity(nodes.len()),
            load: w,
        };
        for (t, d, l, k) in nodes {
            out.tau.push(t);
            out.ste.push(d);
            for i in 0..pairs {
                out.k[i].push(k[i]);
                out.share[i].push(l[i] / w);
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests;
