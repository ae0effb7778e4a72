//! Bearing displacements by one-way coupling (docs/model.md §8, paper section 4).

use alloc::vec::Vec;
use num_complex::Complex64;

use crate::error::Result;
use crate::geometry::{non_negative, positive};
use crate::series::Series;

/// Bearing supports and masses, SI units. Pinion `x` is the line of action (LOA), `y`
/// off the line of action (OLOA).
#[derive(Clone, Debug, PartialEq)]
pub struct Bearings {
    /// Pinion mass `m_p`, kg.
    pub mass_pinion: f64,
    /// Gear mass `m_g`, kg.
    pub mass_gear: f64,
    /// `K_px`, N/m.
    pub stiffness_x_pinion: f64,
    /// `K_py`, N/m.
    pub stiffness_y_pinion: f64,
    /// `K_gx`, N/m.
    pub stiffness_x_gear: f64,
    /// `K_gy`, N/m.
    pub stiffness_y_gear: f64,
    /// `ζ_B` of the pinion bearings, `c = 2ζ_B sqrt(K m)`.
    pub damping_ratio_pinion: f64,
    /// `ζ_B` of the gear bearings.
    pub damping_ratio_gear: f64,
}

/// `x_p, y_p, x_g, y_g`, m, as series in the solution's fundamental.
#[derive(Clone, Debug, PartialEq)]
pub struct BearingMotion {
    /// Pinion LOA displacement (2N harmonics).
    pub xp: Series,
    /// Pinion OLOA displacement (3N harmonics).
    pub yp: Series,
    /// Gear LOA displacement (2N harmonics).
    pub xg: Series,
    /// Gear OLOA displacement (3N harmonics).
    pub yg: Series,
}

impl BearingMotion {
    /// `|y_p,n| / |x_p,n|` for mesh orders `n = 1..=orders` (harmonic `nν` of the
    /// fundamental with subharmonic `ν`): how much the pinion moves off the line of action
    /// per unit of line-of-action motion (the quantity of the paper's Fig. 11). A
    /// harmonic beyond the series counts as zero; `x_p,n = 0` gives `None`.
    pub fn yp_over_xp(&self, orders: usize, subharmonic: usize) -> Vec<Option<f64>> {
        let amp = |s: &Series, q: usize| {
            if q <= s.harmonics() {
                s.amplitude(q)
            } else {
                0.0
            }
        };
        (1..=orders)
            .map(|n| {
                let q = n * subharmonic.max(1);
                let x = amp(&self.xp, q);
                (x > 0.0).then(|| amp(&self.yp, q) / x)
            })
            .collect()
    }
}

impl Bearings {
    /// Checks positivity (masses, stiffnesses) and non-negativity (damping ratios).
    pub fn validate(&self) -> Result<()> {
        positive("pair.mass_pinion", self.mass_pinion)?;
        positive("pair.mass_gear", self.mass_gear)?;
        positive("bearings.stiffness_x", self.stiffness_x_pinion)?;
        positive("bearings.stiffness_y", self.stiffness_y_pinion)?;
        positive("bearings.stiffness_x_gear", self.stiffness_x_gear)?;
        positive("bearings.stiffness_y_gear", self.stiffness_y_gear)?;
        non_negative("bearings.damping_ratio", self.damping_ratio_pinion)?;
        non_negative("bearings.damping_ratio_gear", self.damping_ratio_gear)?;
        use crate::limits::{BEARING_STIFFNESS, DAMPING_RATIO, MASS};
        MASS.check("pair.mass_pinion", self.mass_pinion)?;
        MASS.check("pair.mass_gear", self.mass_gear)?;
        BEARING_STIFFNESS.check("bearings.stiffness_x", self.stiffness_x_pinion)?;
        BEARING_STIFFNESS.check("bearings.stiffness_y", self.stiffness_y_pinion)?;
        BEARING_STIFFNESS.check("bearings.stiffness_x_gear", self.stiffness_x_gear)?;
        BEARING_STIFFNESS.check("bearings.stiffness_y_gear", self.stiffness_y_gear)?;
        DAMPING_RATIO.check("bearings.damping_ratio", self.damping_ratio_pinion)?;
        DAMPING_RATIO.check("bearings.damping_ratio_gear", self.damping_ratio_gear)?;
        Ok(())
    }

    /// Responses to the mesh forces: pinion `x` driven by `−Σ N_i`, `y` by `+Σ F_fi`; the
    /// gear by the opposite forces; `fundamental` is `Ω_f` in rad/s.
    pub fn respond(
        &self,
        loads: &[Series],
        friction: &[Series],
        fundamental: f64,
    ) -> BearingMotion {
        let n = total(loads);
        let f = total(friction);
        let (mp, mg) = (self.mass_pinion, self.mass_gear);
        let (zp, zg) = (self.damping_ratio_pinion, self.damping_ratio_gear);
        BearingMotion {
            xp: response(&n, -1.0, self.stiffness_x_pinion, mp, zp, fundamental),
            yp: response(&f, 1.0, self.stiffness_y_pinion, mp, zp, fundamental),
            xg: response(&n, 1.0, self.stiffness_x_gear, mg, zg, fundamental),
            yg: response(&f, -1.0, self.stiffness_y_gear, mg, zg, fundamental),
        }
    }
}

/// The sum of the series `v` (the pairs' forces), harmonic by harmonic, to the longest
/// of them, built in place: the bearing motion took a tenth of a sweep's time (perf, one
/// thread), when it built a new sum series per pair and a negated copy per force.
fn total(v: &[Series]) -> Series {
    let h = v.iter().map(Series::harmonics).max().unwrap_or(0);
    let mut acc = Series::zeros(h);
    for s in v {
        acc.mean += s.mean;
        for ((a, b), (&c, &d)) in acc
            .cos
            .iter_mut()
            .zip(acc.sin.iter_mut())
            .zip(s.cos.iter().zip(&s.sin))
        {
            *a += c;
            *b += d;
        }
    }
    acc
}

/// `H(Ω) = 1/(K − mΩ² + i c Ω)`, `c = 2ζ sqrt(K m)`: the complex receptance, m/N. Its
/// argument is the phase on the right branch at every frequency (Eq. 20c, 22b print a
/// `tan⁻¹` that takes the wrong branch above resonance).
pub fn receptance(k: f64, m: f64, zeta: f64, omega: f64) -> Complex64 {
    let c = 2.0 * zeta * libm::sqrt(k * m);
    Complex64::new(1.0, 0.0) / Complex64::new(k - m * omega * omega, c * omega)
}

/// Harmonic by harmonic: force `sign (A cos + B sin)` has complex amplitude
/// `sign (A − iB)`; the displacement is `H(qΩ_f) sign (A − iB)`.
fn response(force: &Series, sign: f64, k: f64, m: f64, zeta: f64, fundamental: f64) -> Series {
    let h = force.harmonics();
    let displacement = |q: usize| {
        let (a, b) = force.coef(q);
        receptance(k, m, zeta, q as f64 * fundamental) * Complex64::new(sign * a, -(sign * b))
    };
    let mut s = Series {
        mean: displacement(0).re,
        cos: Vec::with_capacity(h),
        sin: Vec::with_capacity(h),
    };
    for q in 1..=h {
        // the half-amplitude complex coefficient of `Series::from_complex`, and back
        let x = displacement(q) * 0.5;
        s.cos.push(2.0 * x.re);
        s.sin.push(-2.0 * x.im);
    }
    s
}
