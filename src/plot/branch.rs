//! `continue --plot`: mesh order 1 of the DTE along a branch of the backlash model
//! against speed — stable stretches solid, unstable dashed — beside the linear model's
//! curve, with the fold speeds marked (docs/contact.md).

use gearhbm_case::{Branch, Case, Response};

use super::critical::mesh_hz_per_rpm;
use super::style::{self, Curve, LegendAt, Mark, Panel, Scale, Stroke, TopAxis};
use super::{Figure, figure};

/// A stretch of equal stability (`None`: not computed) and its `(speed, |δ_q|)` points.
type Stretch = (Option<bool>, Vec<(f64, f64)>);

/// Stretches of equal stability along the branch, each sharing its end point with the
/// next so the drawn line is continuous.
fn stretches(b: &Branch, harmonic: usize) -> Vec<Stretch> {
    let mut out: Vec<Stretch> = Vec::new();
    for p in &b.points {
        let s = p.stability.as_ref().map(|s| s.stable);
        let xy = (p.speed_rpm, p.dte.amplitude(harmonic));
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
            b.order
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
    let mut listed = (false, false, false);
    for (s, pts) in stretches(b, nu) {
        let (label, color, stroke, seen) = match s {
            Some(true) => (
                "backlash, stable",
                style::BLUE,
                Stroke::Solid,
                &mut listed.0,
            ),
            Some(false) => (
                "backlash, unstable",
                style::RED,
                Stroke::Dashed,
                &mut listed.1,
            ),
            None => (
                "backlash, stability unknown",
                style::ORANGE,
                Stroke::DashDot,
                &mut listed.2,
            ),
        };
        let mut c = Curve::line(label, pts, color).stroked(stroke).width(3);
        if *seen {
            c = c.unlisted();
        }
        *seen = true;
        p.curves.push(c);
    }
    p.marks = b
        .folds
        .iter()
        .map(|f| Mark {
            x: *f,
            label: format!("fold {f:.0}"),
        })
        .chain(b.period_doublings.iter().map(|f| Mark {
            x: *f,
            label: format!("PD {f:.0}"),
        }))
        .collect();
    p.top_axis = Some(TopAxis {
        factor: mesh_hz_per_rpm(case.model()),
        label: "mesh frequency (Hz)".into(),
    });
    let title = format!("{case_name}: the backlash model through its folds (continue)");
    figure(stem, &title, style::SIZE, (1, 1), &[p])
}
