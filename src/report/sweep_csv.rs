//! The `sweep --format csv` table: one row per speed, a bounded number of harmonics
//! (docs/cli.md).

use gearhbm_core::model::GearModel;
use gearhbm_core::response::Response;
use gearhbm_core::series::Series;

use super::number::{mesh_hz, number, optional};

/// The columns of a sweep: `H` DTE harmonics (`x_p`: `2H`, `y_p`: `3H`), bearings and
/// stability on request.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SweepColumns {
    /// DTE mesh harmonics `H` per row.
    pub harmonics: usize,
    /// Add `x_p` and `y_p` amplitudes.
    pub bearings: bool,
    /// Add the largest Floquet multiplier.
    pub stability: bool,
    /// The backlash model's contact columns (else the linear model's).
    pub backlash: bool,
}

/// `|x_n|`, or zero beyond the harmonics the series has (a truncated order has no
/// higher harmonics: they are zero in the solution, not unknown).
fn amplitude(x: &Series, q: usize) -> f64 {
    if q <= x.harmonics() {
        x.amplitude(q)
    } else {
        0.0
    }
}

impl SweepColumns {
    /// The header line's fields.
    pub fn header(&self) -> Vec<String> {
        let h = self.harmonics;
        let mut v: Vec<String> = [
            "speed_rpm",
            "mesh_hz",
            "order",
            "error_estimate",
            "dte_mean",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        v.extend((1..=h).map(|q| format!("dte_amp_{q}")));
        if self.bearings {
            v.extend((1..=2 * h).map(|q| format!("xp_amp_{q}")));
            v.extend((1..=3 * h).map(|q| format!("yp_amp_{q}")));
        }
        v.push("min_deflection".into());
        if self.backlash {
            v.extend(["drive_fraction", "separated_fraction", "back_fraction"].map(String::from));
        } else {
            v.push("contact_loss".into());
        }
        if self.stability {
            v.push("max_floquet_multiplier".into());
        }
        v
    }

    /// One row: amplitudes in m of the harmonics of the solution's fundamental (with a
    /// subharmonic `ν`, harmonic `q` is mesh order `q/ν`).
    pub fn row(&self, model: &GearModel, r: &Response) -> Vec<String> {
        let s = &r.solution;
        let h = self.harmonics;
        let mut v = vec![
            number(s.speed_rpm),
            number(mesh_hz(model.geometry.input.pinion_teeth, s.speed_rpm)),
            s.order.to_string(),
            optional(s.error_estimate),
            number(s.dte.mean),
        ];
        v.extend((1..=h).map(|q| number(amplitude(&s.dte, q))));
        if self.bearings {
            match &r.bearings {
                Some(b) => {
                    v.extend((1..=2 * h).map(|q| number(amplitude(&b.xp, q))));
                    v.extend((1..=3 * h).map(|q| number(amplitude(&b.yp, q))));
                }
                None => v.extend((0..5 * h).map(|_| String::new())),
            }
        }
        let c = &r.contact;
        v.push(number(c.min_deflection));
        if self.backlash {
            v.extend([c.drive_fraction, c.separated_fraction, c.back_fraction].map(number));
        } else {
            v.push(u8::from(c.contact_loss).to_string());
        }
        if self.stability {
            v.push(optional(s.stability.as_ref().map(|x| x.max_multiplier)));
        }
        v
    }
}
