//! Fig. 1: (a) the per-pair mesh stiffness `k_i(τ)` over one mesh cycle, (b) the
//! sliding-friction functions `f0`, `f1 = s_S`, `f2 = f0 s_S` (the paper's names for
//! `S = 1`; for `S > 1`, every pair whose sliding direction switches inside the cycle).
//! Each exact function is overlaid with its five-term Fourier series, the truncation the
//! paper's N = 5 harmonic balance works with.

use gearhbm_core::model::GearModel;
use gearhbm_core::periodic::PeriodicFn;

use super::style::{self, Curve, LegendAt, PALETTE, Panel, Stroke};
use super::{Figure, figure};

/// Samples per mesh cycle for the exact functions (plus both sides of every knot).
const SAMPLES: usize = 400;
/// Harmonics of the overlaid truncated series.
pub const TERMS: usize = 5;

/// `(τ, f(τ))` over `[0, 1]`, with both one-sided values at each knot so jumps are drawn
/// vertical.
pub fn samples(f: &PeriodicFn) -> Vec<(f64, f64)> {
    let mut taus: Vec<f64> = (0..=SAMPLES).map(|j| j as f64 / SAMPLES as f64).collect();
    taus.extend(
        f.knots()
            .iter()
            .copied()
            .filter(|t| (0.0..=1.0).contains(t)),
    );
    taus.sort_by(f64::total_cmp);
    taus.dedup();
    let mut out = Vec::with_capacity(2 * taus.len());
    for &t in &taus {
        if t > 0.0 {
            let l = f.eval_left(t);
            let r = if t < 1.0 { f.eval(t) } else { l };
            out.push((t, l));
            if (r - l).abs() > 0.0 {
                out.push((t, r));
            }
        } else {
            out.push((t, f.eval(t)));
        }
    }
    out
}

/// The truncated Fourier series of `f` sampled on a uniform grid.
pub fn truncated(f: &PeriodicFn, terms: usize) -> Vec<(f64, f64)> {
    let s = f.fourier(terms);
    (0..=SAMPLES)
        .map(|j| {
            let t = j as f64 / SAMPLES as f64;
            (t, s.eval(t))
        })
        .collect()
}

pub fn figure1(case: &str, model: &GearModel) -> Result<Figure, String> {
    let mut a = Panel::new("a", "(a) mesh stiffness per tooth pair")
        .x("τ = t / t_c (mesh cycle)", "tau", 1.0)
        .y("kᵢ (N/µm)", "k_N_per_m", 1e-6);
    a.x_range = Some((0.0, 1.0));
    a.legend = LegendAt::LowerMiddle;
    let kmax = model
        .pairs
        .iter()
        .map(|p| p.k.max_abs_sampled())
        .fold(0.0, f64::max)
        * 1e-6;
    a.y_range = Some((-0.4 * kmax, 1.15 * kmax));
    let dashed = [style::BLACK, style::GREY, style::BROWN];
    for (i, pair) in model.pairs.iter().enumerate() {
        let c = PALETTE[i % PALETTE.len()];
        a.curves
            .push(Curve::line(format!("k{i}(τ)"), samples(&pair.k), c).width(3));
    }
    for (i, pair) in model.pairs.iter().enumerate() {
        let c = dashed[i % dashed.len()];
        a.curves.push(
            Curve::line(format!("k{i}, {TERMS} terms"), truncated(&pair.k, TERMS), c)
                .stroked(Stroke::Dashed)
                .width(1),
        );
    }

    let mut b = Panel::new("b", "(b) sliding-friction functions")
        .x("τ = t / t_c (mesh cycle)", "tau", 1.0)
        .y("value (dimensionless)", "value", 1.0);
    b.x_range = Some((0.0, 1.0));
    // room above the functions for the legend
    b.y_range = Some((-1.35, 2.3));
    b.legend = LegendAt::UpperLeft;
    let f0 = PeriodicFn::sawtooth();
    b.curves
        .push(Curve::line("f0 = mod(τ, 1)", samples(&f0), style::BLUE).width(3));
    let s = model.geometry.s;
    let switching: Vec<usize> = (0..model.pairs.len())
        .filter(|&i| model.pairs[i].s.knots().iter().any(|&t| t > 0.0 && t < 1.0))
        .collect();
    let colors = [(style::GREEN, style::RED), (style::PURPLE, style::ORANGE)];
    for (j, &i) in switching.iter().enumerate() {
        let (c1, c2) = colors[j % colors.len()];
        let (n1, n2) = if s == 1 && i == 1 {
            ("f1 = s₁(τ)".to_string(), "f2 = f0·s₁".to_string())
        } else {
            (format!("s{i}(τ)"), format!("f0·s{i}"))
        };
        b.curves
            .push(Curve::line(n1, samples(&model.pairs[i].s), c1).width(3));
        b.curves
            .push(Curve::line(n2, samples(&model.pairs[i].f0s), c2).width(3));
    }
    // five-term series of each function, dashed in a darker shade of its colour
    b.curves.push(
        Curve::line(
            format!("f0, {TERMS} terms"),
            truncated(&f0, TERMS),
            style::shade(style::BLUE, 1),
        )
        .stroked(Stroke::Dashed)
        .width(2),
    );
    for (j, &i) in switching.iter().enumerate() {
        let (c1, c2) = colors[j % colors.len()];
        let (n1, n2) = if s == 1 && i == 1 {
            ("f1".to_string(), "f2".to_string())
        } else {
            (format!("s{i}"), format!("f0·s{i}"))
        };
        for (name, f, c) in [(n1, &model.pairs[i].s, c1), (n2, &model.pairs[i].f0s, c2)] {
            b.curves.push(
                Curve::line(
                    format!("{name}, {TERMS} terms"),
                    truncated(f, TERMS),
                    style::shade(c, 1),
                )
                .stroked(Stroke::Dashed)
                .width(2),
            );
        }
    }
    let title = format!(
        "{case}: Fig. 1, mesh stiffness and friction functions (σ = {:.3}, τ_P = {:.3})",
        model.geometry.contact_ratio, model.geometry.pitch_point
    );
    figure(
        "fig1_stiffness_friction",
        &title,
        style::SIZE_WIDE,
        (1, 2),
        &[a, b],
    )
}
