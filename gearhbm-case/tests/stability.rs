//! Stability maps against exact theory (Meissner's equation) and the nasa-like case's
//! principal tongue.

use gearhbm_case::Case;
use gearhbm_core::stability::boundary::crossings;
use gearhbm_core::stability::meissner::RectangularWave;

fn case_path(name: &str) -> String {
    format!("{}/../examples/cases/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// nasa-like with a rectangular-wave stiffness and no friction: piecewise-constant
/// coefficients, so the exact monodromy is a product of two matrix exponentials.
fn rectangular() -> Case {
    Case::load(case_path("nasa-like.toml"))
        .unwrap()
        .with_all([
            ("friction_coefficient", 0.0.into()),
            ("mesh.stiffness", {
                let mut t = toml::Table::new();
                t.insert("kind".into(), "rectangular".into());
                t.insert("k".into(), 9.0e7.into());
                toml::Value::Table(t)
            }),
        ])
        .unwrap()
}

fn grid(from: f64, to: f64, steps: usize) -> Vec<f64> {
    gearhbm_core::solver::speed_grid(from, to, steps)
}

#[test]
fn map_boundaries_match_the_closed_form() {
    let case = rectangular();
    // 50 rpm spacing resolves the tongues p = 1, 2, 3 of ζ = 0.01 (the p = 3 tongue is
    // about 200 rpm wide) and p = 1, 2 of ζ = 0.02
    let speeds = grid(10_000.0, 40_000.0, 601);
    let zetas = [0.01, 0.02];
    let map = case
        .stability_map(&speeds, "damping_ratio", &zetas)
        .unwrap();
    assert_eq!(map.key, "mesh.damping_ratio");
    let mut tongues_seen = 0;
    for (i, &z) in zetas.iter().enumerate() {
        let c = case.with("mesh.damping_ratio", z).unwrap();
        let exact = RectangularWave::of_model(c.model()).unwrap();
        let on_grid: Vec<f64> = speeds.iter().map(|&r| exact.max_multiplier(r)).collect();
        // every grid point: shooting (Gauss–Legendre, order 16, at round-off on constant
        // pieces) against the closed form; a multiplier is O(1), so 1e-10 leaves a
        // margin of 1e3 over the accumulated round-off of ~30 steps
        for (m, e) in map.row(i).iter().zip(&on_grid) {
            assert!((m - e).abs() < 1e-10, "ζ = {z}: {m} vs {e}");
        }
        // the boundaries, each located by Brent to 1e-13 relative on both
        let from_map = crossings(
            |r| Ok(c.max_multiplier(r).unwrap()),
            &speeds,
            map.row(i),
            1e-13,
        )
        .unwrap();
        let from_exact =
            crossings(|r| Ok(exact.max_multiplier(r)), &speeds, &on_grid, 1e-13).unwrap();
        assert_eq!(from_map.len(), from_exact.len(), "ζ = {z}");
        assert!(from_map.len() >= 4, "ζ = {z}: {from_map:?}");
        for (a, b) in from_map.iter().zip(&from_exact) {
            let rel = (a.rpm - b.rpm).abs() / b.rpm;
            println!(
                "ζ = {z}: boundary {:.6} rpm (exact {:.6}), relative {rel:.1e}",
                a.rpm, b.rpm
            );
            assert_eq!(a.entering, b.entering);
            // the multipliers agree to ~1e-13 and cross 1 with a slope of order one
            // per unit relative speed, so 1e-8 is the requirement with a wide margin
            assert!(rel < 1e-8, "ζ = {z}: {} vs {}", a.rpm, b.rpm);
        }
        tongues_seen += from_map.len() / 2;
    }
    // ζ = 0.01: p = 1, 2, 3; ζ = 0.02: p = 1, 2
    assert_eq!(tongues_seen, 5);
    // each tongue labelled by the resonance 2 f_n / p nearest to it, with the parity of
    // the multiplier that leaves the unit circle: −1 for odd p, +1 for even p
    let labels: Vec<String> = map
        .tongues()
        .iter()
        .filter_map(|t| t.resonance.as_ref().map(|r| r.label(&["n"])))
        .collect();
    for l in ["2f_n", "2f_n/2", "2f_n/3"] {
        assert!(labels.iter().any(|x| x == l), "{l} not in {labels:?}");
    }
}

#[test]
fn nasa_like_principal_tongue_at_twice_the_natural_frequency() {
    let case = Case::load(case_path("nasa-like.toml")).unwrap();
    let speeds = grid(25_000.0, 40_000.0, 61);
    let c = case.stability_crossings(&speeds, 1e-10).unwrap();
    println!("{c:?}");
    assert_eq!(c.len(), 2, "{c:?}");
    assert!(c[0].entering && !c[1].entering);
    // docs/model.md §7: unstable near 30,500–33,000 rpm with ζ = 0.05 (a rounded
    // statement; the tongue measured here is 30,589–32,449 rpm, docs/stability.md)
    assert!((30_500.0..30_700.0).contains(&c[0].rpm), "{}", c[0].rpm);
    assert!((32_300.0..33_000.0).contains(&c[1].rpm), "{}", c[1].rpm);
    // the critical speed of `modes` (mesh order 1 at f_NS, doubled) lies inside
    let m = case.modes().unwrap();
    let principal = 2.0 * 60.0 * m.sdof_hz / 28.0;
    assert!(c[0].rpm < principal && principal < c[1].rpm, "{principal}");
}

#[test]
fn keys_that_cannot_change_the_multipliers_are_refused() {
    let case = Case::load(case_path("nasa-like.toml")).unwrap();
    let speeds = [20_000.0, 30_000.0];
    for key in [
        "stiffness_x",
        "bearings.damping_ratio",
        "mass_pinion",
        "speed_rpm",
        "order",
        "torque_gear",
    ] {
        let e = case
            .stability_map(&speeds, key, &[1.0, 2.0])
            .unwrap_err()
            .to_string();
        assert!(e.contains("not a stability-map parameter"), "{key}: {e}");
    }
    // a torque with a profile stiffness: K and C do not depend on it
    let e = case
        .stability_map(&speeds, "torque_pinion", &[30.0, 60.0])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("load.torque_pinion") && e.contains("unchanged"),
        "{e}"
    );
    // from the gear geometry: a perfect involute's stiffness is the same at every torque,
    // a tip relief's is not (the load closes it over a longer part of the cycle)
    // (at 10 and 100 N m the recomputed stiffness differs by round-off, 1e-16: that is
    // no change either)
    for torques in [[30.0, 60.0], [10.0, 100.0]] {
        let e = Case::load(case_path("geometry.toml"))
            .unwrap()
            .stability_map(&speeds, "torque_pinion", &torques)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("unchanged") && e.contains("perfect involute"),
            "{e}"
        );
    }
    let relief = Case::load(case_path("geometry-relief.toml")).unwrap();
    let m = relief
        .stability_map(&speeds, "torque_pinion", &[30.0, 60.0])
        .unwrap();
    assert!(m.at(0, 0) != m.at(1, 0));
    // μ changes K and C
    let m = case
        .stability_map(&speeds, "friction_coefficient", &[0.0, 0.1])
        .unwrap();
    assert_eq!(m.key, "mesh.friction_coefficient");
    assert_eq!(m.max_multiplier.len(), 4);
    assert!(m.at(0, 1) != m.at(1, 1));
}
