//! `gearhbm sweep CASE --from R1 --to R2 --steps K`: DTE (and bearing) mesh harmonics
//! over a speed range, streamed row by row.

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use gearhbm_case::{Case, Outputs, SweepOptions};
use gearhbm_core::response::Response;
use gearhbm_core::solution::Solution;

use super::args::{DEFAULT_HARMONICS, RangeArgs, SolverArgs};
use super::error::{CliError, Result};
use super::model_arg::ModelArg;
use super::output::{TextOut, same_file, write_files};
use super::progress::progress;
use crate::plot::{self, style::Scale};
use crate::report::{SweepColumns, solve_json};

/// Output format of `sweep`.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum SweepFormat {
    /// One row per speed (columns in docs/cli.md).
    #[default]
    Csv,
    /// An array of `solve` JSON objects.
    Json,
}

/// Arguments of `sweep`.
#[derive(Args, Debug)]
pub struct SweepArgs {
    /// Case file (TOML).
    pub case: PathBuf,
    #[command(flatten)]
    pub range: RangeArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    pub format: SweepFormat,
    /// Write to this file instead of stdout (streamed; on an error nothing is left).
    #[arg(long)]
    pub output: Option<PathBuf>,
    /// DTE mesh harmonics per CSV row, H (x_p: 2H, y_p: 3H), whatever the order.
    #[arg(long, value_name = "H", default_value_t = DEFAULT_HARMONICS)]
    pub harmonics: usize,
    /// Draw mesh orders 1-4 against speed to FILE (SVG, or PNG when it ends in .png),
    /// with the plotted data in FILE's stem .csv; without --output nothing goes to stdout.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    /// Linear amplitude axis of --plot (default: logarithmic).
    #[arg(long)]
    pub linear: bool,
    /// Add the largest Floquet multiplier per speed (time-domain monodromy).
    #[arg(long)]
    pub stability: bool,
    /// Which equations to solve.
    #[arg(long, value_enum, default_value_t)]
    pub model: ModelArg,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    #[command(flatten)]
    pub solver: SolverArgs,
}

/// Text held in memory for stdout before refusing a sweep (use `--output` beyond).
const STDOUT_LIMIT_BYTES: f64 = 2.0e9;
/// Bytes per CSV cell, generous (shortest round-trip numbers are at most 24 characters).
const CELL_BYTES: f64 = 24.0;

/// Most speeds of a sweep with `--plot`, whose solutions are kept for the figure.
pub const MAX_PLOT_STEPS: usize = 100_000;

/// Runs `sweep`.
pub fn run(a: &SweepArgs) -> Result<String> {
    let case = a.solver.apply(&Case::load(&a.case)?)?;
    let speeds = a.range.speeds(case.model())?;
    super::args::check_harmonics(a.harmonics)?;
    if a.plot.is_some() && speeds.len() > MAX_PLOT_STEPS {
        return Err(CliError::flag(
            "--steps",
            format!(
                "{} speeds with --plot: the figure keeps every speed's solution in memory and has no more pixels than that; the limit is {MAX_PLOT_STEPS}",
                speeds.len()
            ),
        ));
    }
    if a.plot.is_some() && a.model == ModelArg::Sixdof {
        return Err(CliError::Refused(
            "--plot draws the SDOF sweep; it is not available with --model 6dof".into(),
        ));
    }
    let plot_csv = plot_csv_path(a.plot.as_deref(), a.output.as_deref())?;
    let columns = SweepColumns {
        harmonics: super::args::csv_harmonics(a.harmonics, case.options()),
        bearings: case.bearings().is_some(),
        stability: a.stability,
        backlash: matches!(
            case.contact(),
            gearhbm_core::contact::ContactModel::Backlash(_)
        ),
    };
    let print = a.plot.is_none() || a.output.is_some();
    if print && a.output.is_none() {
        let cells = match a.format {
            SweepFormat::Csv => columns.header().len() as f64,
            // every solve object: the DTE, per pair loads (2N) and friction (3N), the
            // bearings (2N, 3N, 2N, 3N), each with cos, sin, amplitude, phase
            SweepFormat::Json => 100.0 + 64.0 * largest_order(case.options()) as f64,
        };
        let bytes = speeds.len() as f64 * cells * CELL_BYTES;
        if bytes > STDOUT_LIMIT_BYTES {
            return Err(CliError::flag(
                "--steps",
                format!(
                    "{} speeds would hold about {:.1} GB of text in memory before printing; give --output FILE, which streams the rows",
                    speeds.len(),
                    bytes / 1e9
                ),
            ));
        }
    }
    let options = SweepOptions {
        stability: a.stability,
        // JSON rows are whole solve objects; a CSV prints H harmonics, 2H of x, 3H of y
        outputs: if a.format == SweepFormat::Json {
            Outputs::All
        } else if columns.bearings {
            Outputs::Truncated {
                harmonics: a.harmonics,
            }
        } else {
            Outputs::Dte
        },
        model: a.model.into(),
        ..SweepOptions::default()
    };
    let mut out = TextOut::new(if print { a.output.as_deref() } else { None })?;
    let mut first = true;
    match a.format {
        SweepFormat::Csv if print => out.push(&csv_line(&columns.header())?)?,
        SweepFormat::Json if print => out.push("[\n")?,
        _ => {}
    }
    let mut plotted: Vec<Solution> = Vec::new();
    let pb = progress(speeds.len() as u64, "speeds", a.quiet);
    pb.set_message("sweep");
    let model = case.model();
    // each response becomes its plotted solution and its text on the worker threads;
    // the writing (in speed order) is all that is left serial
    let format = |r: Response| -> std::result::Result<(Option<Solution>, Option<String>), String> {
        let plotted = a.plot.is_some().then(|| {
            let mut s = r.solution.clone();
            // the plot draws mesh orders 1-4 only
            let keep = plot::sweep::ORDERS * s.subharmonic.max(1);
            s.dte = s.dte.truncated(keep.min(s.dte.harmonics()));
            s
        });
        let text = match a.format {
            _ if !print => None,
            SweepFormat::Csv => Some(columns.line(model, &r)),
            SweepFormat::Json => Some(
                serde_json::to_string_pretty(&solve_json(model, &r)).map_err(|e| e.to_string())?,
            ),
        };
        Ok((plotted, text))
    };
    case.sweep_map_each(&speeds, &options, format, |(s, text)| {
        pb.inc(1);
        if let Some(s) = s {
            plotted.push(s);
        }
        let Some(text) = text else {
            return Ok(());
        };
        let text = match a.format {
            SweepFormat::Json => {
                let sep = if first { "" } else { ",\n" };
                first = false;
                format!("{sep}{text}")
            }
            SweepFormat::Csv => text,
        };
        out.push(&text).map_err(|e| e.to_string())
    })?;
    pb.finish_and_clear();
    if a.format == SweepFormat::Json && print {
        out.push("\n]\n")?;
    }
    let mut files = Vec::new();
    if let (Some(p), Some(csv)) = (&a.plot, plot_csv) {
        files = plot_files(a, &case, &plotted, p, csv)?;
    }
    write_files(&files)?;
    if !print {
        for (p, _) in &files {
            eprintln!("wrote {}", p.display());
        }
    }
    out.finish()
}

/// The largest order a solve of these options returns.
fn largest_order(o: &gearhbm_core::hbm::SolverOptions) -> usize {
    match o.order {
        gearhbm_core::hbm::Order::Given(n) => n,
        gearhbm_core::hbm::Order::Auto { max_order, .. } => max_order,
    }
}

/// One CSV record as a line.
fn csv_line(fields: &[String]) -> Result<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(fields)?;
    let bytes = w.into_inner().map_err(|e| CliError::Plot(e.to_string()))?;
    String::from_utf8(bytes).map_err(|e| CliError::Plot(e.to_string()))
}

/// The CSV beside `--plot FILE`, if given ([`csv_beside`]).
pub(super) fn plot_csv_path(plot: Option<&Path>, output: Option<&Path>) -> Result<Option<PathBuf>> {
    plot.map(|p| csv_beside(p, output)).transpose()
}

/// The CSV beside the figure `path` (refused when it would overwrite the figure, or when
/// `--output` is the figure or that CSV).
pub(super) fn csv_beside(path: &Path, output: Option<&Path>) -> Result<PathBuf> {
    let csv = path.with_extension("csv");
    if let Some(o) = output
        && same_file(o, path)
    {
        return Err(CliError::flag(
            "--output",
            format!(
                "{} is the --plot file itself; give each output its own file",
                o.display()
            ),
        ));
    }
    if same_file(&csv, path) || output.is_some_and(|o| same_file(o, &csv)) {
        return Err(CliError::flag(
            "--plot",
            format!(
                "{}: its data go to {}, which is the plot or --output itself; choose another name",
                path.display(),
                csv.display()
            ),
        ));
    }
    Ok(csv)
}

/// The resonances within the swept speeds, for the plot: from the lowest speed whose
/// resonances the pencil resolves
/// ([`gearhbm_core::sweep::resonance::lowest_rpm`]; none below it are marked).
fn resonances_within(
    case: &Case,
    sols: &[Solution],
) -> Result<Vec<gearhbm_core::sweep::resonance::Resonance>> {
    let (lo, hi) = sols.iter().fold((f64::INFINITY, 0.0_f64), |(l, h), s| {
        (l.min(s.speed_rpm), h.max(s.speed_rpm))
    });
    let nu = case.options().subharmonic;
    let lo = lo.max(gearhbm_core::sweep::resonance::lowest_rpm(case.model(), nu));
    if sols.is_empty() || lo > hi {
        return Ok(Vec::new());
    }
    Ok(case.resonances(lo, hi)?)
}

/// The figure (SVG, or PNG when FILE ends in `.png`) and its CSV, rendered in memory.
fn plot_files(
    a: &SweepArgs,
    case: &Case,
    sols: &[Solution],
    path: &Path,
    csv: PathBuf,
) -> Result<Vec<(PathBuf, Vec<u8>)>> {
    let scale = if a.linear { Scale::Linear } else { Scale::Log };
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .ok_or_else(|| CliError::flag("--plot", format!("{}: not a file name", path.display())))?;
    let resonances = resonances_within(case, sols)?;
    let fig = plot::sweep::figure_of(
        &stem,
        &plot::case_name(&a.case),
        &plot::method_label(case.options()),
        case.model(),
        case.bearings(),
        sols,
        &resonances,
        scale,
    )?;
    let image = plot::image_at(path, &fig.svg)?;
    Ok(vec![
        (path.to_path_buf(), image),
        (csv, fig.csv.into_bytes()),
    ])
}
