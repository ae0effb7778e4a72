//! Figs. 7–10: the pinion's bearing displacements `|x_p,n|` (Figs. 7, 9) and `|y_p,n|`
//! (Figs. 8, 10), mesh orders 1–4 against speed, one panel per order: one-way coupling
//! from the SDOF solution as lines, the 6DOF model by shooting as markers, critical
//! speeds from `modes` marked. Figs. 7–8: `K_B/k_m = 100`; Figs. 9–10: `0.37`.

use gearhbm_core::bearings::BearingMotion;
use gearhbm_core::model::GearModel;
use gearhbm_core::series::Series;

use super::Figure;
use super::fig4::subscript;
use super::fig6::marks;
use super::section4::{RatioData, ratio_label};
use super::style::{self, Curve, LegendAt, Marker, Panel, Scale};

/// Mesh orders drawn, one panel each.
pub const ORDERS: usize = 4;

/// Which displacement.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    /// Along the line of action.
    X,
    /// Off the line of action (friction).
    Y,
}

impl Axis {
    fn name(self) -> &'static str {
        match self {
            Axis::X => "x",
            Axis::Y => "y",
        }
    }

    fn of(self, m: &BearingMotion) -> &Series {
        match self {
            Axis::X => &m.xp,
            Axis::Y => &m.yp,
        }
    }
}

/// The paper's figure number of `axis` at `ratio` (7, 8 at 100; 9, 10 otherwise).
pub fn number(ratio: f64, axis: Axis) -> usize {
    let base = if ratio >= 1.0 { 7 } else { 9 };
    base + usize::from(axis == Axis::Y)
}

pub fn figure_bearing(
    case: &str,
    model: &GearModel,
    d: &RatioData,
    axis: Axis,
) -> Result<Figure, String> {
    let a = axis.name();
    let panels: Vec<Panel> = (1..=ORDERS)
        .map(|n| {
            let id = ["a", "b", "c", "d"][n - 1];
            let mut p = Panel::new(id, format!("({id}) mesh order n = {n}"))
                .x("pinion speed (rpm)", "speed_rpm", 1.0)
                .y(
                    &format!("|{a}_p,{}| (µm)", subscript(n)),
                    &format!("{a}p_amplitude_m"),
                    1e6,
                );
            let line: Vec<(f64, f64)> = d
                .sdof
                .iter()
                .map(|(s, m)| (s.speed_rpm, axis.of(m).amplitude(n)))
                .collect();
            let pts: Vec<(f64, f64)> = d
                .sixdof
                .iter()
                .map(|r| (r.speed_rpm, axis.of(&r.motion).amplitude(n)))
                .collect();
            let ys = line.iter().chain(&pts).map(|q| q.1);
            let (lo, hi) = ys.fold((f64::INFINITY, 0.0f64), |(l, h), y| (l.min(y), h.max(y)));
            if hi > 10.0 * lo {
                p.y_scale = Scale::Log;
                p.legend = LegendAt::LowerLeft;
                // room below the data for the legend
                p.footroom = 0.35;
            } else {
                // less than a decade: a log axis would show one tick label at most
                p.y_range = Some((0.0, 1.7 * hi * 1e6));
                p.legend = LegendAt::UpperLeft;
            }
            p.curves
                .push(Curve::line("one-way coupling (SDOF)", line, style::BLUE).width(2));
            p.curves.push(Curve::markers(
                "6DOF shooting",
                pts,
                style::RED,
                Marker::Circle,
            ));
            p.marks = marks(model, d, ORDERS);
            p
        })
        .collect();
    let k = number(d.ratio, axis);
    let r = ratio_label(d.ratio);
    let title = format!(
        "{case}: Fig. {k}, |{a}_p| per mesh order, K_B/k_m = {r} (grey: order n meets f_NS, light: LOA modes)"
    );
    let stem = format!("fig{k}_{a}p_kb{}", r.replace('.', "p"));
    super::figure(&stem, &title, style::SIZE_GRID, (2, 2), &panels)
}
