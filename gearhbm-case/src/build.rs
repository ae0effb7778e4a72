//! From the parsed sections to the model input: the pair geometry (as given, or derived
//! from the gear blanks), the load, the mesh, the bearings.

use std::path::Path;

use gearhbm_core::bearings::Bearings;
use gearhbm_core::error::Error;
use gearhbm_core::geometry::PairInput;
use gearhbm_core::mesh_stiffness::{MeshStiffness, StaticMesh};
use gearhbm_core::model::GearInput;

use crate::file::{CaseFile, PairSection};
use crate::numbers::value_numbers;
use crate::stiffness::{StiffnessSpec, stiffness};

fn teeth(key: &str, v: i64) -> Result<u32, Error> {
    if v <= 0 {
        return Err(Error::invalid(
            key,
            format!("must be a positive integer, got {v}"),
        ));
    }
    // above u32 the count is refused as the model refuses any count over its limit
    let limit = gearhbm_core::limits::TEETH_MAX;
    u32::try_from(v).map_err(|_| {
        Error::invalid(
            key,
            format!("{v} teeth: the limit is {limit} (the largest gears have a few hundred)"),
        )
    })
}

pub(crate) type Built = (
    GearInput,
    Option<Bearings>,
    Option<(MeshStiffness, StaticMesh)>,
);

/// The `[pair]` geometry: as given, or with `kind = "geometry"` derived from the blanks
/// (module, teeth, shifts); a `[pair]` value given as well must agree with the derived
/// one to 1e-6 relative (the tolerance of docs/model.md §1), else it is refused naming
/// the key.
fn pair_input(
    p: &PairSection,
    zp: u32,
    zg: u32,
    derived: Option<&PairInput>,
) -> Result<PairInput, Error> {
    let given = [
        ("base_radius_pinion", p.base_radius_pinion),
        ("base_radius_gear", p.base_radius_gear),
        ("outside_radius_pinion", p.outside_radius_pinion),
        ("outside_radius_gear", p.outside_radius_gear),
        ("center_distance", p.center_distance),
        ("pressure_angle_deg", p.pressure_angle_deg),
    ];
    let mut v = [0.0; 6];
    for (j, (name, value)) in given.iter().enumerate() {
        let key = format!("pair.{name}");
        v[j] = match (value, derived) {
            (Some(x), None) => *x,
            (None, None) => {
                return Err(Error::invalid(
                    key,
                    "missing (or give the gear geometry with [mesh.stiffness] kind = \"geometry\")",
                ));
            }
            (given, Some(d)) => {
                let want = [
                    d.base_radius_pinion,
                    d.base_radius_gear,
                    d.outside_radius_pinion,
                    d.outside_radius_gear,
                    d.center_distance,
                    d.pressure_angle.to_degrees(),
                ][j];
                if let Some(x) = given
                    && ((x - want).abs()
                        > gearhbm_core::geometry::CONSISTENCY_TOLERANCE * want.abs()
                        || x.is_nan())
                {
                    return Err(Error::invalid(
                        key,
                        format!(
                            "is {x:?} but the [mesh.stiffness] gear geometry gives {want:.9e} (remove it, or make module, teeth, shifts and tip radii agree)"
                        ),
                    ));
                }
                want
            }
        };
    }
    Ok(PairInput {
        pinion_teeth: zp,
        gear_teeth: zg,
        base_radius_pinion: v[0],
        base_radius_gear: v[1],
        outside_radius_pinion: v[2],
        outside_radius_gear: v[3],
        center_distance: v[4],
        pressure_angle: v[5].to_radians(),
    })
}

pub(crate) fn build(f: &CaseFile, base: &Path) -> Result<Built, Error> {
    let p = &f.pair;
    let zp = teeth("pair.pinion_teeth", p.pinion_teeth)?;
    let zg = teeth("pair.gear_teeth", p.gear_teeth)?;
    let (pair, stiffness, mesh_geometry) = match stiffness(&f.mesh.stiffness, base, zp, zg)? {
        StiffnessSpec::Given(s) => (pair_input(p, zp, zg, None)?, s, None),
        StiffnessSpec::Geometry(gi) => {
            let derived = gi.pair_input()?;
            let pair = pair_input(p, zp, zg, Some(&derived))?;
            let mesh = gi.build()?;
            let sm = mesh.static_mesh(f.load.torque_pinion)?;
            (pair, sm.stiffness_input(), Some((mesh, sm)))
        }
    };
    let static_error = match &f.mesh.static_error {
        None => None,
        Some(s) => Some((
            value_numbers("mesh.static_error.tau", &toml::Value::Array(s.tau.clone()))?,
            value_numbers("mesh.static_error.e", &toml::Value::Array(s.e.clone()))?,
        )),
    };
    let input = GearInput {
        pair,
        inertia_pinion: p.inertia_pinion,
        inertia_gear: p.inertia_gear,
        torque_pinion: f.load.torque_pinion,
        torque_gear: f.load.torque_gear,
        friction_coefficient: f.mesh.friction_coefficient.unwrap_or(0.0),
        damping_ratio: f.mesh.damping_ratio.unwrap_or(0.0),
        stiffness,
        static_error,
    };
    for (key, m) in [
        ("pair.mass_pinion", p.mass_pinion),
        ("pair.mass_gear", p.mass_gear),
    ] {
        if let Some(m) = m {
            if !(m.is_finite() && m > 0.0) {
                return Err(Error::invalid(
                    key,
                    format!("must be a positive finite number, got {m:?}"),
                ));
            }
            gearhbm_core::limits::MASS.check(key, m)?;
        }
    }
    let bearings = match &f.bearings {
        None => None,
        Some(b) => {
            let (Some(mp), Some(mg)) = (p.mass_pinion, p.mass_gear) else {
                return Err(Error::invalid(
                    "bearings",
                    "bearing outputs need the masses: set pair.mass_pinion and pair.mass_gear",
                ));
            };
            let zeta = b.damping_ratio.unwrap_or(0.0);
            let bi = Bearings {
                mass_pinion: mp,
                mass_gear: mg,
                stiffness_x_pinion: b.stiffness_x,
                stiffness_y_pinion: b.stiffness_y,
                stiffness_x_gear: b.stiffness_x_gear.unwrap_or(b.stiffness_x),
                stiffness_y_gear: b.stiffness_y_gear.unwrap_or(b.stiffness_y),
                damping_ratio_pinion: zeta,
                damping_ratio_gear: b.damping_ratio_gear.unwrap_or(zeta),
            };
            bi.validate()?;
            Some(bi)
        }
    };
    Ok((input, bearings, mesh_geometry))
}
