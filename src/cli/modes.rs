//! `gearhbm modes CASE`: natural frequencies and critical speeds.

use std::path::PathBuf;

use clap::Args;
use gearhbm_case::Case;

use super::error::{CliError, Result};
use crate::report::modes_json;

/// Arguments of `modes`.
#[derive(Args, Debug)]
pub struct ModesArgs {
    /// Case file (TOML).
    pub case: PathBuf,
    /// Mesh orders 1..ORDERS to list critical speeds for (at least 1).
    #[arg(long, default_value_t = 4)]
    pub orders: usize,
    /// Relative half-width of the band around each critical speed, 0 <= margin < 1.
    #[arg(long, default_value_t = 0.1, allow_negative_numbers = true)]
    pub margin: f64,
}

/// Most mesh orders `modes` lists.
pub const MAX_ORDERS: usize = 1000;

/// Runs `modes`: JSON with frequencies in Hz and speeds in rpm.
pub fn run(a: &ModesArgs) -> Result<String> {
    if a.orders > MAX_ORDERS {
        return Err(CliError::flag(
            "--orders",
            format!(
                "{}: the limit is {MAX_ORDERS} (the critical speed of mesh order n is 1/n of the first)",
                a.orders
            ),
        ));
    }
    let case = Case::load(&a.case)?;
    let m = case.modes()?;
    let cs = case.critical_speeds(a.orders, a.margin)?;
    Ok(format!(
        "{}\n",
        serde_json::to_string_pretty(&modes_json(&m, &cs))?
    ))
}
