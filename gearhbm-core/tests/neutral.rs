//! Without damping the linear model's multipliers lie on the unit circle outside its
//! instability tongues (`det Φ = 1`), and round-off puts the largest a few 1e-15 on either
//! side of 1: every method reports such a response stable (bounded), with the same
//! verdict, and an unstable one (inside a tongue) unstable.

mod common;

use gearhbm_core::hbm::{Method, SolverOptions, Variant};
use gearhbm_core::model::GearModel;
use gearhbm_core::solution::NEUTRAL;
use gearhbm_core::solver::Solver;

#[test]
fn an_undamped_response_is_stable_by_every_method_alike() {
    let mut input = common::nasa_input();
    input.damping_ratio = 0.0;
    input.friction_coefficient = 0.0;
    let model = GearModel::new(&input).unwrap();
    let galerkin = Solver::new(&model, SolverOptions::default()).unwrap();
    let time = Solver::new(
        &model,
        SolverOptions::given(Method::Time, 8, Variant::Exact),
    )
    .unwrap();
    let mut neutral = 0;
    let mut unstable = 0;
    // 2,000 to 40,000 rpm: stable speeds, and the principal tongue near twice the
    // natural frequency (nasa-like: about 30,600–32,400 rpm damped)
    for k in 0..40 {
        let rpm = 2000.0 * (20.0_f64).powf(k as f64 / 39.0);
        let (Ok(a), Ok(b)) = (galerkin.solve_with_stability(rpm), time.solve(rpm)) else {
            // an undamped resonance: refused as singular by the harmonic balance
            continue;
        };
        let (a, b) = (a.stability.unwrap(), b.stability.unwrap());
        assert_eq!(a.stable, b.stable, "{rpm} rpm: {a:?} against {b:?}");
        if (a.max_multiplier - 1.0).abs() <= NEUTRAL {
            neutral += 1;
            assert!(a.stable, "{rpm} rpm: {a:?}");
        } else if a.max_multiplier > 1.0 {
            unstable += 1;
            assert!(!a.stable, "{rpm} rpm: {a:?}");
        }
    }
    assert!(
        neutral >= 20 && unstable >= 1,
        "{neutral} neutral, {unstable} unstable"
    );
}
