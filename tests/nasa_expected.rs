//! The nasa-like case against the independent time-domain solution shipped in
//! `tests/data/nasa-like.expected.json` (a copy of `shared/cases/`).

use std::path::Path;

use gearhbm::case::Case;
use gearhbm::core::hbm::Variant;
use gearhbm::core::hbm::galerkin::galerkin_operator;

fn expected() -> serde_json::Value {
    let text = std::fs::read_to_string("tests/data/nasa-like.expected.json").unwrap();
    serde_json::from_str(&text).unwrap()
}

fn case() -> Case {
    Case::load(Path::new("examples/cases/nasa-like.toml")).unwrap()
}

/// Galerkin, exact coefficients, N = 64: δ₁..δ₄ within 1e-3 relative (the accuracy table of docs/model.md reports
/// 6e-7–1.4e-5 at 2000 rpm, so 1e-3 leaves room only for a real error).
#[test]
fn galerkin_exact_n64_matches_reference() {
    let c = case();
    let e = expected();
    let op = galerkin_operator(c.model(), Variant::Exact, 64, 1).unwrap();
    for s in e["speeds"].as_array().unwrap() {
        let rpm = s["speed_rpm"].as_f64().unwrap();
        let tc = c.model().mesh_period_rpm(rpm);
        let d = op.at(tc).solve().unwrap();
        let amp = s["dte_amplitude"].as_array().unwrap();
        let ph = s["dte_phase"].as_array().unwrap();
        let mean = s["dte_mean"].as_f64().unwrap();
        assert!(
            (d.mean / mean - 1.0).abs() < 1e-3,
            "{rpm} rpm mean {} vs {mean}",
            d.mean
        );
        for n in 1..=4 {
            let a = amp[n - 1].as_f64().unwrap();
            let p = ph[n - 1].as_f64().unwrap();
            let z = num_complex::Complex64::from_polar(a, p);
            let (an, bn) = d.coef(n);
            let zc = num_complex::Complex64::new(an, -bn);
            let rel = (zc - z).norm() / a;
            eprintln!("{rpm} rpm n={n}: rel {rel:.2e}");
            assert!(
                rel < 1e-3,
                "{rpm} rpm, mesh order {n}: relative error {rel:.3e}"
            );
        }
    }
}

fn solve_with(
    method: &str,
    order: i64,
    coefficients: &str,
) -> Vec<(f64, gearhbm::core::solution::Solution)> {
    use gearhbm::case::{OrderValue, SolverSection};
    let c = case();
    let e = expected();
    let sec = SolverSection {
        order: Some(OrderValue::Number(order)),
        method: Some(method.into()),
        coefficients: Some(coefficients.into()),
        ..Default::default()
    };
    let solver = gearhbm::core::solver::Solver::new(c.model(), sec.options().unwrap()).unwrap();
    e["speeds"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            let rpm = s["speed_rpm"].as_f64().unwrap();
            (rpm, solver.solve(rpm).unwrap())
        })
        .collect()
}

/// The time method (shooting, order-16 Gauss–Legendre) reproduces every harmonic of the
/// independent reference to 1e-6 of that harmonic's amplitude, the mean likewise, and
/// the Floquet multiplier. The reference carries 10 significant digits, so the floor of
/// this comparison is ~1e-10.
#[test]
fn time_method_matches_reference_to_1e6() {
    let e = expected();
    for ((rpm, sol), s) in solve_with("time", 8, "exact")
        .iter()
        .zip(e["speeds"].as_array().unwrap())
    {
        let amp = s["dte_amplitude"].as_array().unwrap();
        let ph = s["dte_phase"].as_array().unwrap();
        let mean = s["dte_mean"].as_f64().unwrap();
        assert!((sol.dte.mean / mean - 1.0).abs() < 1e-6);
        for n in 1..=8 {
            let a = amp[n - 1].as_f64().unwrap();
            let z = num_complex::Complex64::from_polar(a, ph[n - 1].as_f64().unwrap());
            let (an, bn) = sol.dte.coef(n);
            let rel = (num_complex::Complex64::new(an, -bn) - z).norm() / a;
            eprintln!("time {rpm} rpm n={n}: rel {rel:.2e}");
            assert!(
                rel < 1e-6,
                "{rpm} rpm, harmonic {n}: relative error {rel:.3e}"
            );
        }
        let stab = sol.stability.as_ref().unwrap();
        let m = s["max_floquet_multiplier"].as_f64().unwrap();
        eprintln!("floquet {rpm}: {} vs {m}", stab.max_multiplier);
        assert!((stab.max_multiplier - m).abs() < 1e-6 * m.max(1e-3));
        assert_eq!(stab.stable, s["stable"].as_bool().unwrap());
    }
}

/// `fixed` (generated formulas) and `galerkin` (run-time assembly) agree to round-off on
/// the real case, both variants.
#[test]
fn fixed_equals_galerkin_on_the_case() {
    for coef in ["exact", "truncated"] {
        for n in [1, 5, 8] {
            let f = solve_with("fixed", n, coef);
            let g = solve_with("galerkin", n, coef);
            for ((rpm, a), (_, b)) in f.iter().zip(&g) {
                let scale = b.dte.max_abs();
                for (x, y) in a.dte.to_vec().iter().zip(b.dte.to_vec()) {
                    assert!(
                        (x - y).abs() < 1e-12 * scale,
                        "{coef} N={n} {rpm} rpm: {x} vs {y}"
                    );
                }
            }
        }
    }
}

/// The transient + FFT option (from rest, DFT of the last period) against shooting. The
/// transient is run until the period-end state changes by < 1e-13. δ is C¹ (δ″ jumps
/// with K), so its harmonics fall as q⁻³ beyond the natural-frequency harmonic (≈ 32 at
/// 500 rpm, where |δ_128| ≈ 5e-10 m): the DFT of M = 4096 samples aliases about
/// |δ_128| (128/4096)³ ≈ 1.5e-14 m ≈ 4e-9 |δ_1| into each harmonic. The 1e-7 bound is that
/// plus the transient residual |μ|/(1 − |μ|) · 1e-13, with margin.
#[test]
fn transient_fft_agrees_with_shooting() {
    let c = case();
    for (rpm, shoot) in solve_with("time", 8, "exact") {
        let (d, periods) =
            gearhbm::core::reference::transient_dte(c.model(), rpm, 8, 1e-13, 20_000, 4096)
                .unwrap();
        let scale = shoot.dte.amplitude(1);
        for n in 0..=8 {
            let (a, b) = d.coef(n);
            let (ra, rb) = shoot.dte.coef(n);
            let err = (a - ra).hypot(b - rb) / scale;
            assert!(
                err < 1e-7,
                "{rpm} rpm harmonic {n}: {err:.2e} after {periods} periods"
            );
        }
        eprintln!("{rpm} rpm: transient took {periods} mesh periods");
    }
}

/// Parametric instability: near twice the natural frequency (docs/model.md §7: about
/// 30,500–33,000 rpm for nasa-like) a Floquet multiplier leaves the unit circle. Every
/// method still returns the periodic solution, finite, and says `stable = false`.
#[test]
fn unstable_speed_is_reported_not_hidden() {
    let c = case();
    let auto =
        gearhbm::core::solver::Solver::new(c.model(), gearhbm::core::hbm::SolverOptions::default())
            .unwrap();
    let inside = auto.solve_with_stability(31_500.0).unwrap();
    let st = inside.stability.as_ref().unwrap();
    assert!(
        !st.stable && st.max_multiplier > 1.0,
        "{}",
        st.max_multiplier
    );
    assert!(inside.dte.to_vec().iter().all(|v| v.is_finite()));
    let outside = auto.solve_with_stability(29_000.0).unwrap();
    assert!(outside.stability.unwrap().stable);
    // the time reference computes the unstable periodic solution too, and agrees (the
    // automatic order's estimate is 1e-4, so 1e-3 on δ₁ has a margin of 10)
    let ts = gearhbm::core::solver::Solver::new(
        c.model(),
        gearhbm::case::SolverSection {
            order: Some(gearhbm::case::OrderValue::Number(16)),
            method: Some("time".into()),
            ..Default::default()
        }
        .options()
        .unwrap(),
    )
    .unwrap()
    .solve(31_500.0)
    .unwrap();
    assert!(!ts.stability.unwrap().stable);
    let rel = (ts.dte.amplitude(1) - inside.dte.amplitude(1)).abs() / ts.dte.amplitude(1);
    assert!(rel < 1e-3, "{rel}");
}
