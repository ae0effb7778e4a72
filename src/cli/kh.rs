//! `gearhbm kh CASE`: the harmonic matrix `K_h` and its right-hand side at one speed.

use std::path::PathBuf;

use clap::Args;
use gearhbm_case::{Case, CaseError};

use super::args::SolverArgs;
use super::error::Result;
use crate::report::kh_json;

/// Arguments of `kh`.
#[derive(Args, Debug)]
pub struct KhArgs {
    /// Case file (TOML).
    pub case: PathBuf,
    /// Pinion speed, rpm (default: [load] speed_rpm).
    #[arg(long, allow_negative_numbers = true)]
    pub speed_rpm: Option<f64>,
    #[command(flatten)]
    pub solver: SolverArgs,
}

/// Runs `kh`: the JSON of `K_h` (N/m) and its right-hand side (N).
pub fn run(a: &KhArgs) -> Result<String> {
    let case = Case::load(&a.case)?.with_solver(&a.solver.overrides())?;
    let rpm = case.speed(a.speed_rpm)?;
    let solver = case.solver()?;
    let sys = solver
        .harmonic_system(rpm)
        .map_err(|source| CaseError::Solve { rpm, source })?;
    let v = kh_json(&sys, rpm, solver.options().method.name());
    Ok(format!("{}\n", serde_json::to_string_pretty(&v)?))
}
