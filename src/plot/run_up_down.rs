//! The run-up/run-down figure of the backlash model: `|δ₁|` and the separated share of
//! the period against speed for a slow run up and a run down ([`Case::run_up_down`]:
//! each speed from the previous speed's response), over the branch through the folds,
//! which the runs jump between (docs/contact.md).
//!
//! [`Case::run_up_down`]: gearhbm_case::Case::run_up_down

use gearhbm_case::Response;
use gearhbm_core::solution::Solution;
use plotters::style::RGBColor;

use super::backlash::{self, BacklashResponse, Runs};
use super::branch::{self, Colors};
use super::style::{self, Curve, LegendAt, Mark, Panel, Stroke};
use super::{Figure, figure};

/// File stem.
pub const STEM: &str = "fig_run_up_down";

/// The branch in greys beneath the runs' colours.
const BRANCH_COLORS: Colors = Colors {
    stable: style::GREY,
    unstable: RGBColor(0x50, 0x50, 0x50),
    unknown: style::BROWN,
};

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

/// The runs differ at a speed where they are on different responses: by more than this
/// share of the larger `|δ₁|`. Where one stable response exists both runs converge to
/// it to the solver's tolerance (far below), so only coexisting responses pass.
pub const DIFFERENT: f64 = 1e-3;

/// A jump of a run between two neighbouring speeds of its grid, rpm: `from` on the old
/// response, `to` on the new one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jump {
    pub from: f64,
    pub to: f64,
}

/// The jumps of the run-up and of the run-down (in run order), found from the runs
/// alone: each stretch of grid speeds where the two runs are on different responses
/// ([`DIFFERENT`]) is a hysteresis range; the run-up leaves it by a jump after its
/// highest speed, the run-down after its lowest.
pub fn jumps(b: &Runs) -> (Vec<Jump>, Vec<Jump>) {
    let amp = |r: &Response| r.solution.dte.amplitude(r.solution.subharmonic.max(1));
    let n = b.up.len();
    // the run-down is the run-up's grid in reverse
    let differ: Vec<bool> =
        b.up.iter()
            .zip(b.down.iter().rev())
            .map(|(u, d)| {
                let (a, c) = (amp(u), amp(d));
                u.solution.speed_rpm == d.solution.speed_rpm && (a - c).abs() > DIFFERENT * a.max(c)
            })
            .collect();
    let speed = |i: usize| b.up[i].solution.speed_rpm;
    let (mut up, mut down) = (Vec::new(), Vec::new());
    let mut i = 0;
    while i < differ.len() {
        if !differ[i] {
            i += 1;
            continue;
        }
        let mut j = i;
        while j + 1 < differ.len() && differ[j + 1] {
            j += 1;
        }
        if j + 1 < n {
            up.push(Jump {
                from: speed(j),
                to: speed(j + 1),
            });
        }
        if i > 0 {
            down.push(Jump {
                from: speed(i),
                to: speed(i - 1),
            });
        }
        i = j + 1;
    }
    down.reverse();
    (up, down)
}

/// The marks of the figure, ascending in speed (their labels alternate in height): the
/// folds of the branch and each jump at the first speed on the new response.
fn marks(b: &BacklashResponse, runs: &Runs) -> Vec<Mark> {
    let (up, down) = jumps(runs);
    let mut m = branch::marks(&b.branch);
    m.extend(up.iter().map(|j| Mark {
        x: j.to,
        label: format!("run-up jump {:.0}", j.to),
    }));
    m.extend(down.iter().map(|j| Mark {
        x: j.to,
        label: format!("run-down jump {:.0}", j.to),
    }));
    m.sort_by(|a, c| a.x.total_cmp(&c.x));
    m
}

/// The two runs as lines through their speeds in run order (the segment across a jump
/// is the jump), the run-down dashed so the run-up shows beneath it where they agree,
/// over the branch (stable solid, unstable dashed) and the linear solution dotted.
fn panel(
    id: &str,
    title: &str,
    b: &BacklashResponse,
    runs: &Runs,
    linear: &[Solution],
    q: &Quantity<'_>,
) -> Panel {
    let mut p = Panel::new(id, title)
        .x("pinion speed (rpm)", "speed_rpm", 1.0)
        .y(q.label, q.csv, q.unit);
    p.legend = LegendAt::UpperRight;
    p.headroom = 0.55;
    let lo = runs.up.first().map_or(0.0, |r| r.solution.speed_rpm);
    let hi = runs.up.last().map_or(1.0, |r| r.solution.speed_rpm);
    p.x_range = Some((lo, hi));
    p.curves.extend(branch::curves(
        &b.branch,
        "branch (continuation)",
        &BRANCH_COLORS,
        2,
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
    p.curves
        .push(Curve::line("run-up", run_points(&runs.up, q.run), style::RED).width(3));
    p.curves.push(
        Curve::line("run-down", run_points(&runs.down, q.run), style::BLUE)
            .stroked(Stroke::Dashed)
            .width(3),
    );
    p.marks = marks(b, runs);
    p
}

/// The figure: (a) `|δ₁|`, (b) the share of the period the teeth are apart.
pub fn figure_run_up_down(
    case: &str,
    b: &BacklashResponse,
    runs: &Runs,
    linear: &[Solution],
) -> Result<Figure, String> {
    let nu = b.branch.subharmonic.max(1);
    let a = panel(
        "a",
        "(a) mesh order 1",
        b,
        runs,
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
        runs,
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
