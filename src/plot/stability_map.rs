//! The stability map: the largest Floquet multiplier over pinion speed × one case key as
//! a colour map, the stability boundary `max |μ| = 1` as a contour line, the
//! parametric resonances `2 f_n / p` predicted from the mean stiffness as dashed lines,
//! and each instability tongue labelled by the resonance that causes it
//! (docs/stability.md).

use gearhbm_case::StabilityMap;
use plotters::style::RGBColor;

use super::contour::contour;
use super::style::{self, Curve, HeatMap, LegendAt, Note, Panel, Stroke};
use super::{Figure, figure};

/// Largest multiplier the colour scale resolves (larger ones get its end colour).
pub const COLOUR_TOP: f64 = 2.0;

/// Blue (stable) from white at `|μ| = 0` to deep blue at 1, then (unstable) from orange
/// to dark red at [`COLOUR_TOP`]; 32 levels each, so neighbouring cells of one level
/// merge into one rectangle.
pub fn colour(z: f64) -> RGBColor {
    let lerp = |a: (f64, f64, f64), b: (f64, f64, f64), t: f64| {
        let t = (t * 32.0).floor() / 32.0;
        let c = |x: f64, y: f64| (x + (y - x) * t).round().clamp(0.0, 255.0) as u8;
        RGBColor(c(a.0, b.0), c(a.1, b.1), c(a.2, b.2))
    };
    if !z.is_finite() {
        return RGBColor(128, 128, 128);
    }
    if z <= 1.0 + gearhbm_case::NEUTRAL {
        lerp(
            (247.0, 251.0, 255.0),
            (33.0, 102.0, 172.0),
            z.clamp(0.0, 0.999),
        )
    } else {
        let t = ((z - 1.0) / (COLOUR_TOP - 1.0)).min(0.999);
        lerp((253.0, 174.0, 97.0), (165.0, 0.0, 38.0), t)
    }
}

/// A display factor and unit for a key's values (µm for lengths in m, … ; 1 otherwise).
fn unit_of(key: &str) -> (f64, &'static str) {
    if key.ends_with("amount") || key.ends_with("backlash") {
        (1e6, " (µm)")
    } else if key.starts_with("load.torque") {
        (1.0, " (N m)")
    } else if key.ends_with("stiffness.k") {
        (1e-6, " (N/µm)")
    } else {
        (1.0, "")
    }
}

/// The figure of `map` for case `case`.
pub fn figure_map(stem: &str, case: &str, map: &StabilityMap) -> Result<Figure, String> {
    let (unit, unit_label) = unit_of(&map.key);
    let mut p = Panel::new(
        "a",
        "largest Floquet multiplier of the SDOF equation, unstable where max |μ| > 1",
    )
    .x("pinion speed (rpm)", "speed_rpm", 1.0)
    .y(&format!("{}{unit_label}", map.key), &map.key, unit);
    p.heat = Some(HeatMap {
        x: map.speeds_rpm.clone(),
        y: map.values.clone(),
        z: map.max_multiplier.clone(),
        colour,
        bar: Some((0.0, COLOUR_TOP, "max |μ| (–)".into())),
    });
    p.legend = LegendAt::UpperLeft;
    let (x0, x1) = (
        map.speeds_rpm.first().copied().unwrap_or(0.0),
        map.speeds_rpm.last().copied().unwrap_or(1.0),
    );
    // the axes end where the grid does (one speed: a band of ±0.5 rpm around it)
    p.x_range = Some(if x1 > x0 {
        (x0, x1)
    } else {
        (x0 - 0.5, x0 + 0.5)
    });
    let (y0, y1) = (
        map.values.first().copied().unwrap_or(0.0),
        map.values.last().copied().unwrap_or(1.0),
    );
    p.y_range = Some(if y1 > y0 {
        (y0 * unit, y1 * unit)
    } else {
        ((y0 - 0.5) * unit, (y0 + 0.5) * unit)
    });
    // the predicted resonances, where they fall on the speed range
    let max_p = gearhbm_case::MAX_RESONANCE_ORDER;
    let mut listed = false;
    for p_order in 1..=max_p {
        let pts: Vec<(f64, f64)> = (0..map.values.len())
            .filter_map(|i| {
                let r = map
                    .resonances(i, max_p)
                    .into_iter()
                    .find(|r| r.p == p_order)?;
                Some((r.rpm, map.values[i]))
            })
            .collect();
        if !pts.iter().any(|&(r, _)| r >= x0 && r <= x1) {
            continue;
        }
        let mut c = Curve::line("2f_n/p from mean(K), p = 1, 2, …", pts, style::BLACK)
            .stroked(Stroke::Dashed)
            .width(1);
        if listed {
            c = c.unlisted();
        }
        listed = true;
        p.curves.push(c);
    }
    // the boundary: max |μ| = 1
    let mut boundary = Vec::new();
    // at 1 + NEUTRAL: undamped rows sit on the unit circle to round-off
    let level = 1.0 + gearhbm_case::NEUTRAL;
    for line in contour(&map.speeds_rpm, &map.values, &map.max_multiplier, level) {
        if !boundary.is_empty() {
            boundary.push((f64::NAN, f64::NAN));
        }
        boundary.extend(line);
    }
    if !boundary.is_empty() {
        p.curves.push(
            Curve::line(
                "stability boundary max |μ| = 1",
                boundary,
                RGBColor(0, 0, 0),
            )
            .width(2),
        );
    }
    // labels at the tongues' centroids, largest tongue first; one that would overlap a
    // label already placed is left out
    let mut tongues = map.tongues();
    tongues.sort_by_key(|t| std::cmp::Reverse(t.points.len()));
    let span = |a: f64, b: f64| (b - a).abs().max(f64::MIN_POSITIVE);
    let (sx, sy) = (span(x0, x1), span(y0, y1).max(1e-300));
    for t in &tongues {
        let Some(r) = &t.resonance else { continue };
        let n = t.points.len() as f64;
        let x = t
            .points
            .iter()
            .map(|&(_, j)| map.speeds_rpm[j])
            .sum::<f64>()
            / n;
        let y = t.points.iter().map(|&(i, _)| map.values[i]).sum::<f64>() / n;
        let clear = p
            .notes
            .iter()
            .all(|o| (o.x - x).abs() / sx > 0.07 || (o.y - y).abs() / sy > 0.05);
        if clear {
            p.notes.push(Note {
                x,
                y,
                text: r.label(&["n"]),
            });
        }
    }
    let title = format!("{case}: parametric stability over speed × {}", map.key);
    figure(stem, &title, style::SIZE, (1, 1), &[p])
}
