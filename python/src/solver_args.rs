//! The solver keywords of `Case.solve` and `Case.sweep` (`method=`, `order=`, …): the
//! same overrides of `[solver]` as the command line's flags, checked by the library.

use gearhbm_case::{ModelKind, OrderValue, SolverOverrides, method_named, variant_named};
use pyo3::prelude::*;
use pyo3::types::{PyFloat, PyInt, PyString};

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

/// The overrides the keywords give (`None` keeps the case's value).
#[allow(clippy::too_many_arguments)]
pub fn overrides(
    method: Option<&str>,
    order: Option<&Bound<'_, PyAny>>,
    coefficients: Option<&str>,
    points: Option<i64>,
    subharmonic: Option<i64>,
    tolerance: Option<f64>,
    max_order: Option<i64>,
) -> PyResult<SolverOverrides> {
    let model_err = |e: gearhbm_core::error::Error| {
        let key = match &e {
            gearhbm_core::error::Error::Invalid { key, .. } => Some(key.as_str()),
            _ => None,
        };
        case_error(key, e.to_string())
    };
    Ok(SolverOverrides {
        order: order.map(order_value).transpose()?,
        method: method.map(method_named).transpose().map_err(model_err)?,
        coefficients: coefficients
            .map(variant_named)
            .transpose()
            .map_err(model_err)?,
        points,
        subharmonic,
        tolerance,
        max_order,
    })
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
