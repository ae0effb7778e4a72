//! Fig. 4: mesh orders 1–4 of the DTE against pinion speed, the harmonic balance as lines
//! (the default method, and the paper's five-term truncated one) and the time-domain
//! reference as markers; shaded where the linear solution loses contact (and so does not
//! hold), and for a case with backlash the backlash model's branch through its folds
//! beside the linear curves (docs/contact.md).

use gearhbm_core::hbm::{Method, SolverOptions, Variant};
use gearhbm_core::model::GearModel;
use gearhbm_core::solution::Solution;
use gearhbm_core::solver::{Solver, speed_grid};
use indicatif::ProgressBar;
use rayon::prelude::*;

use super::backlash::{self, BacklashResponse};
use super::branch::{self, Colors};
use super::critical::{critical_speeds, sdof_critical_speed};
use super::style::{self, Curve, LegendAt, Mark, Marker, Panel, Stroke};
use super::{Figure, figure, method_label};

/// Mesh orders drawn, one panel each.
pub const ORDERS: usize = 4;

/// Default speed range: up to 1.25 times the first-order SDOF critical speed (rounded up
/// to 1000 rpm), from a fortieth of that (rounded to 100 rpm, at least 100).
pub fn speed_range(model: &GearModel) -> (f64, f64) {
    let c1 = sdof_critical_speed(model, 1);
    let to = (1.25 * c1 / 1000.0).ceil() * 1000.0;
    let from = ((to / 40.0 / 100.0).round() * 100.0).max(100.0);
    (from, to)
}

/// The backlash branch's colours, apart from the linear curves'.
const BRANCH_COLORS: Colors = Colors {
    stable: style::GREEN,
    unstable: style::ORANGE,
    unknown: style::PURPLE,
};

/// Every speed's solution for each of the three methods.
pub struct Fig4Data {
    pub default: Vec<Solution>,
    /// Per speed of `default`: whether the linear solution loses contact.
    pub contact_loss: Vec<bool>,
    pub default_label: String,
    pub five: Vec<Solution>,
    pub time: Vec<Solution>,
}

/// Solves `steps` speeds by harmonic balance and `time_steps` by the time reference over
/// `range`; the time solves advance `progress`.
pub fn compute(
    model: &GearModel,
    default: &SolverOptions,
    range: (f64, f64),
    steps: usize,
    time_steps: usize,
    progress: &ProgressBar,
) -> Result<Fig4Data, String> {
    let sweep = |o: SolverOptions, n: usize, pb: Option<&ProgressBar>| {
        let s = Solver::new(model, o).map_err(|e| e.to_string())?;
        speed_grid(range.0, range.1, n)
            .par_iter()
            .map(|&rpm| {
                let r = s.solve(rpm).map_err(|e| format!("at {rpm} rpm: {e}"));
                if let Some(pb) = pb {
                    pb.inc(1);
                }
                r
            })
            .collect::<Result<Vec<_>, String>>()
    };
    // the default's solutions with their contact metrics: the orbit's for the time
    // method (Solver::solve_with_contact), else those of the series
    let solver = Solver::new(model, *default).map_err(|e| e.to_string())?;
    let (default_sols, contact_loss): (Vec<Solution>, Vec<bool>) =
        speed_grid(range.0, range.1, steps)
            .par_iter()
            .map(|&rpm| {
                let (sol, contact) = solver
                    .solve_with_contact(rpm, false)
                    .map_err(|e| format!("at {rpm} rpm: {e}"))?;
                let lost = match contact {
                    Some(c) => c.contact_loss,
                    None => backlash::contact_loss(model, &sol)?,
                };
                Ok((sol, lost))
            })
            .collect::<Result<Vec<_>, String>>()?
            .into_iter()
            .unzip();
    Ok(Fig4Data {
        contact_loss,
        default: default_sols,
        default_label: method_label(default),
        five: sweep(
            SolverOptions::given(Method::Fixed, 5, Variant::Truncated),
            steps,
            None,
        )?,
        time: sweep(
            SolverOptions::given(Method::Time, 8, Variant::Exact),
            time_steps,
            Some(progress),
        )?,
    })
}

fn amplitudes(sols: &[Solution], n: usize) -> Vec<(f64, f64)> {
    sols.iter()
        .map(|s| (s.speed_rpm, s.dte.amplitude(n)))
        .collect()
}

impl Fig4Data {
    /// `(rpm, contact lost)` of the linear solution at every speed of the lines.
    pub fn linear_contact(&self) -> Vec<(f64, bool)> {
        self.default
            .iter()
            .zip(&self.contact_loss)
            .map(|(s, &l)| (s.speed_rpm, l))
            .collect()
    }
}

/// Fig. 4; with `backlash`, the backlash model's branch too.
pub fn figure4(
    case: &str,
    model: &GearModel,
    d: &Fig4Data,
    backlash: Option<&BacklashResponse>,
) -> Result<Figure, String> {
    let crit = critical_speeds(model, None, ORDERS);
    let speeds: Vec<f64> = d.default.iter().map(|s| s.speed_rpm).collect();
    let lost = backlash::loss_ranges(&speeds, &d.contact_loss);
    let panels: Vec<Panel> = (1..=ORDERS)
        .map(|n| {
            let id = ["a", "b", "c", "d"][n - 1];
            let mut p = Panel::new(id, format!("({id}) mesh order n = {n}"))
                .x("pinion speed (rpm)", "speed_rpm", 1.0)
                .y(&format!("|δ{}| (µm)", subscript(n)), "dte_amplitude_m", 1e6);
            p.legend = LegendAt::UpperRight;
            // room for the legend: a row more with the band, two with the branch
            p.headroom = match (backlash.is_some(), lost.is_empty()) {
                (true, _) => 1.0,
                (false, false) => 0.8,
                (false, true) => 0.6,
            };
            p.bands = backlash::bands(&lost);
            p.curves.push(
                Curve::line(
                    d.default_label.as_str(),
                    amplitudes(&d.default, n),
                    style::BLUE,
                )
                .width(2),
            );
            p.curves.push(
                Curve::line(
                    "five-term HBM (fixed T, N = 5)",
                    amplitudes(&d.five, n),
                    style::BLACK,
                )
                .stroked(Stroke::Dashed)
                .width(2),
            );
            p.curves.push(Curve::markers(
                "time reference",
                amplitudes(&d.time, n),
                style::RED,
                Marker::Cross,
            ));
            // the data of the shaded band: the linear solution where it loses contact
            let invalid: Vec<(f64, f64)> = amplitudes(&d.default, n)
                .into_iter()
                .zip(&d.contact_loss)
                .filter(|(_, l)| **l)
                .map(|(xy, _)| xy)
                .collect();
            if !invalid.is_empty() {
                p.curves.push(
                    Curve::line(
                        format!("{} contact loss", d.default_label),
                        invalid,
                        backlash::INVALID,
                    )
                    .data_only(),
                );
            }
            p.marks = crit
                .iter()
                .map(|c| Mark {
                    x: c.speed_rpm,
                    label: format!("n = {}", c.order),
                })
                .collect();
            if let Some(b) = backlash {
                let name = format!("backlash {}", backlash::backlash_label(b.backlash));
                let nu = b.branch.subharmonic.max(1);
                p.curves
                    .extend(branch::curves(&b.branch, &name, &BRANCH_COLORS, 2, &|pt| {
                        pt.dte.amplitude(n * nu)
                    }));
                p.marks.extend(branch::marks(&b.branch));
            }
            p
        })
        .collect();
    let f_ns = crit.first().map_or(0.0, |c| c.natural_hz);
    let title = match backlash {
        None => format!(
            "{case}: Fig. 4, DTE mesh harmonics against speed (grey: mesh order n meets f_NS = {f_ns:.0} Hz)"
        ),
        Some(b) => format!(
            "{case}: Fig. 4, DTE mesh harmonics against speed, linear and with backlash {} (grey: order n meets f_NS = {f_ns:.0} Hz)",
            backlash::backlash_label(b.backlash).trim_start_matches("b_l = ")
        ),
    };
    figure(
        "fig4_mesh_orders",
        &title,
        style::SIZE_GRID,
        (2, 2),
        &panels,
    )
}

/// `n` as a subscript digit string.
pub fn subscript(n: usize) -> String {
    n.to_string()
        .chars()
        .map(|c| match c {
            '0' => '₀',
            '1' => '₁',
            '2' => '₂',
            '3' => '₃',
            '4' => '₄',
            '5' => '₅',
            '6' => '₆',
            '7' => '₇',
            '8' => '₈',
            _ => '₉',
        })
        .collect()
}
