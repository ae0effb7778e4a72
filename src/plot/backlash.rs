//! The backlash model's response as Fig. 4 and the run-up/run-down figure draw it
//! (docs/contact.md): the branch of periodic solutions through its folds
//! ([`Case::continue_branch`]), the runs up and down in speed ([`Case::run_up_down`]),
//! and where the linear solution loses contact and so does not hold.

use gearhbm_case::{Branch, Case, Response};
use gearhbm_core::contact::{ContactModel, ContactSummary};
use gearhbm_core::model::GearModel;
use gearhbm_core::solution::Solution;
use gearhbm_core::solver::speed_grid;
use plotters::style::RGBColor;

use super::style::Band;

/// The shade of the speeds where the linear solution loses contact.
pub const INVALID: RGBColor = RGBColor(0xf6, 0xd8, 0xd8);

/// Legend text of [`INVALID`].
pub const INVALID_LABEL: &str = "linear model invalid (min d < 0: teeth would pull)";

/// The backlash model's response over a speed range.
#[derive(Clone, Debug)]
pub struct BacklashResponse {
    /// Total backlash `b_l`, m.
    pub backlash: f64,
    /// The solver, for legends (e.g. `galerkin E, N auto`).
    pub method: String,
    /// The branch from below the first contact-loss speed of the linear solution to the
    /// end of the range.
    pub branch: Branch,
    /// The runs up and down, or why they failed (e.g. no stable periodic response at a
    /// speed: quasi-periodic or chaotic motion), which leaves the branch drawable.
    pub runs: Result<Runs, String>,
}

/// A run-up and the run-down after it ([`Case::run_up_down`]) over one grid of speeds.
#[derive(Clone, Debug)]
pub struct Runs {
    /// The run-up, ascending speeds.
    pub up: Vec<Response>,
    /// The run-down, in the order it was run (descending speeds).
    pub down: Vec<Response>,
}

/// Whether the linear solution `s` loses contact (`min d < 0`).
pub fn contact_loss(model: &GearModel, s: &Solution) -> Result<bool, String> {
    ContactSummary::of(model, &ContactModel::Linear, &s.dte, s.subharmonic)
        .map(|c| c.contact_loss)
        .map_err(|e| format!("at {} rpm: {e}", s.speed_rpm))
}

/// The speed ranges (rpm) where `lost` holds on the ascending grid `speeds`: each run of
/// such grid speeds, widened to the midpoints towards its neighbours (the edges are
/// known to half a grid step), within the grid.
pub fn loss_ranges(speeds: &[f64], lost: &[bool]) -> Vec<(f64, f64)> {
    let n = speeds.len().min(lost.len());
    let mut out = Vec::new();
    let mut i = 0;
    while i < n {
        if !lost[i] {
            i += 1;
            continue;
        }
        let mut j = i;
        while j + 1 < n && lost[j + 1] {
            j += 1;
        }
        let from = if i > 0 {
            0.5 * (speeds[i - 1] + speeds[i])
        } else {
            speeds[i]
        };
        let to = if j + 1 < n {
            0.5 * (speeds[j] + speeds[j + 1])
        } else {
            speeds[j]
        };
        out.push((from, to));
        i = j + 1;
    }
    out
}

/// The bands of `ranges`, the first one labelled for the legend.
pub fn bands(ranges: &[(f64, f64)]) -> Vec<Band> {
    ranges
        .iter()
        .enumerate()
        .map(|(k, &(from, to))| Band {
            from,
            to,
            color: INVALID,
            label: if k == 0 {
                INVALID_LABEL.into()
            } else {
                String::new()
            },
        })
        .collect()
}

/// The backlash response of `case` (whose `[contact]` is the backlash model) over
/// `range` (rpm), given the linear solution's contact loss at the grid speeds
/// `linear`: the branch from the first speed with contact loss divided by 1.1 (or the
/// start of the range) to the end of the range, and runs up and down through `steps`
/// speeds from a tenth of the branch's span below its lowest speed to the end of the
/// range (a failed run is kept as [`BacklashResponse::runs`]'s error). `None` where the linear solution keeps contact over the whole range (the
/// backlash response connected to it is then the linear one). `progress` sees the
/// fraction of the branch done.
pub fn compute(
    case: &Case,
    linear: &[(f64, bool)],
    range: (f64, f64),
    steps: usize,
    method: String,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<Option<BacklashResponse>, String> {
    let ContactModel::Backlash(law) = *case.contact() else {
        return Err("the backlash response needs [contact] model = \"backlash\"".into());
    };
    let Some(first) = linear.iter().find(|(_, lost)| *lost).map(|(rpm, _)| *rpm) else {
        return Ok(None);
    };
    let from = (first / 1.1).max(range.0);
    let from = if from < first { from } else { range.0 };
    let branch = case
        .continue_branch(from, range.1, progress)
        .map_err(|e| e.to_string())?;
    let lowest = branch
        .points
        .iter()
        .map(|p| p.speed_rpm)
        .fold(from, f64::min);
    let start = (lowest - 0.1 * (range.1 - lowest)).max(range.0);
    let speeds = speed_grid(start, range.1, steps);
    let runs = case
        .run_up_down(&speeds)
        .map(|(up, down)| Runs { up, down })
        .map_err(|e| e.to_string());
    Ok(Some(BacklashResponse {
        backlash: law.backlash,
        method,
        branch,
        runs,
    }))
}

/// `b_l` for legends, in µm.
pub fn backlash_label(b: f64) -> String {
    if b.is_finite() {
        // to a thousandth of a µm, without trailing zeros
        format!("b_l = {} µm", (b * 1e9).round() / 1e3)
    } else {
        "b_l = ∞".into()
    }
}
