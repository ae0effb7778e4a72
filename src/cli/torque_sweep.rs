//! `gearhbm torque-sweep CASE --from T1 --to T2 --steps K`: the mesh stiffness
//! recomputed per torque from the gear geometry and the DTE (and bearing) mesh harmonics
//! at one speed for each (the paper's Fig. 11).

use std::path::{Path, PathBuf};

use clap::Args;
use gearhbm_case::Case;
use rayon::prelude::*;

use super::args::{DEFAULT_HARMONICS, RangeArgs, SolverArgs};
use super::error::{CliError, Result};
use super::output::{deliver_with, output_apart};
use crate::report::{number, optional};

/// Arguments of `torque-sweep`.
#[derive(Args, Debug)]
pub struct TorqueSweepArgs {
    /// Case file (TOML) with [mesh.stiffness] kind = "geometry".
    pub case: PathBuf,
    /// Pinion torques in N m.
    #[command(flatten)]
    pub range: RangeArgs,
    /// Pinion speed, rpm (default: [load] speed_rpm).
    #[arg(long, allow_negative_numbers = true)]
    pub speed_rpm: Option<f64>,
    /// DTE mesh harmonics per CSV row, H, whatever the order.
    #[arg(long, value_name = "H", default_value_t = DEFAULT_HARMONICS)]
    pub harmonics: usize,
    /// Write to this file instead of stdout.
    #[arg(long)]
    pub output: Option<PathBuf>,
    /// Also draw |x_p,n| and |y_p,n|/|x_p,n| against torque (Fig. 11) to FILE (SVG, or
    /// PNG when it ends in .png), with its data in FILE's stem .csv; needs [bearings].
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub solver: SolverArgs,
}

/// One torque's results.
pub struct TorqueRow {
    /// Pinion torque, N m.
    pub torque: f64,
    /// Harmonic order used.
    pub order: usize,
    /// Mean DTE, m.
    pub mean: f64,
    /// `|δ_n|`, m, `n = 1..N`.
    pub amp: Vec<f64>,
    /// With `[bearings]`: `|y_p,n| / |x_p,n|`, `n = 1..N` (absent where `x_p,n = 0`).
    pub ratio: Option<Vec<Option<f64>>>,
    /// With `[bearings]`: `|x_p,n|`, m, `n = 1..N`.
    pub xp: Option<Vec<f64>>,
}

fn check_torque(flag: &'static str, t: f64) -> Result<()> {
    if t.is_finite() && t > 0.0 {
        Ok(())
    } else {
        Err(CliError::flag(
            flag,
            format!("must be a positive finite pinion torque in N m, got {t:?}"),
        ))
    }
}

/// The case at pinion torque `t`, refused without the gear geometry.
pub fn at_torque(case: &Case, t: f64) -> Result<Case> {
    if case.mesh_geometry().is_none() {
        return Err(CliError::Refused(
            "this command needs the gear geometry: [mesh.stiffness] kind = \"geometry\" (tables of the other kinds hold for one torque only)"
                .into(),
        ));
    }
    Ok(case.at_torque(t)?)
}

/// The solves of `torque-sweep`, one per torque, at pinion speed `rpm`.
pub fn torque_rows(case: &Case, torques: &[f64], rpm: f64) -> Result<Vec<TorqueRow>> {
    torques
        .par_iter()
        .map(|&t| -> Result<TorqueRow> {
            let c = at_torque(case, t)?;
            let r = c.solve(rpm)?;
            let s = &r.solution;
            let n = s.order;
            let nu = s.subharmonic.max(1);
            Ok(TorqueRow {
                torque: t,
                order: n,
                mean: s.dte.mean,
                amp: (1..=n).map(|q| s.dte.amplitude(q)).collect(),
                ratio: r.bearings.as_ref().map(|b| b.yp_over_xp(n / nu, nu)),
                xp: r.bearings.as_ref().map(|b| {
                    (1..=n / nu)
                        .map(|q| {
                            let h = q * nu;
                            if h <= b.xp.harmonics() {
                                b.xp.amplitude(h)
                            } else {
                                0.0
                            }
                        })
                        .collect()
                }),
            })
        })
        .collect()
}

/// `torque_nm, order, dte_mean, dte_amp_1..H` and, with `[bearings]`,
/// `yp_over_xp_1..H` (`|y_p,n| / |x_p,n|` at mesh order `n`; empty where `x_p,n = 0`).
pub fn torque_csv(rows: &[TorqueRow], harmonics: usize, bearings: bool) -> Result<String> {
    let h = harmonics;
    let mut header = vec![
        "torque_nm".to_string(),
        "order".to_string(),
        "dte_mean".to_string(),
    ];
    header.extend((1..=h).map(|q| format!("dte_amp_{q}")));
    if bearings {
        header.extend((1..=h).map(|q| format!("yp_over_xp_{q}")));
    }
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(&header)?;
    for r in rows {
        let mut rec = vec![number(r.torque), r.order.to_string(), number(r.mean)];
        rec.extend((0..h).map(|j| number(r.amp.get(j).copied().unwrap_or(0.0))));
        if bearings {
            let ratio = r.ratio.as_deref().unwrap_or(&[]);
            rec.extend((0..h).map(|j| optional(ratio.get(j).copied().flatten())));
        }
        w.write_record(&rec)?;
    }
    let bytes = w.into_inner().map_err(|e| CliError::Plot(e.to_string()))?;
    String::from_utf8(bytes).map_err(|e| CliError::Plot(e.to_string()))
}

/// `(torque, |x_p,n|, |y_p,n|/|x_p,n|)` per torque, for Fig. 11 (refused without
/// `[bearings]`).
pub fn ratio_curves(label: &str, rows: &[TorqueRow]) -> Result<crate::plot::fig11::TorqueCurves> {
    let refused =
        || CliError::Refused("--plot draws |y_p,n|/|x_p,n|: the case needs [bearings]".into());
    let points = rows
        .iter()
        .map(|r| {
            let ratio = r.ratio.clone().ok_or_else(refused)?;
            let xp = r.xp.clone().ok_or_else(refused)?;
            Ok(crate::plot::fig11::TorquePoint {
                torque: r.torque,
                xp,
                ratio,
            })
        })
        .collect::<Result<_>>()?;
    Ok(crate::plot::fig11::TorqueCurves {
        label: label.into(),
        points,
    })
}

/// Most torques of `torque-sweep`: each recomputes the stiffness from the gear geometry
/// (tens of milliseconds) and its row is kept until the CSV is written.
pub const MAX_TORQUES: usize = 100_000;

/// Runs `torque-sweep`.
pub fn run(a: &TorqueSweepArgs) -> Result<String> {
    let case = a.solver.apply(&Case::load(&a.case)?)?;
    super::args::check_harmonics(a.harmonics)?;
    let torques = a.range.values(MAX_TORQUES, "torques", |flag, t| {
        check_torque(flag, t)?;
        gearhbm_core::limits::TORQUE.check(flag, t)?;
        Ok(())
    })?;
    let rpm = super::args::speed(&case, a.speed_rpm)?;
    // refuse a case without geometry (or a bad solver section) before any work
    at_torque(&case, torques[0])?.solver()?;
    let rows = torque_rows(&case, &torques, rpm)?;
    let h = super::args::csv_harmonics(a.harmonics, case.options());
    let text = torque_csv(&rows, h, case.bearings().is_some())?;
    let files = match &a.plot {
        Some(p) => plot_files(&a.case, &rows, rpm, p)?,
        None => Vec::new(),
    };
    output_apart(a.output.as_deref(), &files)?;
    deliver_with(text, a.output.as_deref(), files)
}

/// The files of `torque-sweep --plot FILE`: the figure and its CSV beside it.
fn plot_files(
    case_path: &Path,
    rows: &[TorqueRow],
    rpm: f64,
    path: &Path,
) -> Result<Vec<(PathBuf, Vec<u8>)>> {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .ok_or_else(|| CliError::flag("--plot", format!("{}: not a file name", path.display())))?;
    let name = crate::plot::case_name(case_path);
    let title = format!("{name}: Fig. 11, |x_p| and |y_p|/|x_p| against torque at {rpm:.0} rpm");
    let design = case_design_torque(case_path)?;
    let fig = crate::plot::fig11::figure11(&stem, &title, &[ratio_curves("", rows)?], design)?;
    let dir = path.parent().unwrap_or(Path::new(""));
    let png = crate::plot::is_png(path);
    let files = crate::plot::files(&fig, dir, png)?;
    Ok(files
        .into_iter()
        .filter(|(p, _)| !(png && p.extension().is_some_and(|e| e == "svg")))
        .collect())
}

/// `[load] torque_pinion` of the case file at `path` (the design torque marked in Fig. 11).
fn case_design_torque(path: &Path) -> Result<f64> {
    Ok(Case::load(path)?.input().torque_pinion)
}

/// Fig. 11 of `figures --fig11 A B`: case `A` (e.g. the perfect involute) and case `B`
/// (e.g. with tip relief) overlaid, over `steps` torques from a quarter to twice the
/// first case's `[load] torque_pinion` (the design torque, marked), each at its own
/// `[load]` speed.
pub fn figure11_pair(
    cases: &[PathBuf],
    steps: usize,
    overrides: &gearhbm_case::SolverOverrides,
) -> Result<crate::plot::Figure> {
    let mut curves = Vec::new();
    let mut t0 = None;
    let mut rpm = 0.0;
    for path in cases {
        let c = Case::load(path)?.with_solver(overrides)?;
        if c.mesh_geometry().is_none() {
            return Err(CliError::flag(
                "--fig11",
                format!(
                    "{}: Fig. 11 recomputes the stiffness per torque and needs the gear geometry, [mesh.stiffness] kind = \"geometry\"",
                    path.display()
                ),
            ));
        }
        let t = *t0.get_or_insert(c.input().torque_pinion);
        rpm = c.speed(None)?;
        let torques = gearhbm_core::solver::speed_grid(0.25 * t, 2.0 * t, steps);
        let rows = torque_rows(&c, &torques, rpm)?;
        curves.push(ratio_curves(&crate::plot::case_name(path), &rows)?);
    }
    let title =
        format!("Fig. 11, |x_p| and |y_p|/|x_p| per mesh order against torque at {rpm:.0} rpm");
    Ok(crate::plot::fig11::figure11(
        "fig11_yp_over_xp_torque",
        &title,
        &curves,
        t0.unwrap_or(0.0),
    )?)
}
