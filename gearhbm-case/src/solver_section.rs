//! `[solver]`: the method and order of the solution, as written and as resolved.

use gearhbm_core::error::Error;
use gearhbm_core::hbm::options::{DEFAULT_MAX_ORDER, DEFAULT_TOLERANCE};
use gearhbm_core::hbm::{Method, Order, SolverOptions, Variant};
use serde::Deserialize;

use crate::numbers::count;

/// `[solver]` as written (every key optional); [`SolverSection::options`] resolves it.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SolverSection {
    /// `N` or `"auto"`.
    pub order: Option<OrderValue>,
    /// Tolerance of the automatic order.
    pub tolerance: Option<f64>,
    /// Largest automatic order.
    pub max_order: Option<i64>,
    /// `fixed | galerkin | collocation | time`.
    pub method: Option<String>,
    /// `exact | truncated`.
    pub coefficients: Option<String>,
    /// Collocation points `M` (0: the default `8 (2N+1)`).
    pub points: Option<i64>,
    /// Subharmonic index `ν`.
    pub subharmonic: Option<i64>,
}

/// `order = 5` or `order = "auto"`.
#[derive(Clone, Debug, PartialEq)]
pub enum OrderValue {
    /// A number.
    Number(i64),
    /// A word (only `"auto"` is valid).
    Word(String),
}

/// An integer or a string; anything else (a float such as `5.5`) is refused as "invalid
/// type: floating point `5.5`, expected an integer order or "auto"".
impl<'de> Deserialize<'de> for OrderValue {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Order;
        impl serde::de::Visitor<'_> for Order {
            type Value = OrderValue;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("an integer order or \"auto\"")
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<OrderValue, E> {
                Ok(OrderValue::Number(v))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<OrderValue, E> {
                i64::try_from(v)
                    .map(OrderValue::Number)
                    .map_err(|_| E::custom(format!("order {v} is too large")))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<OrderValue, E> {
                Ok(OrderValue::Word(v.to_owned()))
            }
        }
        d.deserialize_any(Order)
    }
}

/// Overrides of `[solver]` keys (what the command line's `--order`, `--method`, … give):
/// each `Some` replaces the case file's value.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SolverOverrides {
    /// `order`.
    pub order: Option<OrderValue>,
    /// `method`.
    pub method: Option<Method>,
    /// `coefficients`.
    pub coefficients: Option<Variant>,
    /// `points`.
    pub points: Option<i64>,
    /// `subharmonic`.
    pub subharmonic: Option<i64>,
    /// `tolerance`.
    pub tolerance: Option<f64>,
    /// `max_order`.
    pub max_order: Option<i64>,
}

impl SolverOverrides {
    /// Whether nothing is overridden.
    pub fn is_empty(&self) -> bool {
        *self == SolverOverrides::default()
    }

    /// `base` with these overrides applied.
    pub fn apply(&self, base: &SolverSection) -> SolverSection {
        let mut s = base.clone();
        if let Some(o) = &self.order {
            s.order = Some(o.clone());
        }
        if let Some(m) = self.method {
            s.method = Some(m.name().into());
        }
        if let Some(c) = self.coefficients {
            s.coefficients = Some(c.name().into());
        }
        s.points = self.points.or(s.points);
        s.subharmonic = self.subharmonic.or(s.subharmonic);
        s.tolerance = self.tolerance.or(s.tolerance);
        s.max_order = self.max_order.or(s.max_order);
        s
    }
}

/// `method = "…"` by its case-file name.
pub fn method_named(name: &str) -> Result<Method, Error> {
    match name {
        "galerkin" => Ok(Method::Galerkin),
        "fixed" => Ok(Method::Fixed),
        "collocation" => Ok(Method::Collocation),
        "time" => Ok(Method::Time),
        other => Err(Error::invalid(
            "solver.method",
            format!("unknown method \"{other}\"; use fixed, galerkin, collocation or time"),
        )),
    }
}

/// `coefficients = "…"` by its case-file name.
pub fn variant_named(name: &str) -> Result<Variant, Error> {
    match name {
        "exact" => Ok(Variant::Exact),
        "truncated" => Ok(Variant::Truncated),
        other => Err(Error::invalid(
            "solver.coefficients",
            format!("unknown coefficients \"{other}\"; use exact or truncated"),
        )),
    }
}

impl SolverSection {
    /// Resolves into solver options. Every key given is checked, whether the chosen
    /// method uses it or not (a `tolerance = 0` is refused also with an explicit order).
    pub fn options(&self) -> Result<SolverOptions, Error> {
        let method = self
            .method
            .as_deref()
            .map_or(Ok(Method::Galerkin), method_named)?;
        let variant = self
            .coefficients
            .as_deref()
            .map_or(Ok(Variant::Exact), variant_named)?;
        if let Some(t) = self.tolerance
            && !(t.is_finite() && t > 0.0)
        {
            return Err(Error::invalid(
                "solver.tolerance",
                format!("must be a positive finite number, got {t:?}"),
            ));
        }
        let tolerance = self.tolerance.unwrap_or(DEFAULT_TOLERANCE);
        let max_order = match self.max_order {
            None => DEFAULT_MAX_ORDER,
            Some(m) => {
                let m = count("solver.max_order", m)?;
                if m < 16 {
                    return Err(Error::invalid(
                        "solver.max_order",
                        format!("must be at least 16, got {m}"),
                    ));
                }
                m
            }
        };
        let auto = Order::Auto {
            tolerance,
            max_order,
        };
        let order = match &self.order {
            None => auto,
            Some(OrderValue::Word(w)) if w == "auto" => auto,
            Some(OrderValue::Word(w)) => {
                return Err(Error::invalid(
                    "solver.order",
                    format!("\"{w}\" is not an order; give a positive integer N or \"auto\""),
                ));
            }
            Some(OrderValue::Number(0)) => {
                return Err(Error::invalid(
                    "solver.order",
                    "N = 0 has no harmonics; give N >= 1 or \"auto\"",
                ));
            }
            Some(OrderValue::Number(n)) => Order::Given(count("solver.order", *n)?),
        };
        let points = match self.points {
            None | Some(0) => 0,
            Some(p) => count("solver.points", p)?,
        };
        let o = SolverOptions {
            method,
            order,
            variant,
            points,
            subharmonic: match self.subharmonic {
                Some(s) => count("solver.subharmonic", s)?,
                None => 1,
            },
        };
        o.validate()?;
        Ok(o)
    }

    /// The section as a TOML table (only the keys that are set).
    pub(crate) fn to_table(&self) -> toml::Table {
        let mut t = toml::Table::new();
        match &self.order {
            Some(OrderValue::Number(n)) => {
                t.insert("order".into(), toml::Value::Integer(*n));
            }
            Some(OrderValue::Word(w)) => {
                t.insert("order".into(), toml::Value::String(w.clone()));
            }
            None => {}
        }
        if let Some(x) = self.tolerance {
            t.insert("tolerance".into(), toml::Value::Float(x));
        }
        if let Some(x) = self.max_order {
            t.insert("max_order".into(), toml::Value::Integer(x));
        }
        if let Some(x) = &self.method {
            t.insert("method".into(), toml::Value::String(x.clone()));
        }
        if let Some(x) = &self.coefficients {
            t.insert("coefficients".into(), toml::Value::String(x.clone()));
        }
        if let Some(x) = self.points {
            t.insert("points".into(), toml::Value::Integer(x));
        }
        if let Some(x) = self.subharmonic {
            t.insert("subharmonic".into(), toml::Value::Integer(x));
        }
        t
    }
}
