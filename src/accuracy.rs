//! Accuracy of the harmonic balance variants against the time-domain reference, as a
//! function of the order `N` (tests/convergence.rs and the accuracy figure share it).

use gearhbm_core::error::Result;
use gearhbm_core::hbm::{Method, SolverOptions, Variant};
use gearhbm_core::model::GearModel;
use gearhbm_core::series::Series;
use gearhbm_core::solver::Solver;

/// Mesh orders the error is measured on.
pub const ORDERS_MEASURED: usize = 4;

/// Largest relative error of mesh orders 1..4 (complex amplitude), per harmonic.
pub fn error(x: &Series, reference: &Series) -> f64 {
    (1..=ORDERS_MEASURED)
        .map(|n| {
            let (a, b) = x.coef(n);
            let (ra, rb) = reference.coef(n);
            (a - ra).hypot(b - rb) / reference.amplitude(n)
        })
        .fold(0.0, f64::max)
}

/// The time-domain reference at `rpm` (shooting; 16 harmonics).
pub fn reference(model: &GearModel, rpm: f64) -> Result<Series> {
    Ok(Solver::new(
        model,
        SolverOptions::given(Method::Time, 16, Variant::Exact),
    )?
    .solve(rpm)?
    .dte)
}

/// `error(x_N)` for each `N` of `orders`, of one method and variant.
pub fn errors(
    model: &GearModel,
    rpm: f64,
    reference: &Series,
    method: Method,
    variant: Variant,
    orders: &[usize],
    measure: fn(&Series, &Series) -> f64,
) -> Result<Vec<f64>> {
    orders
        .iter()
        .map(|&n| {
            let s = Solver::new(model, SolverOptions::given(method, n, variant))?;
            Ok(measure(&s.solve(rpm)?.dte, reference))
        })
        .collect()
}

/// Error against `N` of Galerkin E, Galerkin T and collocation (`M = 8(2N+1)`).
#[derive(Clone, Debug)]
pub struct AccuracyStudy {
    pub rpm: f64,
    pub orders: Vec<usize>,
    pub exact: Vec<f64>,
    pub truncated: Vec<f64>,
    pub collocation: Vec<f64>,
}

pub fn study(model: &GearModel, rpm: f64, orders: &[usize]) -> Result<AccuracyStudy> {
    let r = reference(model, rpm)?;
    let run = |m, v| errors(model, rpm, &r, m, v, orders, error);
    Ok(AccuracyStudy {
        rpm,
        orders: orders.to_vec(),
        exact: run(Method::Galerkin, Variant::Exact)?,
        truncated: run(Method::Galerkin, Variant::Truncated)?,
        collocation: run(Method::Collocation, Variant::Exact)?,
    })
}
