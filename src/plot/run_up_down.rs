//! The run-up/run-down figure of the backlash model: `|δ₁|` and the separated share of
//! the period against speed for a slow run up and a run down ([`Case::run_up_down`]:
//! each speed from the previous speed's response), over the branch through the folds,
//! which the runs jump between (docs/contact.md).
//!
//! [`Case::run_up_down`]: gearhbm_case::Case::run_up_down

use gearhbm_case::Response;
use gearhbm_core::solution::Solution;

use super::backlash::{self, BacklashResponse};
use super::style::{self, Curve, LegendAt, Marker, Panel, Stroke};
use super::{Figure, figure};

/// File stem.
pub const STEM: &str = "fig_run_up_down";

fn run_points(run: &[Response], value: &dyn Fn(&Response) -> f64) -> Vec<(f64, f64)> {
    run.iter()
        .map(|r| (r.solution.speed_rpm, value(r)))
        .collect()
}

/// What a panel draws: axis label, CSV quantity, display factor, and the value of a run
/// response, a branch point and (optionally) a linear solution.
struct Quantity<'f> {
    label: &'f str,
    csv: &'f str,
    unit: f64,
    run: &'f dyn Fn(&Response) -> f64,
    branch: &'f dyn Fn(&gearhbm_case::BranchPoint) -> f64,
    linear: Option<&'f dyn Fn(&Solution) -> f64>,
}

/// The two runs as markers joined in run order (the join across a jump is the jump),
/// the branch beneath (stable solid, unstable dashed), the linear solution dotted.
fn panel(
    id: &str,
    title: &str,
    b: &BacklashResponse,
    linear: &[Solution],
    q: &Quantity<'_>,
) -> Panel {
    let mut p = Panel::new(id, title)
        .x("pinion speed (rpm)", "speed_rpm", 1.0)
        .y(q.label, q.csv, q.unit);
    p.legend = LegendAt::UpperLeft;
    p.headroom = 0.55;
    let lo = b.up.first().map_or(0.0, |r| r.solution.speed_rpm);
    let hi = b.up.last().map_or(1.0, |r| r.solution.speed_rpm);
    p.x_range = Some((lo, hi));
    p.curves.extend(backlash::branch_curves(
        &b.branch,
        "branch",
        "branch (continuation)",
        style::GREY,
        q.branch,
    ));
    if let Some(f) = q.linear {
        let pts = linear
            .iter()
            .filter(|s| s.speed_rpm >= lo && s.speed_rpm <= hi)
            .map(|s| (s.speed_rpm, f(s)))
            .collect();
        p.curves.push(
            Curve::line("linear model", pts, style::BLACK)
                .stroked(Stroke::Dotted)
                .width(2),
        );
    }
    for (name, run, color, marker) in [
        ("run-up", &b.up, style::RED, Marker::Triangle),
        ("run-down", &b.down, style::BLUE, Marker::Circle),
    ] {
        let pts = run_points(run, q.run);
        p.curves
            .push(Curve::line(name, pts.clone(), color).width(1).joining());
        p.curves.push(Curve::markers(name, pts, color, marker));
    }
    p.marks = backlash::fold_marks(&b.branch);
    p
}

/// The figure: (a) `|δ₁|`, (b) the share of the period the teeth are apart.
pub fn figure_run_up_down(
    case: &str,
    b: &BacklashResponse,
    linear: &[Solution],
) -> Result<Figure, String> {
    let nu = b.branch.subharmonic;
    let a = panel(
        "a",
        "(a) mesh order 1",
        b,
        linear,
        &Quantity {
            label: "|δ₁| (µm)",
            csv: "dte_amplitude_m",
            unit: 1e6,
            run: &|r| r.solution.dte.amplitude(r.solution.subharmonic),
            branch: &|p| p.dte.amplitude(nu),
            linear: Some(&|s: &Solution| s.dte.amplitude(s.subharmonic)),
        },
    );
    let c = panel(
        "b",
        "(b) share of the period with the teeth apart",
        b,
        linear,
        &Quantity {
            label: "separated + back-flank share of the period",
            csv: "apart_fraction",
            unit: 1.0,
            run: &|r| r.contact.separated_fraction + r.contact.back_fraction,
            branch: &|p| p.contact.separated_fraction + p.contact.back_fraction,
            linear: None,
        },
    );
    let title = format!(
        "{case}, backlash {}: run-up and run-down, each speed from the previous one ({})",
        backlash::backlash_label(b.backlash).trim_start_matches("b_l = "),
        b.method
    );
    figure(STEM, &title, style::SIZE_WIDE, (1, 2), &[a, c])
}
