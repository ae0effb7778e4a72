//! The case file's sections as serde reads them (every section refuses unknown keys).

use serde::Deserialize;

use crate::contact_section::ContactSection;
use crate::numbers::{number, opt_number};
use crate::solver_section::SolverSection;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct CaseFile {
    pub pair: PairSection,
    pub load: LoadSection,
    pub mesh: MeshSection,
    pub bearings: Option<BearingsSection>,
    pub contact: Option<ContactSection>,
    #[serde(default)]
    pub solver: SolverSection,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct PairSection {
    pub pinion_teeth: i64,
    pub gear_teeth: i64,
    #[serde(default, deserialize_with = "opt_number")]
    pub base_radius_pinion: Option<f64>,
    #[serde(default, deserialize_with = "opt_number")]
    pub base_radius_gear: Option<f64>,
    #[serde(default, deserialize_with = "opt_number")]
    pub outside_radius_pinion: Option<f64>,
    #[serde(default, deserialize_with = "opt_number")]
    pub outside_radius_gear: Option<f64>,
    #[serde(default, deserialize_with = "opt_number")]
    pub center_distance: Option<f64>,
    #[serde(default, deserialize_with = "opt_number")]
    pub pressure_angle_deg: Option<f64>,
    #[serde(deserialize_with = "number")]
    pub inertia_pinion: f64,
    #[serde(deserialize_with = "number")]
    pub inertia_gear: f64,
    #[serde(default, deserialize_with = "opt_number")]
    pub mass_pinion: Option<f64>,
    #[serde(default, deserialize_with = "opt_number")]
    pub mass_gear: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct LoadSection {
    #[serde(deserialize_with = "number")]
    pub torque_pinion: f64,
    #[serde(default, deserialize_with = "opt_number")]
    pub torque_gear: Option<f64>,
    #[serde(default, deserialize_with = "opt_number")]
    pub speed_rpm: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct MeshSection {
    #[serde(default, deserialize_with = "opt_number")]
    pub friction_coefficient: Option<f64>,
    #[serde(default, deserialize_with = "opt_number")]
    pub damping_ratio: Option<f64>,
    pub stiffness: toml::Table,
    pub static_error: Option<StaticErrorSection>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct StaticErrorSection {
    pub tau: Vec<toml::Value>,
    pub e: Vec<toml::Value>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct BearingsSection {
    #[serde(deserialize_with = "number")]
    pub stiffness_x: f64,
    #[serde(deserialize_with = "number")]
    pub stiffness_y: f64,
    #[serde(default, deserialize_with = "opt_number")]
    pub damping_ratio: Option<f64>,
    #[serde(default, deserialize_with = "opt_number")]
    pub stiffness_x_gear: Option<f64>,
    #[serde(default, deserialize_with = "opt_number")]
    pub stiffness_y_gear: Option<f64>,
    #[serde(default, deserialize_with = "opt_number")]
    pub damping_ratio_gear: Option<f64>,
}
