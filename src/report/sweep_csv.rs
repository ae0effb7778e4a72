//! The `sweep --format csv` table: one row per speed, a bounded number of harmonics
//! (docs/cli.md).

use gearhbm_core::model::GearModel;
use gearhbm_core::response::Response;
use gearhbm_core::series::Series;

use std::fmt::Write as _;

use super::number::{mesh_hz, number, optional, push_number};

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
        let mut v = Vec::new();
        self.cells(model, r, &mut v);
        v
    }

    /// [`SweepColumns::row`] as one CSV line, newline included: the text the `csv` crate
    /// writes for that record (no cell of a row needs quoting: numbers, digits and empty
    /// cells), written straight into one string instead of a string per cell.
    pub fn line(&self, model: &GearModel, r: &Response) -> String {
        let mut line = Line::default();
        self.cells(model, r, &mut line);
        line.text.push('\n');
        line.text
    }

    fn cells(&self, model: &GearModel, r: &Response, out: &mut impl Cells) {
        let s = &r.solution;
        let h = self.harmonics;
        out.number(s.speed_rpm);
        out.number(mesh_hz(model.geometry.input.pinion_teeth, s.speed_rpm));
        out.integer(s.order);
        out.optional(s.error_estimate);
        out.number(s.dte.mean);
        (1..=h).for_each(|q| out.number(amplitude(&s.dte, q)));
        if self.bearings {
            match &r.bearings {
                Some(b) => {
                    (1..=2 * h).for_each(|q| out.number(amplitude(&b.xp, q)));
                    (1..=3 * h).for_each(|q| out.number(amplitude(&b.yp, q)));
                }
                None => (0..5 * h).for_each(|_| out.optional(None)),
            }
        }
        let c = &r.contact;
        out.number(c.min_deflection);
        if self.backlash {
            for x in [c.drive_fraction, c.separated_fraction, c.back_fraction] {
                out.number(x);
            }
        } else {
            out.integer(usize::from(c.contact_loss));
        }
        if self.stability {
            out.optional(s.stability.as_ref().map(|x| x.max_multiplier));
        }
    }
}

/// Where the cells of a row go.
trait Cells {
    /// A number ([`number`]).
    fn number(&mut self, x: f64);
    /// An optional number ([`optional`]).
    fn optional(&mut self, x: Option<f64>);
    /// A count (the order, a flag).
    fn integer(&mut self, n: usize);
}

impl Cells for Vec<String> {
    fn number(&mut self, x: f64) {
        self.push(number(x));
    }

    fn optional(&mut self, x: Option<f64>) {
        self.push(optional(x));
    }

    fn integer(&mut self, n: usize) {
        self.push(n.to_string());
    }
}

/// One CSV line being written, cells separated by commas.
#[derive(Default)]
struct Line {
    text: String,
    cells: usize,
}

impl Line {
    fn next(&mut self) -> &mut String {
        if self.cells > 0 {
            self.text.push(',');
        }
        self.cells += 1;
        &mut self.text
    }
}

impl Cells for Line {
    fn number(&mut self, x: f64) {
        push_number(self.next(), x);
    }

    fn optional(&mut self, x: Option<f64>) {
        let t = self.next();
        if let Some(x) = x {
            push_number(t, x);
        }
    }

    fn integer(&mut self, n: usize) {
        let _ = write!(self.next(), "{n}");
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gearhbm_case::{Case, SweepOptions};

    /// The line written straight equals what the `csv` crate writes for the row's cells,
    /// for the linear and the backlash columns, with and without bearings and stability.
    #[test]
    fn line_is_the_csv_record_of_the_row() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/cases/");
        for (file, backlash) in [
            ("nasa-like.toml", false),
            ("high-contact.toml", false),
            ("nasa-like-backlash.toml", true),
        ] {
            let case = Case::load(format!("{dir}{file}")).unwrap();
            let options = SweepOptions {
                stability: !backlash,
                ..SweepOptions::default()
            };
            let responses = case.sweep(&[900.0, 15500.0], &options).unwrap();
            for bearings in [false, true] {
                for stability in [false, !backlash] {
                    let columns = SweepColumns {
                        harmonics: 3,
                        bearings,
                        stability,
                        backlash,
                    };
                    for r in &responses {
                        let model = case.model();
                        let mut w = csv::Writer::from_writer(Vec::new());
                        w.write_record(columns.row(model, r)).unwrap();
                        let want = String::from_utf8(w.into_inner().unwrap()).unwrap();
                        assert_eq!(columns.line(model, r), want, "{file}");
                    }
                }
            }
        }
    }
}
