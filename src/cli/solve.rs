//! `gearhbm solve CASE`: the periodic response at one speed.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use gearhbm_case::Case;

use super::args::SolverArgs;
use super::error::Result;
use super::model_arg::ModelArg;
use crate::report::{solve_json, solve_text};

/// Output format of `solve`.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum SolveFormat {
    /// A summary for reading.
    #[default]
    Text,
    /// The JSON object of docs/cli.md.
    Json,
}

/// Arguments of `solve`.
#[derive(Args, Debug)]
pub struct SolveArgs {
    /// Case file (TOML).
    pub case: PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    pub format: SolveFormat,
    /// Pinion speed, rpm (default: [load] speed_rpm).
    #[arg(long, allow_negative_numbers = true)]
    pub speed_rpm: Option<f64>,
    /// Which equations to solve.
    #[arg(long, value_enum, default_value_t)]
    pub model: ModelArg,
    #[command(flatten)]
    pub solver: SolverArgs,
}

/// Runs `solve`; returns the text for stdout.
pub fn run(a: &SolveArgs) -> Result<String> {
    let case = a.solver.apply(&Case::load(&a.case)?)?;
    let rpm = super::args::speed(&case, a.speed_rpm)?;
    let r = match a.model {
        ModelArg::Sdof => case.solve(rpm)?,
        ModelArg::Sixdof => case.solve_sixdof(rpm)?,
    };
    Ok(match a.format {
        SolveFormat::Json => format!(
            "{}\n",
            serde_json::to_string_pretty(&solve_json(case.model(), &r))?
        ),
        SolveFormat::Text => solve_text(case.model(), &r),
    })
}
