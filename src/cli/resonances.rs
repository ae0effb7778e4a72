//! `gearhbm resonances CASE --from R1 --to R2`: the resonances of the parametrically
//! excited pair from the poles of the harmonic pencil (docs/cli.md).

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use gearhbm_case::Case;
use gearhbm_core::sweep::resonance::Resonance;
use serde_json::{Value, json};

use super::args::SolverArgs;
use super::error::{CliError, Result};
use super::output::TextOut;
use crate::report::number;

/// Output format of `resonances`.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum ResonancesFormat {
    /// An aligned table.
    #[default]
    Text,
    /// An array of objects (keys as the CSV columns).
    Json,
    /// One row per resonance.
    Csv,
}

/// Arguments of `resonances`.
#[derive(Args, Debug)]
pub struct ResonancesArgs {
    /// Case file (TOML).
    pub case: PathBuf,
    /// Lowest pinion speed, rpm.
    #[arg(long, allow_negative_numbers = true)]
    pub from: f64,
    /// Highest pinion speed, rpm (at least --from).
    #[arg(long, allow_negative_numbers = true)]
    pub to: f64,
    /// Subharmonic index ν of the pencil: 2 adds the half-order (principal parametric)
    /// resonances (default: [solver] subharmonic, else 1).
    #[arg(long, value_name = "NU", allow_negative_numbers = true)]
    pub subharmonic: Option<i64>,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    pub format: ResonancesFormat,
    /// Write to this file instead of stdout (on an error nothing is left).
    #[arg(long)]
    pub output: Option<PathBuf>,
}

/// The columns of the CSV (and keys of the JSON), in order.
pub const COLUMNS: [&str; 6] = [
    "speed_rpm",
    "mesh_harmonic",
    "natural_frequency_hz",
    "damping_ratio",
    "pole_re",
    "pole_im",
];

/// Frequency of the free vibration of a resonance, Hz: its ϑ-harmonic `q` times the
/// pole's modulus `|λ|` (rad/s of the fundamental), over `2π`.
pub fn natural_frequency_hz(r: &Resonance) -> f64 {
    r.harmonic as f64 * r.pole.norm() / std::f64::consts::TAU
}

fn values(r: &Resonance) -> [f64; 6] {
    [
        r.speed_rpm,
        r.mesh_harmonic,
        natural_frequency_hz(r),
        r.damping_ratio,
        r.pole.re,
        r.pole.im,
    ]
}

/// The JSON of the resonances: an array of objects keyed by [`COLUMNS`].
pub fn resonances_json(rs: &[Resonance]) -> Value {
    Value::Array(
        rs.iter()
            .map(|r| {
                let v = values(r);
                let mut o = serde_json::Map::new();
                for (k, x) in COLUMNS.iter().zip(v) {
                    o.insert((*k).to_string(), json!(x));
                }
                Value::Object(o)
            })
            .collect(),
    )
}

fn csv_text(rs: &[Resonance]) -> Result<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(COLUMNS)?;
    for r in rs {
        w.write_record(values(r).map(number))?;
    }
    let bytes = w.into_inner().map_err(|e| CliError::Plot(e.to_string()))?;
    String::from_utf8(bytes).map_err(|e| CliError::Plot(e.to_string()))
}

fn text(rs: &[Resonance], from: f64, to: f64) -> String {
    let mut s = format!(
        "{} resonances from {from} to {to} rpm (poles of the harmonic pencil)\n",
        rs.len()
    );
    s.push_str(&format!(
        "{:>12} {:>8} {:>12} {:>10} {:>26}\n",
        "speed rpm", "harmonic", "f_n Hz", "damping", "pole rad/s"
    ));
    for r in rs {
        s.push_str(&format!(
            "{:>12.1} {:>8} {:>12.2} {:>10.5} {:>12.4e} {:+.4e}i\n",
            r.speed_rpm,
            r.mesh_harmonic,
            natural_frequency_hz(r),
            r.damping_ratio,
            r.pole.re,
            r.pole.im
        ));
    }
    s
}

/// Runs `resonances`.
pub fn run(a: &ResonancesArgs) -> Result<String> {
    let solver = SolverArgs {
        subharmonic: a.subharmonic,
        ..SolverArgs::default()
    };
    let case = solver.apply(&Case::load(&a.case)?)?;
    let model = case.model();
    model.check_speed("--from", a.from)?;
    model.check_speed("--to", a.to)?;
    if a.to < a.from {
        return Err(CliError::flag(
            "--to",
            format!("{} is below --from {}", a.to, a.from),
        ));
    }
    let rs = case.resonances(a.from, a.to).map_err(|e| match e.key() {
        Some("from") => CliError::flag("--from", reason(&e)),
        Some("to") => CliError::flag("--to", reason(&e)),
        _ => e.into(),
    })?;
    let body = match a.format {
        ResonancesFormat::Text => text(&rs, a.from, a.to),
        ResonancesFormat::Json => {
            format!("{}\n", serde_json::to_string_pretty(&resonances_json(&rs))?)
        }
        ResonancesFormat::Csv => csv_text(&rs)?,
    };
    let mut out = TextOut::new(a.output.as_deref())?;
    out.push(&body)?;
    out.finish()
}

/// The reason of a refused value, without the key (the flag replaces it).
fn reason(e: &gearhbm_case::CaseError) -> String {
    match e {
        gearhbm_case::CaseError::Model {
            source: gearhbm_core::error::Error::Invalid { reason, .. },
            ..
        } => reason.clone(),
        other => other.to_string(),
    }
}
