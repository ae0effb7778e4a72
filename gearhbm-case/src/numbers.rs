//! Numbers as TOML writes them: an integer or a float where a real number belongs.

use gearhbm_core::error::Error;
use serde::Deserialize;

/// Accepts a TOML integer or float as `f64` (serde field helper).
pub(crate) fn number<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    #[derive(Deserialize)]
    #[serde(untagged)]
    enum N {
        F(f64),
        I(i64),
    }
    Ok(match N::deserialize(d)? {
        N::F(x) => x,
        N::I(i) => i as f64,
    })
}

/// [`number`] for an optional field.
pub(crate) fn opt_number<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    number(d).map(Some)
}

/// A TOML value that must be a number, named `key` in the error.
pub(crate) fn value_number(key: &str, v: &toml::Value) -> Result<f64, Error> {
    match v {
        toml::Value::Float(x) => Ok(*x),
        toml::Value::Integer(i) => Ok(*i as f64),
        other => Err(Error::invalid(
            key,
            format!("expected a number, got {}", other.type_str()),
        )),
    }
}

/// A TOML value that must be an array of numbers; element `j` is named `key[j]`.
pub(crate) fn value_numbers(key: &str, v: &toml::Value) -> Result<Vec<f64>, Error> {
    match v {
        toml::Value::Array(a) => a
            .iter()
            .enumerate()
            .map(|(j, x)| value_number(&format!("{key}[{j}]"), x))
            .collect(),
        other => Err(Error::invalid(
            key,
            format!("expected an array of numbers, got {}", other.type_str()),
        )),
    }
}

/// A count that must be a positive integer (`v ≥ 1`).
pub(crate) fn count(key: &str, v: i64) -> Result<usize, Error> {
    if v <= 0 {
        return Err(Error::invalid(
            key,
            format!("must be a positive integer, got {v}"),
        ));
    }
    usize::try_from(v).map_err(|_| Error::invalid(key, format!("{v} is too large")))
}

/// An array of floats as a TOML value (for tables written back into the case).
pub(crate) fn array(v: &[f64]) -> toml::Value {
    toml::Value::Array(v.iter().map(|x| toml::Value::Float(*x)).collect())
}
