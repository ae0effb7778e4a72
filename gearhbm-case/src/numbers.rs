//! Numbers as TOML writes them: an integer or a float where a real number belongs.

use gearhbm_core::error::Error;

/// Accepts a TOML integer or float as `f64` (serde field helper); anything else is
/// refused as "invalid type: string "62.14", expected a number (an integer or a float)",
/// with the parser's line and column.
pub(crate) fn number<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    struct Number;
    impl serde::de::Visitor<'_> for Number {
        type Value = f64;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("a number (an integer or a float)")
        }
        fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<f64, E> {
            Ok(v)
        }
        fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<f64, E> {
            Ok(v as f64)
        }
        fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<f64, E> {
            Ok(v as f64)
        }
    }
    d.deserialize_any(Number)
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
