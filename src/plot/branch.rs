//! `continue --plot`: mesh order 1 of the DTE along a branch of the backlash model
//! against speed — stable stretches solid, unstable dashed — beside the linear model's
//! curve, with the fold speeds marked (docs/contact.md).

use gearhbm_case::{Branch, BranchPoint, Case, Response};
use plotters::style::RGBColor;

use super::critical::mesh_hz_per_rpm;
use super::style::{self, Curve, LegendAt, Mark, Panel, Scale, Stroke, TopAxis};
use super::{Figure, figure};

/// A stretch of equal stability (`None`: not computed) and its `(speed, value)` points.
type Stretch = (Option<bool>, Vec<(f64, f64)>);

/// Stretches of equal stability along the branch, each sharing its end point with the
/// next so the drawn line is continuous.
fn stretches(b: &Branch, value: &dyn Fn(&BranchPoint) -> f64) -> Vec<Stretch> {
    let mut out: Vec<Stretch> = Vec::new();
    for p in &b.points {
        let s = p.stability.as_ref().map(|s| s.stable);
        let xy = (p.speed_rpm, value(p));
        match out.last_mut() {
            Some((last, pts)) if *last == s => pts.push(xy),
            Some((_, pts)) => {
                let joint = pts.last().copied();
                out.push((s, joint.into_iter().chain([xy]).collect()));
            }
            None => out.push((s, vec![xy])),
        }
    }
    out
}

/// Colours of a branch's stretches: stable (solid), unstable (dashed) and stability not
/// computed (dash-dot). A dashed line's colour must be unique to its stroke within the
/// figure (style::dash), so none of them may be another curve's.
#[derive(Clone, Copy, Debug)]
pub struct Colors {
    pub stable: RGBColor,
    pub unstable: RGBColor,
    pub unknown: RGBColor,
}

/// The colours of `continue --plot`.
pub const CONTINUE_COLORS: Colors = Colors {
    stable: style::BLUE,
    unstable: style::RED,
    unknown: style::ORANGE,
};

/// The branch as lines of `value(point)` against speed (rpm), `width` px wide: one
/// curve per stretch of equal stability, stable solid, unstable dashed, not computed
/// dash-dot, named `"{name}, stable"`, `"{name}, unstable"`, `"{name}, stability
/// unknown"` (the CSV series; stretches of one kind share it, in branch order), each
/// kind listed in the legend once.
pub fn curves(
    b: &Branch,
    name: &str,
    colors: &Colors,
    width: u32,
    value: &dyn Fn(&BranchPoint) -> f64,
) -> Vec<Curve> {
    let mut listed = (false, false, false);
    let mut out = Vec::new();
    for (s, pts) in stretches(b, value) {
        let (word, color, stroke, seen) = match s {
            Some(true) => ("stable", colors.stable, Stroke::Solid, &mut listed.0),
            Some(false) => ("unstable", colors.unstable, Stroke::Dashed, &mut listed.1),
            None => (
                "stability unknown",
                colors.unknown,
                Stroke::DashDot,
                &mut listed.2,
            ),
        };
        let mut c = Curve::line(format!("{name}, {word}"), pts, color)
            .stroked(stroke)
            .width(width);
        if *seen {
            c = c.unlisted();
        }
        *seen = true;
        out.push(c);
    }
    out
}

/// Vertical marks at the branch's folds and period doublings, labelled with their speeds.
pub fn marks(b: &Branch) -> Vec<Mark> {
    b.folds
        .iter()
        .map(|f| Mark {
            x: *f,
            label: format!("fold {f:.0}"),
        })
        .chain(b.period_doublings.iter().map(|f| Mark {
            x: *f,
            label: format!("PD {f:.0}"),
        }))
        .collect()
}

/// The branch figure: `linear` holds the linear model's responses over the speeds the
/// branch visits.
pub fn figure_of(
    stem: &str,
    case_name: &str,
    case: &Case,
    b: &Branch,
    linear: &[Response],
) -> Result<Figure, String> {
    let nu = b.subharmonic.max(1);
    let mut p = Panel::new(
        "a",
        format!(
            "{} branch, {} N = {}; dashed: unstable; grey: linear model (invalid where the teeth separate)",
            if nu > 1 {
                format!("period-{nu}")
            } else {
                "period-1".to_string()
            },
            b.method.name(),
            orders(b)
        ),
    )
    .x("pinion speed (rpm)", "speed_rpm", 1.0)
    .y("DTE mesh order 1, |δ₁| (µm)", "dte_amplitude_m", 1e6);
    p.y_scale = Scale::Linear;
    // the resonance leans to low speeds: the upper right is clear of the branch
    p.legend = LegendAt::UpperRight;
    p.headroom = 0.25;
    let lin: Vec<(f64, f64)> = linear
        .iter()
        .map(|r| (r.solution.speed_rpm, r.solution.dte.amplitude(nu)))
        .collect();
    p.curves.push(
        Curve::line("linear model", lin, style::GREY)
            .stroked(Stroke::Dotted)
            .width(2),
    );
    p.curves
        .extend(curves(b, "backlash", &CONTINUE_COLORS, 3, &|pt| {
            pt.dte.amplitude(nu)
        }));
    p.marks = marks(b);
    p.top_axis = Some(TopAxis {
        factor: mesh_hz_per_rpm(case.model()),
        label: "mesh frequency (Hz)".into(),
    });
    let title = format!("{case_name}: the backlash model through its folds (continue)");
    figure(stem, &title, style::SIZE, (1, 1), &[p])
}

/// The branch's order for its title: `32`, or `16–64` where the automatic order raised
/// some points (each point keeps its own).
fn orders(b: &Branch) -> String {
    let lo = b.points.iter().map(|p| p.order).min().unwrap_or(b.order);
    if lo == b.order {
        b.order.to_string()
    } else {
        format!("{lo}–{}", b.order)
    }
}
