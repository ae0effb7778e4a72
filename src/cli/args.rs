//! Arguments shared by several commands: the `[solver]` overrides and the range of a
//! sweep.

use clap::{Args, ValueEnum};
use gearhbm_case::{Case, OrderValue, SolverOverrides};
use gearhbm_core::hbm::{Method, Variant};

use super::error::{CliError, Result};

/// `--method`: how the periodic response is computed.
#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// Compile-time generated formulas (hbm_system!), orders 1-8.
    Fixed,
    /// Galerkin harmonic balance assembled at run time, any order.
    Galerkin,
    /// Matrix-DFT (collocation) harmonic balance with --points, --subharmonic.
    Collocation,
    /// Time-domain shooting reference (needs an explicit --order).
    Time,
}

impl From<MethodArg> for Method {
    fn from(m: MethodArg) -> Self {
        match m {
            MethodArg::Fixed => Method::Fixed,
            MethodArg::Galerkin => Method::Galerkin,
            MethodArg::Collocation => Method::Collocation,
            MethodArg::Time => Method::Time,
        }
    }
}

/// `--coefficients`: the Fourier coefficients of K and C.
#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum CoefficientsArg {
    /// Exact coefficients of K(τ), C(τ) (variant E).
    Exact,
    /// Every factor truncated to N harmonics, then multiplied (variant T, the paper's).
    Truncated,
}

impl From<CoefficientsArg> for Variant {
    fn from(c: CoefficientsArg) -> Self {
        match c {
            CoefficientsArg::Exact => Variant::Exact,
            CoefficientsArg::Truncated => Variant::Truncated,
        }
    }
}

/// `--order N|auto`: a number (checked by the case layer, so `-1` is refused naming
/// `solver.order`) or the word `auto`.
fn order_value(s: &str) -> std::result::Result<OrderValue, String> {
    if s == "auto" {
        return Ok(OrderValue::Word(s.into()));
    }
    s.parse::<i64>()
        .map(OrderValue::Number)
        .map_err(|_| format!("\"{s}\" is not an order: give a positive integer N or \"auto\""))
}

/// Overrides of the case file's `[solver]` section; each flag given replaces its key.
#[derive(Args, Debug, Default, Clone)]
#[command(next_help_heading = "Solver (overrides [solver] of the case file)")]
pub struct SolverArgs {
    /// Harmonic order N, or "auto" (default: [solver] order, else auto).
    #[arg(long, value_name = "N|auto", value_parser = order_value, allow_hyphen_values = true)]
    pub order: Option<OrderValue>,
    /// Solution method (default: [solver] method, else galerkin).
    #[arg(long, value_enum)]
    pub method: Option<MethodArg>,
    /// Coefficient variant of fixed and galerkin (default: [solver] coefficients, else
    /// exact).
    #[arg(long, value_enum)]
    pub coefficients: Option<CoefficientsArg>,
    /// Collocation points M; 0 means 8(2N+1) rounded up to a multiple of the
    /// subharmonic index (default: [solver] points, else 0).
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub points: Option<i64>,
    /// Subharmonic index ν: the fundamental is the mesh frequency / ν (default:
    /// [solver] subharmonic, else 1).
    #[arg(long, value_name = "NU", allow_negative_numbers = true)]
    pub subharmonic: Option<i64>,
    /// Tolerance of the automatic order, relative to |δ₁| (default: [solver]
    /// tolerance, else 1e-4).
    #[arg(long, allow_negative_numbers = true)]
    pub tolerance: Option<f64>,
    /// Largest automatic order, at least 16 (default: [solver] max_order, else 512).
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub max_order: Option<i64>,
}

/// The flag of a `[solver]` key, for messages about a value given on the command line.
fn solver_flag(key: &str) -> Option<&'static str> {
    Some(match key {
        "solver.order" => "--order",
        "solver.method" => "--method",
        "solver.coefficients" => "--coefficients",
        "solver.points" => "--points",
        "solver.subharmonic" => "--subharmonic",
        "solver.tolerance" => "--tolerance",
        "solver.max_order" => "--max-order",
        _ => return None,
    })
}

impl SolverArgs {
    /// `case` with these overrides; a refused value given as a flag is reported under
    /// the flag's name (`--order: …`), not only the key it overrides.
    pub fn apply(&self, case: &Case) -> Result<Case> {
        let o = self.overrides();
        case.with_solver(&o).map_err(|e| {
            let given = |flag: &str| match flag {
                "--order" => o.order.is_some(),
                "--method" => o.method.is_some(),
                "--coefficients" => o.coefficients.is_some(),
                "--points" => o.points.is_some(),
                "--subharmonic" => o.subharmonic.is_some(),
                "--tolerance" => o.tolerance.is_some(),
                "--max-order" => o.max_order.is_some(),
                _ => false,
            };
            match e.key().and_then(solver_flag) {
                Some(flag) if given(flag) => {
                    let key = e.key().unwrap_or_default().to_string();
                    let reason = match &e {
                        gearhbm_case::CaseError::Model {
                            source: gearhbm_core::error::Error::Invalid { reason, .. },
                            ..
                        } => reason.clone(),
                        other => other.to_string(),
                    };
                    CliError::flag(flag, format!("{reason} (the flag overrides {key})"))
                }
                _ => e.into(),
            }
        })
    }

    /// The overrides these flags give.
    pub fn overrides(&self) -> SolverOverrides {
        SolverOverrides {
            order: self.order.clone(),
            method: self.method.map(Into::into),
            coefficients: self.coefficients.map(Into::into),
            points: self.points,
            subharmonic: self.subharmonic,
            tolerance: self.tolerance,
            max_order: self.max_order,
        }
    }
}

/// `--from R1 --to R2 --steps K`: `K` values evenly spaced from `R1` to `R2` inclusive.
#[derive(Args, Debug, Clone, Copy)]
pub struct RangeArgs {
    /// First value of the range (pinion speed in rpm; torque-sweep: pinion torque in N m).
    #[arg(long, allow_negative_numbers = true)]
    pub from: f64,
    /// Last value of the range (same unit as --from).
    #[arg(long, allow_negative_numbers = true)]
    pub to: f64,
    /// Number of values, evenly spaced from --from to --to inclusive (1: --from alone,
    /// which must then equal --to).
    #[arg(long)]
    pub steps: usize,
}

/// Most values of one range: the values are held in memory (8 bytes each) and every one
/// is a solve of a millisecond or more (docs/cli.md "Limits").
pub const MAX_STEPS: usize = 10_000_000;

impl RangeArgs {
    /// The values, after checking each end with `check(flag, value)` and the count
    /// against `max` (`what` names the values in the message).
    pub fn values(
        &self,
        max: usize,
        what: &str,
        check: impl Fn(&'static str, f64) -> Result<()>,
    ) -> Result<Vec<f64>> {
        check("--from", self.from)?;
        check("--to", self.to)?;
        if self.steps == 0 {
            return Err(CliError::flag("--steps", "must be at least 1"));
        }
        if self.steps > max {
            return Err(CliError::flag(
                "--steps",
                format!(
                    "{} {what}: the limit is {max} (docs/case-file.md, Limits and ranges)",
                    self.steps
                ),
            ));
        }
        if self.steps == 1 && self.from != self.to {
            return Err(CliError::flag(
                "--steps",
                "1 gives one value: --from and --to must then be equal",
            ));
        }
        Ok(gearhbm_core::solver::speed_grid(
            self.from, self.to, self.steps,
        ))
    }

    /// Speeds in rpm, each end a speed the model accepts
    /// ([`GearModel::check_speed`](gearhbm_core::model::GearModel::check_speed)).
    pub fn speeds(&self, model: &gearhbm_core::model::GearModel) -> Result<Vec<f64>> {
        self.values(MAX_STEPS, "speeds", |flag, v| {
            model.check_speed(flag, v).map_err(CliError::from)
        })
    }
}

/// The pinion speed of a one-speed command: `--speed-rpm` (checked under that name),
/// else `[load] speed_rpm`.
pub fn speed(case: &Case, given: Option<f64>) -> Result<f64> {
    if let Some(v) = given {
        case.model().check_speed("--speed-rpm", v)?;
    }
    Ok(case.speed(given)?)
}

/// Refuses `--harmonics H` outside `1..=MAX_ORDER` (no order has more harmonics).
pub fn check_harmonics(h: usize) -> Result<()> {
    if h == 0 {
        return Err(CliError::flag("--harmonics", "must be at least 1"));
    }
    if h > gearhbm_core::limits::MAX_ORDER {
        return Err(CliError::flag(
            "--harmonics",
            format!(
                "{h} is more than any order has (the limit of N is {})",
                gearhbm_core::limits::MAX_ORDER
            ),
        ));
    }
    Ok(())
}

/// `--harmonics H`: DTE harmonics per CSV row.
pub const DEFAULT_HARMONICS: usize = 8;

/// The harmonics of the fundamental a CSV row gets: `--harmonics H`, but no more than an
/// explicit order `N` has (no padding columns); with the automatic order `H`.
pub fn csv_harmonics(harmonics: usize, options: &gearhbm_core::hbm::SolverOptions) -> usize {
    match options.order {
        gearhbm_core::hbm::Order::Given(n) => harmonics.min(n),
        gearhbm_core::hbm::Order::Auto { .. } => harmonics,
    }
}
