//! Fig. 6: the SDOF prediction of the DTE against the 6DOF model, mesh orders 1–4 against
//! speed, one panel per bearing stiffness ratio: SDOF Galerkin lines, 6DOF composite DTE
//! `δ_c = δ_t + x_p − x_g` (what the SDOF `δ` stands for) by shooting as markers.

use gearhbm_core::model::GearModel;

use super::critical::critical_speeds;
use super::fig4::subscript;
use super::section4::{RatioData, ratio_label};
use super::style::{self, Curve, LegendAt, Mark, Marker, PALETTE, Panel, Scale};
use super::{Figure, figure};

/// Mesh orders drawn.
pub const ORDERS: usize = 4;

/// Critical-speed marks of `d` (mesh orders 1–`orders`; SDOF labelled, bearing modes faint).
pub fn marks(model: &GearModel, d: &RatioData, orders: usize) -> Vec<Mark> {
    critical_speeds(model, Some(&d.bearings), orders)
        .into_iter()
        .map(|c| Mark {
            x: c.speed_rpm,
            label: if c.mode == 0 {
                format!("n = {}", c.order)
            } else {
                String::new()
            },
        })
        .collect()
}

pub fn figure6(case: &str, model: &GearModel, data: &[RatioData]) -> Result<Figure, String> {
    let ids = ["a", "b", "c", "d"];
    let panels: Vec<Panel> = data
        .iter()
        .enumerate()
        .map(|(k, d)| {
            let id = ids[k % ids.len()];
            let mut p = Panel::new(id, format!("({id}) K_B/k_m = {}", ratio_label(d.ratio)))
                .x("pinion speed (rpm)", "speed_rpm", 1.0)
                .y("DTE amplitude |δₙ| (µm)", "dte_amplitude_m", 1e6);
            p.y_scale = Scale::Log;
            p.legend = LegendAt::LowerLeft;
            // room below the data for the legend
            p.footroom = 0.45;
            for n in 1..=ORDERS {
                let c = PALETTE[(n - 1) % PALETTE.len()];
                let line = d
                    .sdof
                    .iter()
                    .map(|(s, _)| (s.speed_rpm, s.dte.amplitude(n)))
                    .collect();
                // one legend entry per order: its line (SDOF) and its circles (6DOF)
                p.curves.push(
                    Curve::line(format!("SDOF δ{}", subscript(n)), line, c).with_legend(
                        Marker::Circle,
                        format!("δ{}: SDOF (line), 6DOF (circles)", subscript(n)),
                    ),
                );
                let pts = d
                    .sixdof
                    .iter()
                    .map(|r| (r.speed_rpm, r.dte_composite.amplitude(n)))
                    .collect();
                p.curves.push(
                    Curve::markers(format!("6DOF δ{}", subscript(n)), pts, c, Marker::Circle)
                        .unlisted(),
                );
            }
            p.marks = marks(model, d, ORDERS);
            p
        })
        .collect();
    let title = format!(
        "{case}: Fig. 6, DTE mesh orders, SDOF Galerkin (lines) vs 6DOF shooting (circles)"
    );
    figure(
        "fig6_sdof_vs_6dof",
        &title,
        style::SIZE_WIDE,
        (1, panels.len().max(1)),
        &panels,
    )
}
