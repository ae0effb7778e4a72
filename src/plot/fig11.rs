//! Fig. 11: the ratio `|y_p,n| / |x_p,n|` of the pinion's bearing displacements off and
//! along the line of action, mesh orders 1–4, against pinion torque (stiffness from the
//! gear geometry at each torque); several cases (perfect involute, tip relief) overlaid.

use super::style::{self, Curve, LegendAt, Marker, PALETTE, Panel, Stroke};
use super::{Figure, figure};

/// Mesh orders drawn.
pub const ORDERS: usize = 4;

/// One case: its label and `(torque, [|y_p,n|/|x_p,n|, n = 1..])` per torque; a ratio
/// of zero amplitudes is `None` and not drawn.
pub struct TorqueCurves {
    pub label: String,
    pub points: Vec<(f64, Vec<Option<f64>>)>,
}

pub fn figure11(stem: &str, title: &str, cases: &[TorqueCurves]) -> Result<Figure, String> {
    let strokes = [
        Stroke::Solid,
        Stroke::Dashed,
        Stroke::DashDot,
        Stroke::Dotted,
    ];
    let markers = [
        Marker::Circle,
        Marker::Triangle,
        Marker::Square,
        Marker::Cross,
    ];
    let mut p = Panel::new(
        "a",
        "bearing displacement ratio off / along the line of action",
    )
    .x("pinion torque (N m)", "torque_nm", 1.0)
    .y("|y_p,n| / |x_p,n| (–)", "yp_over_xp", 1.0);
    p.legend = LegendAt::UpperRight;
    // the legend (two cases × four orders) above the data, covering none of it
    p.headroom = 1.6;
    let mut curves = Vec::new();
    for (k, c) in cases.iter().enumerate() {
        let orders = c
            .points
            .iter()
            .map(|(_, v)| v.len())
            .min()
            .unwrap_or(0)
            .min(ORDERS);
        for n in 1..=orders {
            let pts: Vec<(f64, f64)> = c
                .points
                .iter()
                .filter_map(|(t, v)| v[n - 1].map(|r| (*t, r)))
                .collect();
            let label = if c.label.is_empty() {
                format!("n = {n}")
            } else {
                format!("{}, n = {n}", c.label)
            };
            // dashed curves need a colour unique to their stroke: darken per case
            let base = PALETTE[(n - 1) % PALETTE.len()];
            let color = if k == 0 { base } else { style::shade(base, k) };
            curves.push(Curve::line(label.clone(), pts.clone(), color).stroked(strokes[k % 4]));
            curves.push(Curve::markers(label, pts, color, markers[k % 4]).joining());
        }
    }
    p.curves = curves;
    figure(stem, title, style::SIZE, (1, 1), &[p])
}
