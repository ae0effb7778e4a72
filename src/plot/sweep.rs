//! `sweep --plot`: amplitude of each mesh order of the DTE against pinion speed, mesh
//! frequency on the top axis, SDOF critical speeds marked, and the resonances from the
//! poles of the harmonic pencil as triangles labelled by mesh harmonic.

use gearhbm_core::model::GearModel;
use gearhbm_core::solution::Solution;
use gearhbm_core::sweep::resonance::Resonance;

use super::critical::{critical_speeds, mesh_hz_per_rpm};
use super::style::{BLACK, Curve, LegendAt, Mark, Marker, Note, PALETTE, Panel, Scale, TopAxis};
use super::{Figure, figure};
use gearhbm_core::bearings::Bearings;

/// Mesh orders drawn (at most; fewer when `N` is smaller).
pub const ORDERS: usize = 4;

/// Panel of `|δ_n|` against speed for `n = 1..=orders` of `sols` (speed order as given).
pub fn amplitude_panel(
    id: &str,
    title: &str,
    model: &GearModel,
    bearings: Option<&Bearings>,
    sols: &[Solution],
    scale: Scale,
) -> Panel {
    let n_max = sols.iter().map(|s| s.order).min().unwrap_or(0).min(ORDERS);
    let mut p = Panel::new(id, title)
        .x("pinion speed (rpm)", "speed_rpm", 1.0)
        .y("DTE amplitude |δₙ| (µm)", "dte_amplitude_m", 1e6);
    p.y_scale = scale;
    p.legend = LegendAt::LowerLeft;
    for n in 1..=n_max {
        let pts = sols
            .iter()
            .map(|s| (s.speed_rpm, s.dte.amplitude(n * s.subharmonic)))
            .collect();
        p.curves.push(Curve::line(
            format!("mesh order {n}"),
            pts,
            PALETTE[(n - 1) % PALETTE.len()],
        ));
    }
    p.marks = critical_speeds(model, bearings, n_max.max(1))
        .into_iter()
        .map(|c| Mark {
            x: c.speed_rpm,
            label: if c.mode == 0 {
                format!("{}×: {:.0}", c.order, c.speed_rpm)
            } else {
                String::new()
            },
        })
        .collect();
    p.top_axis = Some(TopAxis {
        factor: mesh_hz_per_rpm(model),
        label: "mesh frequency (Hz)".into(),
    });
    p
}

/// Least spacing of two resonance labels, as a fraction of the speed range (closer ones,
/// the high harmonics at low speed, keep their triangle but not their label).
const LABEL_SPACING: f64 = 0.06;

/// Adds `resonances` to `p` (from [`amplitude_panel`] over `sols`): a triangle per
/// resonance inside the swept speeds on the curve of its mesh harmonic where that is
/// drawn, else on the largest drawn amplitude at that speed (linear interpolation
/// between the swept speeds), labelled `q×` with `q` its mesh harmonic.
pub fn mark_resonances(p: &mut Panel, sols: &[Solution], resonances: &[Resonance]) {
    let n_max = sols.iter().map(|s| s.order).min().unwrap_or(0).min(ORDERS);
    if n_max == 0 || resonances.is_empty() {
        return;
    }
    let mut by_speed: Vec<&Solution> = sols.iter().collect();
    by_speed.sort_by(|a, b| a.speed_rpm.total_cmp(&b.speed_rpm));
    let (Some(first), Some(last)) = (by_speed.first(), by_speed.last()) else {
        return;
    };
    let (lo, hi) = (first.speed_rpm, last.speed_rpm);
    let amplitude = |s: &Solution, q: f64| -> f64 {
        let drawn = q.fract() == 0.0 && q >= 1.0 && q <= n_max as f64;
        if drawn {
            s.dte.amplitude(q as usize * s.subharmonic)
        } else {
            (1..=n_max)
                .map(|n| s.dte.amplitude(n * s.subharmonic))
                .fold(0.0, f64::max)
        }
    };
    let at = |rpm: f64, q: f64| -> f64 {
        let i = by_speed.partition_point(|s| s.speed_rpm < rpm);
        match (
            i.checked_sub(1).and_then(|j| by_speed.get(j)),
            by_speed.get(i),
        ) {
            (Some(a), Some(b)) if b.speed_rpm > a.speed_rpm => {
                let t = (rpm - a.speed_rpm) / (b.speed_rpm - a.speed_rpm);
                (1.0 - t) * amplitude(a, q) + t * amplitude(b, q)
            }
            (_, Some(b)) => amplitude(b, q),
            (Some(a), None) => amplitude(a, q),
            (None, None) => 0.0,
        }
    };
    let top = sols
        .iter()
        .flat_map(|s| (1..=n_max).map(move |n| s.dte.amplitude(n * s.subharmonic)))
        .fold(0.0, f64::max);
    // the label just above its triangle: a factor on a log axis, a step on a linear one
    let above = |y: f64| match p.y_scale {
        Scale::Log => 1.6 * y,
        Scale::Linear => y + 0.05 * top,
    };
    let mut points = Vec::new();
    let mut last_label = f64::NEG_INFINITY;
    for r in resonances
        .iter()
        .filter(|r| r.speed_rpm >= lo && r.speed_rpm <= hi)
    {
        let y = at(r.speed_rpm, r.mesh_harmonic);
        if !y.is_finite() || y <= 0.0 {
            continue;
        }
        points.push((r.speed_rpm, y));
        if r.speed_rpm - last_label >= LABEL_SPACING * (hi - lo) {
            let y = above(y);
            p.notes.push(Note {
                x: r.speed_rpm,
                y,
                text: format!("{}×", r.mesh_harmonic),
            });
            last_label = r.speed_rpm;
        }
    }
    if !points.is_empty() {
        p.curves.push(Curve::markers(
            "resonances (poles), q×",
            points,
            BLACK,
            Marker::Triangle,
        ));
    }
}

/// The sweep figure; `case` and `method` name it; `resonances` are marked where they
/// fall inside the swept speeds ([`mark_resonances`]).
#[allow(clippy::too_many_arguments)]
pub fn figure_of(
    stem: &str,
    case: &str,
    method: &str,
    model: &GearModel,
    bearings: Option<&Bearings>,
    sols: &[Solution],
    resonances: &[Resonance],
    scale: Scale,
) -> Result<Figure, String> {
    let title = format!("{case}: DTE mesh harmonics against speed ({method})");
    let first = critical_speeds(model, bearings, 1);
    let f_ns = first
        .iter()
        .find(|c| c.mode == 0)
        .map_or(0.0, |c| c.natural_hz);
    let coupled: Vec<String> = first
        .iter()
        .filter(|c| c.mode > 0)
        .map(|c| format!("{:.0}", c.natural_hz))
        .collect();
    let sub = if coupled.is_empty() {
        format!("grey lines: mesh order n meets f_NS = {f_ns:.0} Hz (labels n×: rpm)")
    } else {
        format!(
            "grey: order n meets f_NS = {f_ns:.0} Hz (n×: rpm); light: bearing modes {} Hz",
            coupled.join(", ")
        )
    };
    let mut p = amplitude_panel("a", &sub, model, bearings, sols, scale);
    mark_resonances(&mut p, sols, resonances);
    figure(stem, &title, super::style::SIZE, (1, 1), &[p])
}
