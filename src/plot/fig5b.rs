//! Fig. 5b: the natural frequencies of the line-of-action modes against the bearing
//! stiffness ratio `K_B/k_m` (all bearing stiffnesses equal), with the SDOF frequency
//! `f_NS` for comparison and the case's own ratio marked. As in the paper, the
//! frequencies are drawn in rpm: the pinion speed `60 f/z_p` at which the mesh frequency
//! equals them (the CSV keeps them in Hz).

use gearhbm_core::bearings::Bearings;
use gearhbm_core::model::GearModel;
use gearhbm_core::modes::loa_natural_frequencies;

use super::section4::scaled;
use super::style::{self, Curve, LegendAt, Mark, PALETTE, Panel, Scale, Stroke};
use super::{Figure, figure};

/// Default ratio range, log-spaced.
pub const RANGE: (f64, f64) = (0.05, 100.0);

/// `steps` ratios log-spaced over `range`.
pub fn ratios(range: (f64, f64), steps: usize) -> Vec<f64> {
    let (a, b) = (range.0.ln(), range.1.ln());
    let n = steps.max(2);
    (0..n)
        .map(|j| (a + (b - a) * j as f64 / (n - 1) as f64).exp())
        .collect()
}

/// The three LOA natural frequencies, Hz, at `K_B = ratio · k_m`.
pub fn frequencies_hz(model: &GearModel, b: &Bearings, ratio: f64) -> Result<Vec<f64>, String> {
    let w = loa_natural_frequencies(
        model.mean_mesh_stiffness(),
        model.m_e,
        &scaled(model, b, ratio),
    )
    .map_err(|e| e.to_string())?;
    Ok(w.iter().map(|w| w / std::f64::consts::TAU).collect())
}

pub fn figure5b(
    case: &str,
    model: &GearModel,
    b: &Bearings,
    range: (f64, f64),
    steps: usize,
) -> Result<Figure, String> {
    let rs = ratios(range, steps);
    let f: Vec<Vec<f64>> = rs
        .iter()
        .map(|&r| frequencies_hz(model, b, r))
        .collect::<Result<_, _>>()?;
    let f_ns = (model.mean_mesh_stiffness() / model.m_e).sqrt() / std::f64::consts::TAU;
    let own = b.stiffness_x_pinion / model.mean_mesh_stiffness();
    // mesh frequency z_p n/60 = f at pinion speed n = 60 f/z_p
    let rpm_per_hz = 60.0 / f64::from(model.input.pair.pinion_teeth);
    let mut p = Panel::new(
        "a",
        format!("LOA modes, all bearing stiffnesses K_B (case: K_B/k_m = {own:.2})"),
    )
    .x("bearing stiffness ratio K_B/k_m (–)", "kb_over_km", 1.0)
    .y(
        "natural frequency as pinion speed 60 f/z_p (rpm)",
        "natural_frequency_hz",
        rpm_per_hz,
    );
    p.x_scale = Scale::Log;
    p.y_scale = Scale::Log;
    p.x_range = Some(range);
    p.legend = LegendAt::LowerRight;
    for i in 0..3 {
        let pts = rs.iter().zip(&f).map(|(&r, v)| (r, v[i])).collect();
        p.curves
            .push(Curve::line(format!("f_N{}", i + 1), pts, PALETTE[i]).width(2));
    }
    p.curves.push(
        Curve::line(
            format!("SDOF f_NS = {f_ns:.0} Hz ({:.0} rpm)", f_ns * rpm_per_hz),
            vec![(rs[0], f_ns), (rs[rs.len() - 1], f_ns)],
            style::BLACK,
        )
        .stroked(Stroke::Dashed),
    );
    if own >= rs[0] && own <= rs[rs.len() - 1] {
        p.marks.push(Mark {
            x: own,
            label: format!("case {own:.2}"),
        });
    }
    let title =
        format!("{case}: Fig. 5b, natural frequencies (as pinion speeds, rpm) against K_B/k_m");
    figure(
        "fig5b_natural_frequencies",
        &title,
        style::SIZE,
        (1, 1),
        &[p],
    )
}
