//! The solver keywords of `Case.solve` and `Case.sweep` (`method=`, `order=`, …): the
//! same overrides of `[solver]` as the command line's flags, checked by the library.

use gearhbm_case::{ModelKind, OrderValue, SolverOverrides, method_named, variant_named};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFloat, PyInt, PyString};

use crate::error::{argument, case_error};

/// `order=`: an integer `N`, an integral float, or `"auto"`.
fn order_value(v: &Bound<'_, PyAny>) -> PyResult<OrderValue> {
    if v.is_instance_of::<PyString>() {
        return Ok(OrderValue::Word(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        return v.extract::<i64>().map(OrderValue::Number).map_err(|_| {
            case_error(
                Some("solver.order"),
                format!("solver.order: {v} is too large"),
            )
        });
    }
    if v.is_instance_of::<PyFloat>() {
        let x: f64 = v.extract()?;
        if x.fract() == 0.0 && x.abs() < 9.0e15 {
            return Ok(OrderValue::Number(x as i64));
        }
    }
    Err(case_error(
        Some("solver.order"),
        format!("solver.order: {v} is not an order; give a positive integer N or \"auto\""),
    ))
}

/// The keywords a solve or sweep takes to override `[solver]`.
pub const SOLVER_KEYWORDS: &[&str] = &[
    "method",
    "order",
    "coefficients",
    "points",
    "subharmonic",
    "tolerance",
    "max_order",
];

/// The overrides that the solver keywords of a call give (`None` keeps the case's
/// value); another keyword is a `TypeError`, as for any Python function.
pub fn overrides(keywords: Option<&Bound<'_, PyDict>>) -> PyResult<SolverOverrides> {
    let model_err = |e: gearhbm_core::error::Error| {
        let key = match &e {
            gearhbm_core::error::Error::Invalid { key, .. } => Some(key.as_str()),
            _ => None,
        };
        case_error(key, e.to_string())
    };
    let mut o = SolverOverrides::default();
    for (k, v) in keywords.into_iter().flat_map(|d| d.iter()) {
        let name: String = k.extract()?;
        if v.is_none() {
            continue;
        }
        match name.as_str() {
            "method" => o.method = Some(method_named(&v.extract::<String>()?).map_err(model_err)?),
            "order" => o.order = Some(order_value(&v)?),
            "coefficients" => {
                o.coefficients = Some(variant_named(&v.extract::<String>()?).map_err(model_err)?)
            }
            "points" => o.points = Some(v.extract()?),
            "subharmonic" => o.subharmonic = Some(v.extract()?),
            "tolerance" => o.tolerance = Some(v.extract()?),
            "max_order" => o.max_order = Some(v.extract()?),
            other => {
                return Err(PyTypeError::new_err(format!(
                    "unexpected keyword argument '{other}' (solver keywords: {})",
                    SOLVER_KEYWORDS.join(", ")
                )));
            }
        }
    }
    Ok(o)
}

/// `model=`: `"sdof"` or `"6dof"`.
pub fn model_kind(name: &str) -> PyResult<ModelKind> {
    match name {
        "sdof" => Ok(ModelKind::Sdof),
        "6dof" => Ok(ModelKind::SixDof),
        other => Err(argument(
            "model",
            format!("unknown model \"{other}\"; use \"sdof\" or \"6dof\""),
        )),
    }
}
