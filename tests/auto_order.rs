//! The automatic order's error estimate does not lie: on every example case with a
//! profile stiffness (nasa-like, unequal, high-contact) and at speeds from 300 to
//! 30,000 rpm, the estimate is at least the actual error against the time-domain
//! reference, and the actual error is within the tolerance.
//!
//! Error measure: `max_{n=0..4} |δ_n − δ_n^ref| / |δ_1^ref|` with `δ_n = A_n − iB_n`, the
//! scale of the estimate itself. The reference (shooting at default settings, 16th
//! order Gauss–Legendre) agrees with an independent implementation to ≤ 4e-10, four
//! orders below the errors compared here.

use std::path::Path;

use gearhbm::case::Case;
use gearhbm::core::hbm::{Method, Order, SolverOptions, Variant};
use gearhbm::core::series::Series;
use gearhbm::core::solver::Solver;

const CASES: [&str; 3] = ["nasa-like", "unequal", "high-contact"];
const SPEEDS: [f64; 12] = [
    300.0, 500.0, 700.0, 1000.0, 1500.0, 2000.0, 3000.0, 5000.0, 8000.0, 12000.0, 20000.0, 30000.0,
];
const TOLERANCE: f64 = 1e-4;

fn error(x: &Series, reference: &Series) -> f64 {
    (0..=4)
        .map(|n| {
            let (a, b) = x.coef(n);
            let (ra, rb) = reference.coef(n);
            (a - ra).hypot(b - rb)
        })
        .fold(0.0, f64::max)
        / reference.amplitude(1)
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "36 time-domain references and automatic orders up to N = 128: run with --release"
)]
fn estimate_bounds_the_error_at_every_speed() {
    let mut failures = Vec::new();
    for case in CASES {
        let file = format!("{}/examples/cases/{case}.toml", env!("CARGO_MANIFEST_DIR"));
        check(case, &file, &SPEEDS, &mut failures);
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// The generated pair whose true error exceeded the tolerance under the rule of before
/// 2026-12-24 (a first order of 4: N = 16, estimate 9.0e-5, error 1.06e-4 at 3,406 rpm,
/// its first critical speed; `docs/performance.md`, "Automatic order"): the error is
/// within the tolerance and at most the estimate, at that speed and beside it.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "time-domain references and automatic orders up to N = 32: run with --release"
)]
fn generated_pair_at_its_critical_speed() {
    assert_honest("random-pair-548", &[3400.0, 3406.0, 3410.0]);
}

/// The generated pair whose first ratio misled the rule of before 2026-12-25 (29, credited
/// at 4: N = 32, estimate 7.7e-5, error 1.06e-4 at 4,985 rpm; `docs/performance.md`,
/// "The first ratio"): the error is within the tolerance and at most the estimate.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "time-domain references and automatic orders up to N = 64: run with --release"
)]
fn generated_pair_with_a_misleading_first_ratio() {
    assert_honest("first-ratio-pair", &[4980.0, 4985.039, 4990.0]);
}

/// The generated pair whose error stalls from N = 16 to 32 after a drop from 8 (the
/// change at 32 is 0.4–0.8 of its error; `docs/performance.md`, "A stall after a drop"):
/// the rule of before 2026-12-25 stopped at 32 with estimates of 9.9e-5 and 2.2e-5
/// against errors of 1.24e-4 and 5.1e-5 at these two speeds.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "time-domain references and automatic orders up to N = 64: run with --release"
)]
fn generated_pair_whose_error_stalls_after_a_drop() {
    assert_honest("stall-pair", &[776.961, 1067.026]);
}

/// The generated pair whose stiffness table has a plateau that changes only in its last
/// digits, which put its damping harmonics off by 0.1–0.3 % before the square-root
/// integrals were taken without cancellation (docs/model.md §4, "Damping"): errors of
/// 7.1e-4 and 1.7e-4 against estimates of 2.7e-5 and 7.7e-5 at these two speeds.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "time-domain references and automatic orders up to N = 64: run with --release"
)]
fn generated_pair_with_a_plateau_in_its_last_digits() {
    assert_honest("plateau-pair", &[1177.63, 2123.76]);
}

/// A stiff generated pair at a few hundred rpm (natural frequency 110–170 mesh harmonics
/// up), which the former default `max_order` of 256 left unconverged (estimates 1.2e-4
/// to 4.2e-4): with the default of 512 it converges, within the tolerance and the
/// estimate.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "time-domain references and automatic orders up to N = 512: run with --release"
)]
fn stiff_pair_at_low_speed_converges_by_the_default_maximum() {
    assert_honest("stiff-pair", &[337.31, 455.392]);
}

/// [`check`] of the case `tests/data/{name}.toml` at `speeds`, failing on any record.
fn assert_honest(name: &str, speeds: &[f64]) {
    let file = format!("{}/tests/data/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    let mut failures = Vec::new();
    check(name, &file, speeds, &mut failures);
    assert!(failures.is_empty(), "{failures:#?}");
}

/// Solves `file` at `speeds` by the automatic order (tolerance [`TOLERANCE`], the
/// default maximum) and by the time reference, and records each speed where the order
/// did not converge, the estimate is below the error or the error above the tolerance.
fn check(name: &str, file: &str, speeds: &[f64], failures: &mut Vec<String>) {
    let c = Case::load(Path::new(file)).unwrap();
    let reference = Solver::new(
        c.model(),
        SolverOptions::given(Method::Time, 8, Variant::Exact),
    )
    .unwrap();
    let auto = Solver::new(
        c.model(),
        SolverOptions {
            order: Order::Auto {
                tolerance: TOLERANCE,
                max_order: gearhbm::core::hbm::options::DEFAULT_MAX_ORDER,
            },
            ..SolverOptions::default()
        },
    )
    .unwrap();
    for &rpm in speeds {
        let r = reference.solve(rpm).unwrap().dte;
        let a = auto.solve(rpm).unwrap();
        let est = a.error_estimate.unwrap();
        let err = error(&a.dte, &r);
        println!(
            "{name:>12} {rpm:>6} rpm: N = {:>3}, estimate {est:.2e}, error {err:.2e}, estimate/error {:.2}",
            a.order,
            est / err
        );
        if !(a.converged == Some(true) && est >= err && err <= TOLERANCE) {
            failures.push(format!(
                "{name} {rpm} rpm: N {} est {est:e} err {err:e}",
                a.order
            ));
        }
    }
}
