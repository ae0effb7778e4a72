//! `gearhbm figures CASE --out DIR`: the paper's figures for a case (src/plot), each as
//! SVG (and PNG with `--png`) with a CSV beside it. Everything is computed and rendered
//! first; the directory and files are written only when all of it succeeded.

use std::path::PathBuf;

use clap::Args;
use gearhbm_case::Case;
use gearhbm_core::contact::ContactModel;

use super::args::SolverArgs;
use super::error::{CliError, Result};
use super::progress::progress;
use crate::plot::fig7_10::{Axis, figure_bearing};
use crate::plot::{
    self, Figure, Skipped, accuracy, backlash, fig1, fig3, fig4, fig5b, fig6, run_up_down, section4,
};

/// Why the bearing figures (Figs. 5b, 6–10) are not drawn for a case without bearings.
pub const NO_BEARINGS: &str =
    "the case has no [bearings] (stiffness_x, stiffness_y, pair.mass_pinion, pair.mass_gear)";

/// The bearing figures, for the list of skipped ones.
pub const BEARING_FIGURES: [&str; 6] = [
    "Fig. 5b (natural frequencies against K_B/k_m)",
    "Fig. 6 (SDOF prediction vs 6DOF numerical)",
    "Fig. 7 (x_p per mesh order, K_B/k_m = 100)",
    "Fig. 8 (y_p per mesh order, K_B/k_m = 100)",
    "Fig. 9 (x_p per mesh order, K_B/k_m = 0.37)",
    "Fig. 10 (y_p per mesh order, K_B/k_m = 0.37)",
];

/// Bearing stiffness ratios of Fig. 5b.
pub const FIG5B_STEPS: usize = 120;

/// Torques of Fig. 11 (`--fig11`): a quarter to twice the design torque in steps of an
/// eighth, so the design torque itself is one of them.
pub const FIG11_TORQUES: usize = 15;

/// Arguments of `figures`.
#[derive(Args, Debug)]
pub struct FiguresArgs {
    /// Case file (TOML); needs [load] speed_rpm (the speed of Fig. 3 and the accuracy
    /// figure).
    pub case: PathBuf,
    /// Directory to write the figures to (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Also write each figure as PNG.
    #[arg(long)]
    pub png: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Speeds of the harmonic balance lines of Fig. 4 and Figs. 6-10 (at least 2).
    #[arg(long, default_value_t = 160)]
    pub steps: usize,
    /// Speeds of the time-domain markers of Fig. 4 (at least 2).
    #[arg(long, default_value_t = 40)]
    pub time_steps: usize,
    /// Speeds of the 6DOF markers of Figs. 6-10, per bearing stiffness ratio (at least 2).
    #[arg(long, default_value_t = 30)]
    pub sixdof_steps: usize,
    /// Also draw Fig. 11 (|y_p,n|/|x_p,n| against torque) from two cases with
    /// [mesh.stiffness] kind = "geometry", overlaid (e.g. a perfect involute and one with
    /// tip relief).
    #[arg(long, num_args = 2, value_names = ["CASE_A", "CASE_B"])]
    pub fig11: Option<Vec<PathBuf>>,
    /// Total backlash b_l along the line of action, m: Fig. 4 gains the backlash model's
    /// response and the run-up/run-down figure is drawn (as for a case with [contact]
    /// model = "backlash", whose backlash this replaces).
    #[arg(long, value_name = "B", allow_negative_numbers = true)]
    pub backlash: Option<f64>,
    #[command(flatten)]
    pub solver: SolverArgs,
}

/// Largest speed counts of the figures (their solves are kept for drawing): harmonic
/// balance lines (about a millisecond per speed), time-domain markers (about 5 ms per
/// speed) and 6DOF markers (about 30 ms per speed and stiffness ratio), each bounded to a
/// minute or two on the reference machine.
const MAX_STEPS: [usize; 3] = [100_000, 10_000, 2_000];

/// The figure of a case with backlash, for the list of skipped ones.
pub const RUN_FIGURE: &str = "run-up/run-down (backlash model)";

/// Why the backlash figures have nothing to add where the linear solution keeps contact.
pub const NO_CONTACT_LOSS: &str = "the linear solution keeps contact over the whole speed range of Fig. 4, where the backlash model's response is the linear one";

/// `case` with `--backlash B` applied: `[contact] model = "backlash"`, `backlash = B`.
fn with_backlash(case: Case, b: Option<f64>) -> Result<Case> {
    let Some(b) = b else { return Ok(case) };
    if !(b.is_finite() && b > 0.0) {
        return Err(CliError::flag(
            "--backlash",
            format!("must be a finite positive length in m, got {b}"),
        ));
    }
    Ok(case.with_all([
        ("contact.model", toml::Value::String("backlash".into())),
        ("contact.backlash", toml::Value::Float(b)),
    ])?)
}

/// The run-up/run-down figure of [`figure4_and_runs`].
pub enum RunFigure {
    /// Drawn (the case has the backlash model and the linear solution loses contact).
    Drawn(Figure),
    /// The case has the linear model.
    NotAsked,
    /// The backlash model, but the linear solution keeps contact over Fig. 4's range
    /// ([`NO_CONTACT_LOSS`]).
    NoContactLoss,
    /// A run failed (Fig. 4 has the branch all the same): why.
    Failed(String),
}

/// Fig. 4 of `case` (`steps` speeds of the lines, `time_steps` of the time-domain
/// markers, over [`fig4::speed_range`]); for `[contact] model =
/// "backlash"` with the backlash model's branch beside the linear curves, and the
/// run-up/run-down figure.
pub fn figure4_and_runs(
    case: &Case,
    name: &str,
    steps: usize,
    time_steps: usize,
    pb: &indicatif::ProgressBar,
) -> Result<(Figure, RunFigure)> {
    let model = case.model();
    let default = *case.options();
    pb.set_message("Fig. 4: speed sweep");
    let range = fig4::speed_range(model);
    let d4 = fig4::compute(model, &default, range, steps, time_steps, pb)?;
    let response = match case.contact() {
        ContactModel::Linear => None,
        ContactModel::Backlash(_) => {
            pb.set_message("Fig. 4: backlash branch, run-up and run-down");
            backlash::compute(
                case,
                &d4.linear_contact(),
                range,
                steps,
                plot::method_label(&default),
                &mut |_| true,
            )?
        }
    };
    let f4 = fig4::figure4(name, model, &d4, response.as_ref())?;
    let runs = match (&response, case.contact()) {
        (Some(r), _) => match &r.runs {
            Ok(runs) => {
                RunFigure::Drawn(run_up_down::figure_run_up_down(name, r, runs, &d4.default)?)
            }
            Err(e) => RunFigure::Failed(e.clone()),
        },
        (None, ContactModel::Linear) => RunFigure::NotAsked,
        (None, ContactModel::Backlash(_)) => RunFigure::NoContactLoss,
    };
    Ok((f4, runs))
}

/// Computes every figure this build can draw.
pub fn compute(a: &FiguresArgs) -> Result<(Vec<Figure>, Vec<Skipped>)> {
    for ((flag, v), max) in [
        ("--steps", a.steps),
        ("--time-steps", a.time_steps),
        ("--sixdof-steps", a.sixdof_steps),
    ]
    .into_iter()
    .zip(MAX_STEPS)
    {
        if !(2..=max).contains(&v) {
            return Err(CliError::flag(
                flag,
                format!("must be between 2 and {max}, got {v}"),
            ));
        }
    }
    let overrides = a.solver.overrides();
    let case = with_backlash(a.solver.apply(&Case::load(&a.case)?)?, a.backlash)?;
    let name = plot::case_name(&a.case);
    let default = *case.options();
    if case.speed_rpm().is_none() {
        // (the library's message offers a speed argument, which figures has not)
        return Err(CliError::Refused(format!(
            "{}: load.speed_rpm: figures needs [load] speed_rpm in the case file (the speed of Fig. 3 and the accuracy figure)",
            a.case.display()
        )));
    }
    let rpm = case.speed(None)?;
    let model = case.model();
    let accuracy_speeds = [rpm, 4.0 * rpm];
    let sixdof_solves = if case.bearings().is_some() {
        section4::RATIOS.len() * a.sixdof_steps
    } else {
        0
    };
    let pb = progress(
        (a.time_steps + 1 + accuracy_speeds.len() + sixdof_solves) as u64,
        "time-domain solves",
        a.quiet,
    );

    pb.set_message("Fig. 1");
    let f1 = fig1::figure1(&name, model)?;

    pb.set_message(format!("Fig. 3 at {rpm:.0} rpm"));
    let d3 = fig3::compute(model, &default, rpm)?;
    pb.inc(1);
    let f3 = fig3::figure3(&name, &d3)?;

    let range = fig4::speed_range(model);
    let (f4, runs) = figure4_and_runs(&case, &name, a.steps, a.time_steps, &pb)?;
    let mut skipped = Vec::new();
    let runs = match runs {
        RunFigure::Drawn(f) => Some(f),
        RunFigure::NotAsked => None,
        RunFigure::NoContactLoss => {
            skipped.push(Skipped {
                figure: RUN_FIGURE,
                reason: NO_CONTACT_LOSS.into(),
            });
            None
        }
        RunFigure::Failed(e) => {
            skipped.push(Skipped {
                figure: RUN_FIGURE,
                reason: format!("the run in speed failed (Fig. 4 has the branch): {e}"),
            });
            None
        }
    };

    let mut studies = Vec::new();
    for &r in &accuracy_speeds {
        pb.set_message(format!("accuracy vs N at {r:.0} rpm"));
        studies.push(
            crate::accuracy::study(model, r, &accuracy::ORDERS)
                .map_err(|source| gearhbm_case::CaseError::Solve { rpm: r, source })?,
        );
        pb.inc(1);
    }
    let fa = accuracy::figure_accuracy(&name, &studies)?;
    let mut figs = vec![f1, f3, f4, fa];
    figs.extend(runs);
    match case.bearings() {
        Some(b) => {
            figs.push(fig5b::figure5b(&name, model, b, fig5b::RANGE, FIG5B_STEPS)?);
            pb.set_message("Figs. 6-10: 6DOF shooting");
            let d = section4::compute(
                model,
                b,
                &section4::RATIOS,
                range,
                a.steps,
                a.sixdof_steps,
                &pb,
            )?;
            figs.push(fig6::figure6(&name, model, &d)?);
            for r in &d {
                figs.push(figure_bearing(&name, model, r, Axis::X)?);
                figs.push(figure_bearing(&name, model, r, Axis::Y)?);
            }
        }
        None => skipped.extend(BEARING_FIGURES.iter().map(|&figure| Skipped {
            figure,
            reason: NO_BEARINGS.into(),
        })),
    }
    if let Some(cases) = &a.fig11 {
        pb.set_message("Fig. 11: torque sweeps");
        figs.push(super::torque_sweep::figure11_pair(
            cases,
            FIG11_TORQUES,
            &overrides,
        )?);
    }
    pb.finish_and_clear();
    Ok((figs, skipped))
}

/// Runs `figures`: what to print on stdout (the files written, the figures skipped).
pub fn run(a: &FiguresArgs) -> Result<String> {
    let (figs, skipped) = compute(a)?;
    let mut files: Vec<(PathBuf, Vec<u8>)> = Vec::new();
    for f in &figs {
        files.extend(plot::files(f, &a.out, a.png)?);
    }
    std::fs::create_dir_all(&a.out).map_err(|source| CliError::Write {
        path: a.out.clone(),
        source,
    })?;
    let mut out = String::new();
    for (p, bytes) in &files {
        std::fs::write(p, bytes).map_err(|source| CliError::Write {
            path: p.clone(),
            source,
        })?;
        out.push_str(&format!("wrote {}\n", p.display()));
    }
    for s in &skipped {
        out.push_str(&format!("skipped {}: {}\n", s.figure, s.reason));
    }
    Ok(out)
}
