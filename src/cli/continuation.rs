//! `gearhbm continue CASE --from R1 --to R2`: the branch of periodic solutions of the
//! backlash model, followed through its folds, each point with its stability
//! (docs/contact.md).

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use gearhbm_case::{
    AttractorOptions, Branch, BranchPoint, Case, DEFAULT_MAX_POINTS, Outputs, SweepOptions,
};
use gearhbm_core::contact::shooting::ContactOrbit;
use serde_json::{Value, json};

use super::args::{DEFAULT_HARMONICS, SolverArgs, csv_harmonics};
use super::error::{CliError, Result};
use super::output::{deliver_with, write_files};
use super::progress::progress;
use crate::plot;
use crate::report::{contact_json, mesh_hz, number, optional, series_json};

/// Output format of `continue`.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum BranchFormat {
    /// One row per branch point (columns in docs/cli.md).
    #[default]
    Csv,
    /// The branch with its folds, period doublings and points.
    Json,
}

/// Arguments of `continue`.
#[derive(Args, Debug)]
pub struct ContinueArgs {
    /// Case file (TOML) with [contact] model = "backlash".
    pub case: PathBuf,
    /// Start speed, rpm: the branch starts at the solution reached there from the linear
    /// one (where Newton from it fails, at the orbit `solve` reports there).
    #[arg(long, allow_negative_numbers = true)]
    pub from: f64,
    /// End speed, rpm: the branch ends when the speed reaches it (it may pass beyond
    /// --from on the way, through a fold).
    #[arg(long, allow_negative_numbers = true)]
    pub to: f64,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    pub format: BranchFormat,
    /// Write to this file instead of stdout.
    #[arg(long)]
    pub output: Option<PathBuf>,
    /// DTE harmonics per CSV row, H, whatever the order.
    #[arg(long, value_name = "H", default_value_t = DEFAULT_HARMONICS)]
    pub harmonics: usize,
    /// Draw mesh order 1 of the branch against speed (stable solid, unstable dashed, the
    /// linear model beside it, folds marked) to FILE (SVG, or PNG when it ends in .png),
    /// with its data in FILE's stem .csv; without --output nothing goes to stdout.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    /// Most points of the branch, at least 2. A branch that stops at this limit before
    /// --to is written as it is, with a warning on stderr.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_MAX_POINTS as i64, allow_negative_numbers = true)]
    pub max_points: i64,
    /// Start from attractor K of `gearhbm attractors CASE --speed-rpm R1` (its default
    /// grid) instead of the orbit reached from the linear solution: a period-2 orbit, or
    /// the second of two stable orbits. The branch has that orbit's period.
    #[arg(long, value_name = "K", allow_negative_numbers = true)]
    pub from_attractor: Option<i64>,
    /// The census grid of --from-attractor, G × G starts (as `attractors --grid`).
    #[arg(
        long,
        value_name = "G",
        default_value_t = 15,
        allow_negative_numbers = true,
        requires = "from_attractor"
    )]
    pub grid: i64,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    #[command(flatten)]
    pub solver: SolverArgs,
}

/// Speeds of the linear curve drawn beside the branch.
const LINEAR_SPEEDS: usize = 240;

/// Runs `continue`.
pub fn run(a: &ContinueArgs) -> Result<String> {
    let case = Case::load(&a.case)?.with_solver(&a.solver.overrides())?;
    if a.harmonics == 0 {
        return Err(CliError::flag("--harmonics", "must be at least 1"));
    }
    let max_points = usize::try_from(a.max_points)
        .ok()
        .filter(|&n| n >= 2)
        .ok_or_else(|| {
            CliError::flag(
                "--max-points",
                format!("a branch needs at least 2 points, got {}", a.max_points),
            )
        })?;
    let plot_csv = match &a.plot {
        Some(p) => Some(super::sweep::plot_csv_path(Some(p), a.output.as_deref())?),
        None => None,
    };
    let pb = progress(1000, "of the speed range", a.quiet);
    pb.set_message("continuation");
    let mut step = |f: f64| {
        pb.set_position((1000.0 * f) as u64);
        true
    };
    let branch = match a.from_attractor {
        None => case.continue_branch_with(a.from, a.to, max_points, &mut step)?,
        Some(k) => {
            let start = attractor(&case, a, k)?;
            case.continue_branch_from(&start, a.to, max_points, &mut step)?
        }
    };
    pb.finish_and_clear();
    if let Some(w) = branch.end.warning(a.to, branch.points.len()) {
        eprintln!("warning: {w}");
    }
    let h = csv_harmonics(a.harmonics, case.options()).min(branch.order);
    let text = match a.format {
        BranchFormat::Csv => branch_csv(&case, &branch, h)?,
        BranchFormat::Json => format!(
            "{}\n",
            serde_json::to_string_pretty(&branch_json(&case, &branch))?
        ),
    };
    let print = a.plot.is_none() || a.output.is_some();
    let mut files = Vec::new();
    if let (Some(p), Some(Some(csv))) = (&a.plot, plot_csv) {
        files = plot_files(a, &case, &branch, p, csv)?;
    }
    if !print {
        write_files(&files)?;
        for (p, _) in &files {
            eprintln!("wrote {}", p.display());
        }
        return Ok(String::new());
    }
    deliver_with(text, a.output.as_deref(), files)
}

/// Attractor `k` of the default census at `--from`, checked against `--subharmonic`.
fn attractor(case: &Case, a: &ContinueArgs, k: i64) -> Result<ContactOrbit> {
    let points = usize::try_from(a.grid)
        .ok()
        .filter(|g| (2..=1000).contains(g))
        .ok_or_else(|| CliError::flag("--grid", format!("must be 2 to 1000, got {}", a.grid)))?;
    let opts = AttractorOptions {
        points,
        ..AttractorOptions::default()
    };
    let census = case.attractors(a.from, &opts)?;
    let n = census.attractors.len();
    let Some(found) = usize::try_from(k)
        .ok()
        .and_then(|i| census.attractors.get(i))
    else {
        return Err(CliError::flag(
            "--from-attractor",
            format!(
                "{k} is not an attractor at {} rpm: there are {n}, numbered from 0 (gearhbm attractors CASE --speed-rpm {} --grid {points} lists them)",
                a.from, a.from
            ),
        ));
    };
    let orbit = found.orbit.clone();
    if let Some(nu) = a.solver.subharmonic
        && usize::try_from(nu).ok() != Some(orbit.subharmonic)
    {
        return Err(CliError::flag(
            "--subharmonic",
            format!(
                "{nu} differs from the period of attractor {k}, {} mesh cycles (leave it out: the branch takes the attractor's)",
                orbit.subharmonic
            ),
        ));
    }
    Ok(orbit)
}

fn stable(p: &BranchPoint) -> String {
    match &p.stability {
        Some(s) => u8::from(s.stable).to_string(),
        None => String::new(),
    }
}

/// `point, speed_rpm, mesh_hz, stable, max_floquet_multiplier, fold, dte_mean,
/// dte_amp_1..H, min_deflection, drive_fraction, separated_fraction, back_fraction`.
pub fn branch_csv(case: &Case, b: &Branch, h: usize) -> Result<String> {
    let mut header: Vec<String> = [
        "point",
        "speed_rpm",
        "mesh_hz",
        "stable",
        "max_floquet_multiplier",
        "fold",
        "dte_mean",
    ]
    .map(String::from)
    .to_vec();
    header.extend((1..=h).map(|q| format!("dte_amp_{q}")));
    header.extend(
        [
            "min_deflection",
            "drive_fraction",
            "separated_fraction",
            "back_fraction",
        ]
        .map(String::from),
    );
    let zp = case.input().pair.pinion_teeth;
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(&header)?;
    for (i, p) in b.points.iter().enumerate() {
        let mut rec = vec![
            i.to_string(),
            number(p.speed_rpm),
            number(mesh_hz(zp, p.speed_rpm)),
            stable(p),
            optional(p.stability.as_ref().map(|s| s.max_multiplier)),
            u8::from(p.fold).to_string(),
            number(p.dte.mean),
        ];
        rec.extend((1..=h).map(|q| {
            number(if q <= p.dte.harmonics() {
                p.dte.amplitude(q)
            } else {
                0.0
            })
        }));
        let c = &p.contact;
        rec.extend(
            [
                c.min_deflection,
                c.drive_fraction,
                c.separated_fraction,
                c.back_fraction,
            ]
            .map(number),
        );
        w.write_record(&rec)?;
    }
    let bytes = w.into_inner().map_err(|e| CliError::Plot(e.to_string()))?;
    String::from_utf8(bytes).map_err(|e| CliError::Plot(e.to_string()))
}

/// The branch as JSON: method, order, the special points and every point.
pub fn branch_json(case: &Case, b: &Branch) -> Value {
    let zp = case.input().pair.pinion_teeth;
    json!({
        "method": b.method.name(),
        "order": b.order,
        "subharmonic": b.subharmonic,
        "complete": b.complete,
        "end": b.end.name(),
        "error_estimate": b.error_estimate,
        "converged": b.converged,
        "folds_rpm": b.folds,
        "period_doublings_rpm": b.period_doublings,
        "branch_point_rpm": b.branch_point,
        "points": b.points.iter().enumerate().map(|(i, p)| json!({
            "point": i,
            "speed_rpm": p.speed_rpm,
            "mesh_frequency_hz": mesh_hz(zp, p.speed_rpm),
            "stable": p.stability.as_ref().map(|s| s.stable),
            "max_floquet_multiplier": p.stability.as_ref().map(|s| s.max_multiplier),
            "fold": p.fold,
            "order": p.order,
            "error_estimate": p.error_estimate,
            "dte": series_json(&p.dte),
            "contact": contact_json(&p.contact),
        })).collect::<Vec<_>>(),
    })
}

/// The branch figure and its CSV, with the linear model's curve over the speeds the
/// branch visits.
fn plot_files(
    a: &ContinueArgs,
    case: &Case,
    branch: &Branch,
    path: &Path,
    csv: PathBuf,
) -> Result<Vec<(PathBuf, Vec<u8>)>> {
    let (lo, hi) = branch
        .points
        .iter()
        .fold((f64::INFINITY, 0.0_f64), |(l, h), p| {
            (l.min(p.speed_rpm), h.max(p.speed_rpm))
        });
    let linear = case.linear()?;
    let speeds = gearhbm_core::solver::speed_grid(lo, hi, LINEAR_SPEEDS);
    let lin = linear.sweep(
        &speeds,
        &SweepOptions {
            outputs: Outputs::Dte,
            ..SweepOptions::default()
        },
    )?;
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .ok_or_else(|| CliError::flag("--plot", format!("{}: not a file name", path.display())))?;
    let fig = plot::branch::figure_of(&stem, &plot::case_name(&a.case), case, branch, &lin)?;
    let image = plot::image_at(path, &fig.svg)?;
    Ok(vec![
        (path.to_path_buf(), image),
        (csv, fig.csv.into_bytes()),
    ])
}
