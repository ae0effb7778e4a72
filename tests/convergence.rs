//! Convergence of the harmonic balance variants against the time-domain reference
//! (shooting, order 16 to round-off) on two designed cases: an unequal pair (`b ≠ 0`)
//! and a high contact ratio pair (`S = 2`). Run with `--nocapture` to print the table the
//! README shows.

use std::path::Path;

use gearhbm::accuracy::error;
use gearhbm::case::Case;
use gearhbm::core::hbm::{Method, SolverOptions, Variant};
use gearhbm::core::series::Series;
use gearhbm::core::solver::Solver;

const ORDERS: [usize; 6] = [4, 8, 16, 32, 64, 128];

struct Row {
    case: &'static str,
    rpm: f64,
    exact: Vec<f64>,
    truncated: Vec<f64>,
    collocation: Vec<f64>,
    collocation_scaled: Vec<f64>,
}

fn study(file: &str, case: &'static str, rpm: f64) -> Row {
    let c = Case::load(Path::new(file)).unwrap();
    let reference = Solver::new(
        c.model(),
        SolverOptions::given(Method::Time, 8, Variant::Exact),
    )
    .unwrap()
    .solve(rpm)
    .unwrap()
    .dte;
    let run_with = |m: Method, v: Variant, f: fn(&Series, &Series) -> f64| -> Vec<f64> {
        ORDERS
            .iter()
            .map(|&n| {
                let s = Solver::new(c.model(), SolverOptions::given(m, n, v)).unwrap();
                f(&s.solve(rpm).unwrap().dte, &reference)
            })
            .collect()
    };
    let run = |m: Method, v: Variant| run_with(m, v, error);
    Row {
        case,
        rpm,
        exact: run(Method::Galerkin, Variant::Exact),
        truncated: run(Method::Galerkin, Variant::Truncated),
        collocation: run(Method::Collocation, Variant::Exact),
        collocation_scaled: run_with(Method::Collocation, Variant::Exact, error_scaled),
    }
}

fn rows() -> Vec<Row> {
    vec![
        study("examples/cases/nasa-like.toml", "nasa-like", 2000.0),
        study("examples/cases/unequal.toml", "unequal (b ≠ 0)", 1500.0),
        study("examples/cases/unequal.toml", "unequal (b ≠ 0)", 4000.0),
        study(
            "examples/cases/high-contact.toml",
            "high contact (S = 2)",
            2000.0,
        ),
        study(
            "examples/cases/high-contact.toml",
            "high contact (S = 2)",
            5000.0,
        ),
    ]
}

/// Local convergence rate `log2(e(N)/e(2N))` between entries `i` and `i+1`.
fn rate(e: &[f64], i: usize) -> f64 {
    (e[i] / e[i + 1]).log2()
}

#[test]
fn exact_converges_cubically_truncated_stalls_at_mu_over_n() {
    let rows = rows();
    println!(
        "| case | rpm | method | {} |",
        ORDERS.map(|n| format!("N = {n}")).join(" | ")
    );
    println!("|---|---|---|{}", "---|".repeat(ORDERS.len()));
    for r in &rows {
        for (name, e) in [
            ("galerkin E", &r.exact),
            ("galerkin T", &r.truncated),
            ("collocation", &r.collocation),
        ] {
            let cells: Vec<String> = e.iter().map(|x| format!("{x:.1e}")).collect();
            println!(
                "| {} | {} | {name} | {} |",
                r.case,
                r.rpm,
                cells.join(" | ")
            );
        }
    }
    for r in &rows {
        // E: once N is past the natural-frequency harmonic the error falls at least as
        // N^-2.5 (N^-3 expected, from the jumps of K: coefficients ~1/q, projection error
        // ~1/N^3); measured from N = 32 to 128.
        let e = &r.exact;
        assert!(
            rate(e, 3) > 2.5 && rate(e, 4) > 2.5,
            "{} {} rpm: E rates {:.2}, {:.2}",
            r.case,
            r.rpm,
            rate(e, 3),
            rate(e, 4)
        );
        assert!(
            e[4] < 1e-4,
            "{} {}: E at N = 64: {:.2e}",
            r.case,
            r.rpm,
            e[4]
        );
        // T: error ~ c μ / N at large N, i.e. halving per doubling (rate ≈ 1 within 0.5)
        let t = &r.truncated;
        for i in 3..5 {
            assert!(
                (rate(t, i) - 1.0).abs() < 0.5,
                "{} {} rpm: T rate {:.2} between N = {} and {}",
                r.case,
                r.rpm,
                rate(t, i),
                ORDERS[i],
                ORDERS[i + 1]
            );
        }
        // and E is far better than T at large N
        assert!(e[5] < 0.05 * t[5]);
        // collocation with M = 8(2N+1): only O(1/M) because of the jumps of K and C
        // (docs/model.md §6), and not monotone, since where the jumps fall between samples
        // changes with M. Assert the envelope: err · M bounded by the jump-error
        // constant, measured relative to the largest of |δ_1..δ_4| (aliasing spreads an absolute error over
        // every harmonic, so relative to a tiny δ_4 it looks large); observed ≤ 8, the
        // bound 10 leaves room for other cases. And the large-N error is far above E's.
        let c = &r.collocation_scaled;
        for (i, n) in ORDERS.iter().enumerate().skip(3) {
            let m = 8.0 * (2 * n + 1) as f64;
            println!(
                "{} {} rpm collocation N = {n}: err·M = {:.2}",
                r.case,
                r.rpm,
                c[i] * m
            );
            assert!(
                c[i] * m < 10.0,
                "{} {} rpm collocation N = {n}: {:.2e}",
                r.case,
                r.rpm,
                c[i]
            );
        }
        assert!(r.collocation[5] > 10.0 * e[5]);
    }
}

/// T's floor comes from friction: with μ = 0 it disappears (then T differs from E only
/// by the truncation of k_i, which is higher order), so the floor is the μ/N the model
/// predicts and not a bug in the assembly.
#[test]
fn truncated_floor_is_friction() {
    let c = Case::load(Path::new("examples/cases/unequal.toml"))
        .unwrap()
        .with("mesh.friction_coefficient", 0.0)
        .unwrap();
    let rpm = 1500.0;
    let reference = Solver::new(
        c.model(),
        SolverOptions::given(Method::Time, 8, Variant::Exact),
    )
    .unwrap()
    .solve(rpm)
    .unwrap()
    .dte;
    let t64 = error(
        &Solver::new(
            c.model(),
            SolverOptions::given(Method::Galerkin, 64, Variant::Truncated),
        )
        .unwrap()
        .solve(rpm)
        .unwrap()
        .dte,
        &reference,
    );
    let with_friction = &study("examples/cases/unequal.toml", "unequal", rpm).truncated[4];
    println!("T at N = 64: μ = 0 error {t64:.2e}, μ = 0.06 error {with_friction:.2e}");
    assert!(t64 < 0.1 * with_friction);
}

/// Largest error of mesh orders 1..4 relative to the largest of `|δ_1..δ_4|`: the scale
/// of an absolute error spread over all harmonics, as aliasing from the jumps is.
fn error_scaled(x: &Series, reference: &Series) -> f64 {
    let scale = (1..=gearhbm::accuracy::ORDERS_MEASURED)
        .map(|n| reference.amplitude(n))
        .fold(0.0, f64::max);
    (1..=gearhbm::accuracy::ORDERS_MEASURED)
        .map(|n| {
            let (a, b) = x.coef(n);
            let (ra, rb) = reference.coef(n);
            (a - ra).hypot(b - rb) / scale
        })
        .fold(0.0, f64::max)
}
