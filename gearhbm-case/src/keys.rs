//! Case-file keys by their dotted names (`mesh.friction_coefficient`), for changing one
//! value of a case without writing TOML (parameter studies, stability maps, Python's
//! `Case.replace`).

use gearhbm_core::error::Error;

/// The numeric keys of the case file, by dotted name. A key can also be named by its
/// last component alone where that is unambiguous (`friction_coefficient`), or by a
/// unique dotted suffix (`relief_pinion.amount`).
pub const NUMERIC_KEYS: &[&str] = &[
    "pair.pinion_teeth",
    "pair.gear_teeth",
    "pair.base_radius_pinion",
    "pair.base_radius_gear",
    "pair.outside_radius_pinion",
    "pair.outside_radius_gear",
    "pair.center_distance",
    "pair.pressure_angle_deg",
    "pair.inertia_pinion",
    "pair.inertia_gear",
    "pair.mass_pinion",
    "pair.mass_gear",
    "load.torque_pinion",
    "load.torque_gear",
    "load.speed_rpm",
    "mesh.friction_coefficient",
    "mesh.damping_ratio",
    "mesh.stiffness.k",
    "mesh.stiffness.module",
    "mesh.stiffness.pressure_angle_deg",
    "mesh.stiffness.addendum_coefficient",
    "mesh.stiffness.dedendum_coefficient",
    "mesh.stiffness.shift_pinion",
    "mesh.stiffness.shift_gear",
    "mesh.stiffness.tip_radius_pinion",
    "mesh.stiffness.tip_radius_gear",
    "mesh.stiffness.root_radius_pinion",
    "mesh.stiffness.root_radius_gear",
    "mesh.stiffness.face_width",
    "mesh.stiffness.youngs_modulus",
    "mesh.stiffness.poisson_ratio",
    "mesh.stiffness.bore_radius_pinion",
    "mesh.stiffness.bore_radius_gear",
    "mesh.stiffness.nodes",
    "mesh.stiffness.relief_pinion.amount",
    "mesh.stiffness.relief_pinion.start_roll_deg",
    "mesh.stiffness.relief_pinion.start_diameter",
    "mesh.stiffness.relief_gear.amount",
    "mesh.stiffness.relief_gear.start_roll_deg",
    "mesh.stiffness.relief_gear.start_diameter",
    "bearings.stiffness_x",
    "bearings.stiffness_y",
    "bearings.damping_ratio",
    "bearings.stiffness_x_gear",
    "bearings.stiffness_y_gear",
    "bearings.damping_ratio_gear",
    "contact.backlash",
    "solver.order",
    "solver.tolerance",
    "solver.max_order",
    "solver.points",
    "solver.subharmonic",
];

/// Keys whose values are integers.
const INTEGER_KEYS: &[&str] = &[
    "pair.pinion_teeth",
    "pair.gear_teeth",
    "mesh.stiffness.nodes",
    "solver.order",
    "solver.max_order",
    "solver.points",
    "solver.subharmonic",
];

/// The dotted name a user's key stands for: itself when it is a known key, else the one
/// known key it is the last component(s) of, else itself when it is dotted (the case
/// parser then judges it).
pub fn resolve(key: &str) -> Result<String, Error> {
    if key.is_empty() || key.split('.').any(str::is_empty) {
        return Err(Error::invalid(key, "not a case-file key"));
    }
    if NUMERIC_KEYS.contains(&key) {
        return Ok(key.to_string());
    }
    match candidates(key).as_slice() {
        [one] => Ok((*one).to_string()),
        [] if key.contains('.') => Ok(key.to_string()),
        [] => Err(Error::invalid(
            key,
            "unknown case-file key; give its dotted name, e.g. mesh.friction_coefficient",
        )),
        many => Err(Error::invalid(
            key,
            format!("ambiguous: give one of {}", many.join(", ")),
        )),
    }
}

/// The known keys whose dotted name ends with `.key` (or is `key`).
pub(crate) fn candidates(key: &str) -> Vec<&'static str> {
    let suffix = format!(".{key}");
    NUMERIC_KEYS
        .iter()
        .copied()
        .filter(|k| *k == key || k.ends_with(&suffix))
        .collect()
}

/// `value` as the TOML type the key takes: an integral float for an integer key becomes
/// an integer; a fractional one is refused.
fn typed(key: &str, value: toml::Value) -> Result<toml::Value, Error> {
    match value {
        toml::Value::Float(x) if INTEGER_KEYS.contains(&key) => {
            if x.fract() == 0.0 && x.abs() < 9.0e15 {
                Ok(toml::Value::Integer(x as i64))
            } else {
                Err(Error::invalid(key, format!("must be an integer, got {x}")))
            }
        }
        v => Ok(v),
    }
}

/// Sets `key` (dotted, resolved) to `value` in `table`, creating sections as needed.
pub(crate) fn set(table: &mut toml::Table, key: &str, value: toml::Value) -> Result<(), Error> {
    let key = resolve(key)?;
    let value = typed(&key, value)?;
    let mut parts: Vec<&str> = key.split('.').collect();
    let last = parts.pop().unwrap_or_default();
    let mut t = table;
    let mut path = String::new();
    for p in parts {
        if !path.is_empty() {
            path.push('.');
        }
        path.push_str(p);
        let entry = t
            .entry(p.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        t = match entry {
            toml::Value::Table(sub) => sub,
            other => {
                return Err(Error::invalid(
                    &path,
                    format!("is a {}, not a section", other.type_str()),
                ));
            }
        };
    }
    t.insert(last.to_string(), value);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resolution() {
        assert_eq!(
            resolve("friction_coefficient").unwrap(),
            "mesh.friction_coefficient"
        );
        assert_eq!(
            resolve("relief_pinion.amount").unwrap(),
            "mesh.stiffness.relief_pinion.amount"
        );
        assert_eq!(resolve("load.torque_pinion").unwrap(), "load.torque_pinion");
        let e = resolve("damping_ratio").unwrap_err().to_string();
        assert!(e.contains("mesh.damping_ratio") && e.contains("bearings.damping_ratio"));
        assert!(resolve("nonsense").is_err());
        assert!(resolve("mesh..x").is_err());
    }

    #[test]
    fn integer_keys_take_integral_values() {
        let mut t = toml::Table::new();
        set(&mut t, "order", toml::Value::Float(12.0)).unwrap();
        assert_eq!(t["solver"]["order"], toml::Value::Integer(12));
        assert!(set(&mut t, "order", toml::Value::Float(1.5)).is_err());
    }
}
