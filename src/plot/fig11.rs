//! Fig. 11: the pinion's line-of-action bearing displacement `|x_p,n|` (panel a) and the
//! ratio `|y_p,n| / |x_p,n|` of its displacements off and along the line of action
//! (panel b), mesh orders 1–4, against pinion torque (stiffness from the gear geometry at
//! each torque); several cases (perfect involute, tip relief) overlaid, the design torque
//! marked.

use super::style::{self, Curve, LegendAt, Mark, Marker, PALETTE, Panel, Scale, Stroke};
use super::{Figure, figure};

/// Mesh orders drawn.
pub const ORDERS: usize = 4;

/// One torque of one case.
pub struct TorquePoint {
    /// Pinion torque, N m.
    pub torque: f64,
    /// `|x_p,n|`, m, `n = 1..`.
    pub xp: Vec<f64>,
    /// `|y_p,n| / |x_p,n|`, `n = 1..`; a ratio of zero amplitudes is `None`.
    pub ratio: Vec<Option<f64>>,
}

/// One case: its label and its points, one per torque.
pub struct TorqueCurves {
    pub label: String,
    pub points: Vec<TorquePoint>,
}

/// Fig. 11 of `cases`, the design torque `design` (N m) marked.
pub fn figure11(
    stem: &str,
    title: &str,
    cases: &[TorqueCurves],
    design: f64,
) -> Result<Figure, String> {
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
    let mut a = Panel::new("a", "(a) line-of-action bearing displacement")
        .x("pinion torque (N m)", "torque_nm", 1.0)
        .y("|x_p,n| (µm)", "xp_amplitude_m", 1e6);
    let mut b = Panel::new(
        "b",
        "(b) ratio off / along the line of action (legend in a)",
    )
    .x("pinion torque (N m)", "torque_nm", 1.0)
    .y("|y_p,n| / |x_p,n| (–)", "yp_over_xp", 1.0);
    for p in [&mut a, &mut b] {
        p.y_scale = Scale::Log;
        p.legend = LegendAt::LowerRight;
        // panel (a): the legend (cases × four orders) below the data, covering none of it
        p.footroom = if p.id == "a" { 0.7 } else { 0.0 };
        if design > 0.0 {
            p.marks = vec![Mark {
                x: design,
                label: format!("design load {design} N m"),
            }];
        }
    }
    for (k, c) in cases.iter().enumerate() {
        let orders = c
            .points
            .iter()
            .map(|q| q.ratio.len().min(q.xp.len()))
            .min()
            .unwrap_or(0)
            .min(ORDERS);
        for n in 1..=orders {
            let label = if c.label.is_empty() {
                format!("n = {n}")
            } else {
                format!("{}, n = {n}", c.label)
            };
            // dashed curves need a colour unique to their stroke: darken per case
            let base = PALETTE[(n - 1) % PALETTE.len()];
            let color = if k == 0 { base } else { style::shade(base, k) };
            let ratio: Vec<(f64, f64)> = c
                .points
                .iter()
                .filter_map(|q| q.ratio[n - 1].map(|r| (q.torque, r)))
                .collect();
            let xp: Vec<(f64, f64)> = c.points.iter().map(|q| (q.torque, q.xp[n - 1])).collect();
            for (p, pts) in [(&mut a, xp), (&mut b, ratio)] {
                p.curves.push(
                    Curve::line(label.clone(), pts.clone(), color)
                        .stroked(strokes[k % 4])
                        .joining(),
                );
                let m = Curve::markers(label.clone(), pts, color, markers[k % 4]);
                // one legend, in panel (a): the same styles in (b)
                p.curves.push(if p.id == "b" { m.unlisted() } else { m });
            }
        }
    }
    figure(stem, title, style::SIZE_GRID, (2, 1), &[a, b])
}
