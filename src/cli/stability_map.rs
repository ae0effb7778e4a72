//! `gearhbm stability-map CASE --from R1 --to R2 --steps K --param KEY --values A:B:M`:
//! the largest Floquet multiplier of the SDOF equation over speed × one case key
//! (docs/stability.md), as CSV and optionally as a figure.

use std::path::{Path, PathBuf};

use clap::Args;
use gearhbm_case::{Case, StabilityMap};

use super::args::RangeArgs;
use super::error::{CliError, Result};
use super::output::{deliver_with, write_files};
use crate::report::number;

/// `--values A:B:M`: `M` values evenly spaced from `A` to `B` inclusive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ValueRange {
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// How many (at least 1; 1 needs `from = to`).
    pub count: usize,
}

fn value_range(s: &str) -> std::result::Result<ValueRange, String> {
    let parts: Vec<&str> = s.split(':').collect();
    let [a, b, m] = parts.as_slice() else {
        return Err(format!(
            "\"{s}\": give A:B:M (first value, last value, how many)"
        ));
    };
    let num = |t: &str| {
        t.trim()
            .parse::<f64>()
            .map_err(|_| format!("\"{t}\" in \"{s}\" is not a number"))
    };
    let count = m
        .trim()
        .parse::<usize>()
        .map_err(|_| format!("\"{m}\" in \"{s}\": M must be a whole number of values"))?;
    Ok(ValueRange {
        from: num(a)?,
        to: num(b)?,
        count,
    })
}

impl ValueRange {
    /// The values.
    pub fn values(&self) -> Result<Vec<f64>> {
        if !(self.from.is_finite() && self.to.is_finite()) {
            return Err(CliError::flag("--values", "A and B must be finite numbers"));
        }
        if self.count == 0 {
            return Err(CliError::flag("--values", "M must be at least 1"));
        }
        if self.count == 1 && self.from != self.to {
            return Err(CliError::flag(
                "--values",
                "M = 1 gives one value: A and B must then be equal",
            ));
        }
        Ok(gearhbm_core::solver::speed_grid(
            self.from, self.to, self.count,
        ))
    }
}

/// Arguments of `stability-map`.
#[derive(Args, Debug)]
pub struct StabilityMapArgs {
    /// Case file (TOML).
    pub case: PathBuf,
    /// Pinion speeds in rpm.
    #[command(flatten)]
    pub range: RangeArgs,
    /// The case key to vary: its dotted name (mesh.friction_coefficient) or an unambiguous
    /// last component (friction_coefficient; damping_ratio means mesh.damping_ratio).
    /// Keys that cannot change the SDOF stability (bearings, masses, solver, speed) are
    /// refused.
    #[arg(long, value_name = "KEY")]
    pub param: String,
    /// Values of KEY: M values evenly spaced from A to B inclusive, in the key's case-file
    /// unit.
    #[arg(long, value_name = "A:B:M", value_parser = value_range, allow_hyphen_values = true)]
    pub values: ValueRange,
    /// Write the CSV to this file instead of stdout.
    #[arg(long)]
    pub output: Option<PathBuf>,
    /// Draw the map to FILE (SVG, or PNG when it ends in .png): colour map, stability
    /// boundary, tongues labelled by their resonance; the CSV goes beside it with FILE's
    /// stem, and without --output nothing goes to stdout.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
}

/// Grid points held before refusing (about 40 bytes of CSV and 32 bytes of map each).
const MAX_POINTS: usize = 10_000_000;

/// `speed_rpm,KEY,max_floquet_multiplier`, the speeds of the first value, then of the
/// next, … (KEY is the dotted name).
pub fn map_csv(map: &StabilityMap) -> Result<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(["speed_rpm", map.key.as_str(), "max_floquet_multiplier"])?;
    for (i, &v) in map.values.iter().enumerate() {
        for (j, &r) in map.speeds_rpm.iter().enumerate() {
            w.write_record([number(r), number(v), number(map.at(i, j))])?;
        }
    }
    let bytes = w.into_inner().map_err(|e| CliError::Plot(e.to_string()))?;
    String::from_utf8(bytes).map_err(|e| CliError::Plot(e.to_string()))
}

/// Runs `stability-map`.
pub fn run(a: &StabilityMapArgs) -> Result<String> {
    let case = Case::load(&a.case)?;
    let speeds = a.range.speeds(case.model())?;
    let values = a.values.values()?;
    if speeds.len().saturating_mul(values.len()) > MAX_POINTS {
        return Err(CliError::flag(
            "--steps",
            format!(
                "{} × {} grid points: at most {MAX_POINTS}; use fewer speeds or values",
                speeds.len(),
                values.len()
            ),
        ));
    }
    let map = case.stability_map(&speeds, &a.param, &values)?;
    let text = map_csv(&map)?;
    match &a.plot {
        Some(p) => {
            let files = plot_files(&a.case, &map, &text, p, a.output.as_deref())?;
            if a.output.is_none() {
                // the plot's CSV is the table; nothing for stdout, the files named on
                // stderr as `sweep --plot` names them
                write_files(&files)?;
                for (p, _) in &files {
                    eprintln!("wrote {}", p.display());
                }
                return Ok(String::new());
            }
            deliver_with(text, a.output.as_deref(), files)
        }
        None => deliver_with(text, a.output.as_deref(), Vec::new()),
    }
}

/// The figure and the map's CSV beside it (refused when that would overwrite the plot or
/// `--output`).
fn plot_files(
    case_path: &Path,
    map: &StabilityMap,
    csv: &str,
    path: &Path,
    output: Option<&Path>,
) -> Result<Vec<(PathBuf, Vec<u8>)>> {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .ok_or_else(|| CliError::flag("--plot", format!("{}: not a file name", path.display())))?;
    let csv_path = super::sweep::csv_beside(path, output)?;
    let fig =
        crate::plot::stability_map::figure_map(&stem, &crate::plot::case_name(case_path), map)?;
    let image = crate::plot::image_at(path, &fig.svg)?;
    Ok(vec![
        (path.to_path_buf(), image),
        (csv_path, csv.as_bytes().to_vec()),
    ])
}
