//! Fixtures: the nasa-like case (the values of `examples/cases/nasa-like.toml`) and a
//! low-torque unequal pair with a static error, whose resonance with a small backlash
//! strikes both flanks.

use gearhbm_core::geometry::PairInput;
use gearhbm_core::model::{GearInput, GearModel};
use gearhbm_core::stiffness::StiffnessInput;

pub fn nasa_like() -> GearModel {
    GearModel::new(&crate::common::nasa_input()).unwrap()
}

/// An unequal pair (25/40 teeth, module 3 mm, unequal inertias, so the friction factor
/// has `b ≠ 0`) at a low torque, with a static transmission error: with a small backlash
/// its resonance strikes both flanks.
fn low_torque_input() -> GearInput {
    let m = 0.003;
    let alpha = 20f64.to_radians();
    let (zp, zg) = (25.0, 40.0);
    let (rp, rg) = (m * zp / 2.0, m * zg / 2.0);
    GearInput {
        pair: PairInput {
            pinion_teeth: 25,
            gear_teeth: 40,
            base_radius_pinion: rp * alpha.cos(),
            base_radius_gear: rg * alpha.cos(),
            outside_radius_pinion: rp + m,
            outside_radius_gear: rg + m,
            center_distance: rp + rg,
            pressure_angle: alpha,
        },
        inertia_pinion: 1.0e-4,
        inertia_gear: 6.0e-4,
        torque_pinion: 8.0,
        torque_gear: None,
        friction_coefficient: 0.06,
        damping_ratio: 0.04,
        stiffness: StiffnessInput::Profile {
            rho: vec![0.0, 0.2, 0.6, 1.0, 1.4, 1.7],
            k: vec![2.0e7, 6.0e7, 9.0e7, 9.0e7, 6.0e7, 2.0e7],
        },
        static_error: Some((vec![0.0, 0.3, 0.7], vec![0.5e-6, -0.5e-6, 0.2e-6])),
    }
}

pub fn low_torque() -> GearModel {
    GearModel::new(&low_torque_input()).unwrap()
}
