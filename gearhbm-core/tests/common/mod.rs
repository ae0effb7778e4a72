//! Fixtures shared by the integration tests.

use gearhbm_core::geometry::PairInput;
use gearhbm_core::model::GearInput;
use gearhbm_core::stiffness::StiffnessInput;

/// The gear pair of examples/cases/nasa-like.toml.
pub fn nasa_pair() -> PairInput {
    PairInput {
        pinion_teeth: 28,
        gear_teeth: 28,
        base_radius_pinion: 0.04176934,
        base_radius_gear: 0.04176934,
        outside_radius_pinion: 0.047625,
        outside_radius_gear: 0.047625,
        center_distance: 0.0889,
        pressure_angle: 20f64.to_radians(),
    }
}

/// examples/cases/nasa-like.toml.
#[allow(dead_code)]
pub fn nasa_input() -> GearInput {
    GearInput {
        pair: nasa_pair(),
        inertia_pinion: 2.0e-4,
        inertia_gear: 2.0e-4,
        torque_pinion: 62.14,
        torque_gear: None,
        friction_coefficient: 0.04,
        damping_ratio: 0.05,
        stiffness: StiffnessInput::Profile {
            rho: vec![0.0, 0.1, 0.3, 0.64, 1.0, 1.34, 1.54, 1.64],
            k: vec![1.5e7, 4.0e7, 8.0e7, 9.5e7, 9.5e7, 8.0e7, 4.0e7, 1.5e7],
        },
        static_error: None,
    }
}
