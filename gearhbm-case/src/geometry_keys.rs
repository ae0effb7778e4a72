//! `[mesh.stiffness] kind = "geometry"`: the gear blanks, material and tip relief
//! from which the stiffness is computed (docs/mesh-stiffness.md).

use gearhbm_core::error::Error;
use gearhbm_core::mesh_stiffness::relief::{ReliefShape, ReliefStart, TipRelief};
use gearhbm_core::mesh_stiffness::{DEFAULT_NODES, GearBlank, GeometryInput};

use crate::numbers::value_number;

/// Keys of `kind = "geometry"`.
pub(crate) const GEOMETRY_KEYS: &[&str] = &[
    "module",
    "pressure_angle_deg",
    "addendum_coefficient",
    "dedendum_coefficient",
    "shift_pinion",
    "shift_gear",
    "tip_radius_pinion",
    "tip_radius_gear",
    "root_radius_pinion",
    "root_radius_gear",
    "face_width",
    "youngs_modulus",
    "poisson_ratio",
    "bore_radius_pinion",
    "bore_radius_gear",
    "relief_pinion",
    "relief_gear",
    "nodes",
];

/// `[mesh.stiffness] kind = "geometry"` into the blank geometry (keys in
/// docs/mesh-stiffness.md).
pub(crate) fn geometry(t: &toml::Table, zp: u32, zg: u32) -> Result<GeometryInput, Error> {
    let opt = |k: &str| -> Result<Option<f64>, Error> {
        t.get(k)
            .map(|v| value_number(&format!("mesh.stiffness.{k}"), v))
            .transpose()
    };
    let req = |k: &str, what: &str| -> Result<f64, Error> {
        opt(k)?.ok_or_else(|| {
            Error::invalid(format!("mesh.stiffness.{k}"), format!("missing ({what})"))
        })
    };
    let relief = |name: &str| -> Result<Option<TipRelief>, Error> {
        let key = format!("mesh.stiffness.{name}");
        let Some(v) = t.get(name) else {
            return Ok(None);
        };
        let toml::Value::Table(r) = v else {
            return Err(Error::invalid(
                key,
                "must be a table: { amount = ..., start_roll_deg = ... | start_diameter = ..., shape = \"linear\" | \"parabolic\" }",
            ));
        };
        for k in r.keys() {
            if !["amount", "start_roll_deg", "start_diameter", "shape"].contains(&k.as_str()) {
                return Err(Error::invalid(
                    format!("{key}.{k}"),
                    "unknown key of a tip relief",
                ));
            }
        }
        let num = |k: &str| {
            r.get(k)
                .map(|v| value_number(&format!("{key}.{k}"), v))
                .transpose()
        };
        let amount = num("amount")?.ok_or_else(|| {
            Error::invalid(format!("{key}.amount"), "missing (relief at the tip, m)")
        })?;
        let start = match (num("start_roll_deg")?, num("start_diameter")?) {
            (Some(a), None) => ReliefStart::RollAngle(a.to_radians()),
            (None, Some(d)) => ReliefStart::Diameter(d),
            (Some(_), Some(_)) => {
                return Err(Error::invalid(
                    format!("{key}.start_diameter"),
                    "give the start as start_roll_deg or start_diameter, not both",
                ));
            }
            (None, None) => {
                return Err(Error::invalid(
                    format!("{key}.start_roll_deg"),
                    "missing: give start_roll_deg (roll angle, degrees) or start_diameter (m)",
                ));
            }
        };
        let shape = match r.get("shape") {
            None => ReliefShape::Linear,
            Some(toml::Value::String(s)) if s == "linear" => ReliefShape::Linear,
            Some(toml::Value::String(s)) if s == "parabolic" => ReliefShape::Parabolic,
            Some(_) => {
                return Err(Error::invalid(
                    format!("{key}.shape"),
                    "must be \"linear\" or \"parabolic\"",
                ));
            }
        };
        Ok(Some(TipRelief {
            amount,
            start,
            shape,
        }))
    };
    let nodes = match t.get("nodes") {
        None => DEFAULT_NODES,
        Some(toml::Value::Integer(n)) if *n > 0 => usize::try_from(*n)
            .map_err(|_| Error::invalid("mesh.stiffness.nodes", format!("{n} is too large")))?,
        Some(_) => {
            return Err(Error::invalid(
                "mesh.stiffness.nodes",
                "must be a positive integer (τ intervals of the generated tables)",
            ));
        }
    };
    let blank = |teeth: u32, name: &str| -> Result<GearBlank, Error> {
        Ok(GearBlank {
            teeth,
            shift: opt(&format!("shift_{name}"))?.unwrap_or(0.0),
            tip_radius: opt(&format!("tip_radius_{name}"))?,
            root_radius: opt(&format!("root_radius_{name}"))?,
            bore_radius: req(&format!("bore_radius_{name}"), "hub bore radius, m")?,
            relief: relief(&format!("relief_{name}"))?,
        })
    };
    Ok(GeometryInput {
        module: req("module", "m")?,
        pressure_angle: req("pressure_angle_deg", "reference pressure angle, degrees")?
            .to_radians(),
        addendum: opt("addendum_coefficient")?.unwrap_or(1.0),
        dedendum: opt("dedendum_coefficient")?.unwrap_or(1.25),
        face_width: req("face_width", "m")?,
        youngs_modulus: req("youngs_modulus", "Pa")?,
        poisson_ratio: req("poisson_ratio", "dimensionless")?,
        pinion: blank(zp, "pinion")?,
        gear: blank(zg, "gear")?,
        nodes,
    })
}
