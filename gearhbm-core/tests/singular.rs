//! A singular `K_h` is an error that says so, never NaN output.

mod common;

use gearhbm_core::error::Error;
use gearhbm_core::hbm::{Method, Order, SolverOptions, Variant};
use gearhbm_core::model::{GearInput, GearModel};
use gearhbm_core::solver::Solver;
use gearhbm_core::stiffness::StiffnessInput;

/// Constant stiffness in both pairs, no friction, no damping: `K_h` is diagonal with
/// `2k − m_e (2πn/t_c)²` in the harmonic-n rows, which vanishes exactly where the mesh
/// frequency meets `sqrt(2k/m_e)/(2π)`. The fixed-order and run-time paths share one LU
/// and one singularity criterion, so both refuse the same speed.
#[test]
fn undamped_resonance_is_refused() {
    let k = 1.0e8;
    let input = GearInput {
        pair: common::nasa_pair(),
        inertia_pinion: 2.0e-4,
        inertia_gear: 2.0e-4,
        torque_pinion: 62.14,
        torque_gear: None,
        friction_coefficient: 0.0,
        damping_ratio: 0.0,
        stiffness: StiffnessInput::Table {
            tau: vec![0.0, 0.5],
            k: vec![vec![k, k], vec![k, k]],
        },
        static_error: None,
    };
    let model = GearModel::new(&input).unwrap();
    let wn = (2.0 * k / model.m_e).sqrt();
    let tc = std::f64::consts::TAU / wn;
    let rpm = 60.0 / (28.0 * tc);
    for method in [Method::Galerkin, Method::Fixed] {
        let s = Solver::new(
            &model,
            SolverOptions {
                method,
                order: Order::Given(4),
                variant: Variant::Exact,
                points: 0,
                subharmonic: 1,
            },
        )
        .unwrap();
        let e = s.solve(rpm).unwrap_err();
        // one LU and one criterion for both paths: refused by the estimated reciprocal
        // condition number, not by a path-specific pivot threshold
        let Error::Singular { rcond, .. } = e else {
            panic!("{method:?}: {e}")
        };
        assert!(
            rcond < gearhbm_core::hbm::linsolve::MIN_RCOND,
            "{method:?}: {rcond}"
        );
        assert!(e.to_string().contains("singular"), "{e}");
        // 1 % off resonance it solves, finitely
        let d = s.solve(rpm * 1.01).unwrap().dte;
        assert!(d.to_vec().iter().all(|v| v.is_finite()));
    }
}
