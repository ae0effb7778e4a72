//! `gearhbm mesh-table CASE`: the per-pair stiffness `k_i(τ)`, load shares and loaded
//! static transmission error generated from the gear geometry at one torque.

use std::path::PathBuf;

use clap::Args;
use gearhbm_case::Case;

use super::error::{CliError, Result};
use super::torque_sweep::at_torque;
use crate::report::number;

/// Arguments of `mesh-table`.
#[derive(Args, Debug)]
pub struct MeshTableArgs {
    /// Case file (TOML) with [mesh.stiffness] kind = "geometry".
    pub case: PathBuf,
    /// Pinion torque, N m (default: [load] torque_pinion).
    #[arg(long, allow_negative_numbers = true)]
    pub torque: Option<f64>,
}

/// Runs `mesh-table`: CSV `tau, k0..kS (N/m), share0..shareS, ste (m)`.
pub fn run(a: &MeshTableArgs) -> Result<String> {
    let case = Case::load(&a.case)?;
    let t = a.torque.unwrap_or(case.input().torque_pinion);
    if !(t.is_finite() && t > 0.0) {
        return Err(CliError::flag(
            "--torque",
            format!("must be a positive finite pinion torque in N m, got {t:?}"),
        ));
    }
    gearhbm_core::limits::TORQUE.check("--torque", t)?;
    let c = at_torque(&case, t)?;
    let Some((_, sm)) = c.mesh_geometry() else {
        return Err(CliError::Refused("no mesh geometry".into()));
    };
    let pairs = sm.k.len();
    let mut header = vec!["tau".to_string()];
    header.extend((0..pairs).map(|i| format!("k{i}")));
    header.extend((0..pairs).map(|i| format!("share{i}")));
    header.push("ste".into());
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(&header)?;
    for j in 0..sm.tau.len() {
        let mut rec = vec![number(sm.tau[j])];
        rec.extend(sm.k.iter().map(|c| number(c[j])));
        rec.extend(sm.share.iter().map(|c| number(c[j])));
        rec.push(number(sm.ste[j]));
        w.write_record(&rec)?;
    }
    let bytes = w.into_inner().map_err(|e| CliError::Plot(e.to_string()))?;
    String::from_utf8(bytes).map_err(|e| CliError::Plot(e.to_string()))
}
