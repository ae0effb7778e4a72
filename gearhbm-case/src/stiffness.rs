//! `[mesh.stiffness]`: exactly one of the kinds "profile", "table", "rectangular",
//! "geometry", with its keys and nothing else (docs/case-file.md).

use std::collections::BTreeMap;
use std::path::Path;

use gearhbm_core::error::Error;
use gearhbm_core::mesh_stiffness::GeometryInput;
use gearhbm_core::stiffness::StiffnessInput;

use crate::geometry_keys::{GEOMETRY_KEYS, geometry};
use crate::numbers::{value_number, value_numbers};
use crate::tables::{columns, read_csv};

/// What `[mesh.stiffness]` says: one of the table kinds, or the gear geometry.
pub(crate) enum StiffnessSpec {
    Given(StiffnessInput),
    Geometry(GeometryInput),
}

/// `[mesh.stiffness]`: exactly one kind, its keys and nothing else.
pub(crate) fn stiffness(
    t: &toml::Table,
    base: &Path,
    zp: u32,
    zg: u32,
) -> Result<StiffnessSpec, Error> {
    let kind = match t.get("kind") {
        Some(toml::Value::String(s)) => s.as_str(),
        Some(_) => return Err(Error::invalid("mesh.stiffness.kind", "must be a string")),
        None => {
            return Err(Error::invalid(
                "mesh.stiffness.kind",
                "missing; use \"profile\", \"table\", \"rectangular\" or \"geometry\"",
            ));
        }
    };
    let allow = |allowed: &[&str]| -> Result<(), Error> {
        for key in t.keys() {
            let ok = key == "kind"
                || allowed.contains(&key.as_str())
                || (kind == "table" && key.starts_with('k') && key[1..].parse::<usize>().is_ok());
            if !ok {
                return Err(Error::invalid(
                    format!("mesh.stiffness.{key}"),
                    format!("unknown key for kind = \"{kind}\""),
                ));
            }
        }
        Ok(())
    };
    match kind {
        "rectangular" => {
            allow(&["k"])?;
            let k = t.get("k").ok_or_else(|| {
                Error::invalid("mesh.stiffness.k", "missing (single-pair stiffness, N/m)")
            })?;
            Ok(StiffnessSpec::Given(StiffnessInput::Rectangular {
                k: value_number("mesh.stiffness.k", k)?,
            }))
        }
        "profile" => {
            allow(&["rho", "k", "file"])?;
            let cols = columns(t, base, &["rho", "k"])?;
            let mut it = cols.into_iter();
            match (it.next(), it.next()) {
                (Some(rho), Some(k)) => {
                    Ok(StiffnessSpec::Given(StiffnessInput::Profile { rho, k }))
                }
                _ => Err(Error::invalid(
                    "mesh.stiffness",
                    "a profile needs rho and k",
                )),
            }
        }
        "table" => {
            allow(&["tau", "file"])?;
            let mut names = vec!["tau".to_string()];
            if t.contains_key("file") {
                if let Some(k) = t.keys().find(|k| *k != "kind" && *k != "file") {
                    return Err(Error::invalid(
                        format!("mesh.stiffness.{k}"),
                        "give the values inline or in file = \"...\", not both",
                    ));
                }
                let (header, mut data) = read_csv(t, base)?;
                if header.first().map(String::as_str) != Some("tau") {
                    return Err(Error::invalid(
                        "mesh.stiffness.file",
                        "the CSV header must be tau,k0,k1,...",
                    ));
                }
                for (j, h) in header.iter().enumerate().skip(1) {
                    if *h != format!("k{}", j - 1) {
                        return Err(Error::invalid(
                            "mesh.stiffness.file",
                            format!(
                                "column {} is \"{h}\", expected \"k{}\" (header tau,k0,k1,...)",
                                j + 1,
                                j - 1
                            ),
                        ));
                    }
                }
                let tau = data.remove(0);
                return Ok(StiffnessSpec::Given(StiffnessInput::Table { tau, k: data }));
            }
            let mut k: BTreeMap<usize, Vec<f64>> = BTreeMap::new();
            for (key, v) in t {
                if let Some(i) = key.strip_prefix('k').and_then(|s| s.parse::<usize>().ok()) {
                    k.insert(i, value_numbers(&format!("mesh.stiffness.{key}"), v)?);
                }
            }
            for (j, i) in k.keys().enumerate() {
                if *i != j {
                    return Err(Error::invalid(
                        format!("mesh.stiffness.k{j}"),
                        "missing: table columns are k0, k1, ... without gaps",
                    ));
                }
            }
            names.extend(k.keys().map(|i| format!("k{i}")));
            let tau = t
                .get("tau")
                .ok_or_else(|| Error::invalid("mesh.stiffness.tau", "missing"))?;
            let tau = value_numbers("mesh.stiffness.tau", tau)?;
            for (i, col) in &k {
                if col.len() != tau.len() {
                    return Err(Error::invalid(
                        format!("mesh.stiffness.k{i}"),
                        format!("has {} values but tau has {}", col.len(), tau.len()),
                    ));
                }
            }
            Ok(StiffnessSpec::Given(StiffnessInput::Table {
                tau,
                k: k.into_values().collect(),
            }))
        }
        "geometry" => {
            allow(GEOMETRY_KEYS)?;
            geometry(t, zp, zg).map(StiffnessSpec::Geometry)
        }
        other => Err(Error::invalid(
            "mesh.stiffness.kind",
            format!(
                "unknown kind \"{other}\"; use \"profile\", \"table\", \"rectangular\" or \"geometry\""
            ),
        )),
    }
}
