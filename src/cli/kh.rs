//! `gearhbm kh CASE`: the harmonic matrix `K_h` and its right-hand side at one speed.

use std::path::PathBuf;

use clap::Args;
use gearhbm_case::{Case, CaseError};

use super::args::SolverArgs;
use super::error::{CliError, Result};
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

/// Largest order `kh` prints: its JSON holds `(2N+1)²` numbers, 4 million (about 90 MB
/// of text) at `N = 1000`.
pub const MAX_KH_ORDER: usize = 1000;

fn check_kh_order(flag: &'static str, n: usize) -> Result<()> {
    if n <= MAX_KH_ORDER {
        return Ok(());
    }
    let d = 2.0 * n as f64 + 1.0;
    Err(CliError::flag(
        flag,
        format!(
            "N = {n}: the JSON of K_h would hold {:.3e} numbers (about {}); kh prints orders up to {MAX_KH_ORDER}",
            d * d,
            gearhbm_core::limits::bytes(22.0 * d * d)
        ),
    ))
}

/// Runs `kh`: the JSON of `K_h` (N/m) and its right-hand side (N).
pub fn run(a: &KhArgs) -> Result<String> {
    let case = a.solver.apply(&Case::load(&a.case)?)?;
    let rpm = super::args::speed(&case, a.speed_rpm)?;
    if let gearhbm_core::hbm::Order::Given(n) = case.options().order {
        check_kh_order("--order", n)?;
    }
    let solver = case.solver()?;
    let sys = solver
        .harmonic_system(rpm)
        .map_err(|source| CaseError::Solve { rpm, source })?;
    check_kh_order("--max-order", sys.order)?;
    let v = kh_json(&sys, rpm, solver.options().method.name());
    Ok(format!("{}\n", serde_json::to_string_pretty(&v)?))
}
