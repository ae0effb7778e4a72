//! One test per failure class of the robustness review (panic, out of memory, unbounded
//! run, non-finite output), each on the minimal input that showed it, through the library
//! API (`Case`, `Solver`): every one ends in an answer or an `Err` that names the key.

use std::path::Path;

use gearhbm_case::{Case, CaseError, OrderValue, SolverOverrides};
use gearhbm_core::error::Error;
use gearhbm_core::hbm::{Order, SolverOptions};
use gearhbm_core::solver::Solver;

const BASE: &str = include_str!("../../examples/cases/nasa-like.toml");

fn edit(from: &str, to: &str) -> String {
    assert!(
        BASE.contains(from),
        "test bug: {from:?} not in the base case"
    );
    BASE.replacen(from, to, 1)
}

fn parse(text: &str) -> Result<Case, CaseError> {
    Case::parse(text, "case", Path::new("."))
}

#[track_caller]
fn refused(r: Result<Case, CaseError>, key: &str, needle: &str) {
    let e = r.expect_err("accepted");
    let msg = e.to_string();
    assert_eq!(e.key(), Some(key), "{msg}");
    assert!(msg.contains(needle), "{msg:?} lacks {needle:?}");
}

fn base() -> Case {
    parse(BASE).expect("the base case")
}

// --- panic: an order near usize::MAX overflowed the capacity of the matrices -----------

#[test]
fn panic_class_huge_order_is_refused_before_allocating() {
    refused(
        parse(&edit("order = \"auto\"", "order = 9223372036854775807")),
        "solver.order",
        "the limit is N = 2000",
    );
    let o = SolverOverrides {
        max_order: Some(i64::MAX),
        ..Default::default()
    };
    refused(
        base().with_solver(&o),
        "solver.max_order",
        "the limit is N = 2000",
    );
    // the library entry point itself, without the case layer
    let opts = SolverOptions {
        order: Order::Given(usize::MAX),
        ..Default::default()
    };
    let e = Solver::new(base().model(), opts).err().expect("accepted");
    assert!(e.to_string().contains("solver.order"), "{e}");
}

// --- out of memory: max_order = 1e9 allocated 8 GB --------------------------------------

#[test]
fn oom_class_estimate_and_limit_in_the_message() {
    let o = SolverOverrides {
        max_order: Some(1_000_000_000),
        ..Default::default()
    };
    let e = base().with_solver(&o).expect_err("accepted").to_string();
    // 2N+1 = 2e9+1 rows: the estimate in GB and the limit
    assert!(
        e.contains("2000000001 × 2000000001") && e.contains("GB"),
        "{e}"
    );
}

// --- unbounded: N = 5000 ran ~12 min; 10^4-node tables ran past 20 s ---------------------

#[test]
fn unbounded_class_order_and_nodes_refused_with_estimates() {
    let o = SolverOverrides {
        order: Some(OrderValue::Number(5000)),
        ..Default::default()
    };
    let e = base().with_solver(&o).expect_err("accepted").to_string();
    assert!(e.contains("min") && e.contains("N³"), "{e}");
    // a table beyond the node limit is refused by its tau key before any work
    let n = gearhbm_core::limits::MAX_TABLE_NODES + 1;
    let tau: Vec<String> = (0..n).map(|j| format!("{}", j as f64 / n as f64)).collect();
    let e: Vec<String> = (0..n).map(|_| "0.0".to_string()).collect();
    let text = edit(
        "[bearings]",
        &format!(
            "[mesh.static_error]\ntau = [{}]\ne = [{}]\n\n[bearings]",
            tau.join(","),
            e.join(",")
        ),
    );
    refused(parse(&text), "mesh.static_error.tau", "the limit is 200000");
}

/// A 10⁴-node static error solves at the automatic order (release only: the debug
/// build is ~30 times slower; the timing itself is in benches/large_tables.rs).
#[test]
#[cfg_attr(debug_assertions, ignore = "release only (debug is ~30x slower)")]
fn unbounded_class_large_table_solves() {
    let n = 10_000;
    let tau: Vec<String> = (0..n).map(|j| format!("{}", j as f64 / n as f64)).collect();
    let e: Vec<String> = (0..n)
        .map(|j| {
            format!(
                "{:e}",
                1e-6 * (std::f64::consts::TAU * j as f64 / n as f64).sin()
            )
        })
        .collect();
    let text = edit(
        "[bearings]",
        &format!(
            "[mesh.static_error]\ntau = [{}]\ne = [{}]\n\n[bearings]",
            tau.join(","),
            e.join(",")
        ),
    );
    let r = parse(&text).expect("case").solve(2000.0).expect("solve");
    assert!(r.solution.converged == Some(true));
}

// --- NaN / null / inf outputs -------------------------------------------------------------

#[test]
fn nan_class_extreme_magnitudes_are_refused_by_range() {
    // bearing stiffness 1e-254 N/m gave null in xp.mean
    refused(
        parse(&edit("stiffness_x = 4.8e7", "stiffness_x = 1e-254")),
        "bearings.stiffness_x",
        "outside the accepted range",
    );
    // torque 6e201 N m printed numbers of 1e296
    refused(
        parse(&edit("torque_pinion = 62.14", "torque_pinion = 6e201")),
        "load.torque_pinion",
        "outside the accepted range",
    );
    // a friction coefficient above 1
    refused(
        parse(&edit(
            "friction_coefficient = 0.04",
            "friction_coefficient = 1.5",
        )),
        "mesh.friction_coefficient",
        "outside the accepted range",
    );
    // 1e300 rpm gave null in K_h: the speed is named with the pitch-line velocity
    let e = base().solve(1e300).expect_err("accepted");
    assert_eq!(e.key(), Some("speed_rpm"));
    assert!(e.to_string().contains("pitch-line velocity"), "{e}");
    let e = base().solve(1e-300).expect_err("accepted").to_string();
    assert!(e.contains("quasi-static"), "{e}");
}

#[test]
fn nan_class_static_error_is_not_called_a_resonance() {
    let text = edit(
        "[bearings]",
        "[mesh.static_error]\ntau = [0.0, 0.5]\ne = [1e300, -1e300]\n\n[bearings]",
    );
    let e = parse(&text).expect_err("accepted");
    assert_eq!(e.key(), Some("mesh.static_error.e"));
    assert!(!e.to_string().contains("resonance"), "{e}");
}

#[test]
fn nan_class_nan_in_tau_is_blamed_on_tau() {
    let text = edit(
        "kind = \"profile\"\nrho = [0.0, 0.1, 0.3, 0.64, 1.0, 1.34, 1.54, 1.64]\nk = [1.5e7, 4.0e7, 8.0e7, 9.5e7, 9.5e7, 8.0e7, 4.0e7, 1.5e7]",
        "kind = \"table\"\ntau = [0.0, nan, 0.638, 1.0]\nk0 = [1.5e7, 4.0e7, 8.0e7, 9.5e7]\nk1 = [1.5e7, 4.0e7, 0.0, 0.0]",
    );
    refused(parse(&text), "mesh.stiffness.tau", "entry 1 is NaN");
}

#[test]
fn nan_class_ratio_of_zero_amplitudes_is_absent() {
    // with ν = 2 the odd ϑ-harmonics of x_p are zero: their ratio is None, never NaN
    let o = SolverOverrides {
        order: Some(OrderValue::Number(8)),
        subharmonic: Some(2),
        ..Default::default()
    };
    let r = base().with_solver(&o).unwrap().solve(2000.0).unwrap();
    let b = r.bearings.as_ref().expect("bearings");
    for v in b.yp_over_xp(8, 1).into_iter().flatten() {
        assert!(v.is_finite());
    }
    assert!(
        b.yp_over_xp(8, 1)[0].is_none(),
        "ϑ-harmonic 1 of x_p is zero"
    );
}

#[test]
fn overflow_is_reported_with_the_quantity() {
    let mut s = base().solver().unwrap().solve(2000.0).expect("solve");
    s.dte.cos[0] = f64::NAN;
    match s.check_finite() {
        Err(Error::Overflow { quantity, .. }) => assert_eq!(quantity, "dte"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn unused_keys_are_checked_too() {
    // tolerance applies to the automatic order only, but a bad value is refused anyway
    refused(
        parse(&edit("order = \"auto\"", "order = 8\ntolerance = 0")),
        "solver.tolerance",
        "positive",
    );
    // points = 0 means 8(2N+1)
    parse(&edit(
        "order = \"auto\"        # the paper used N = 5; \"auto\" raises N until the harmonics settle\nmethod = \"galerkin\"",
        "order = 4\nmethod = \"collocation\"\npoints = 0",
    ))
    .expect("points = 0 is the default")
    .solve(2000.0)
    .expect("solve");
}

// --- a value of the wrong type is named by the type expected, not by serde's internals ---

#[test]
fn a_value_of_the_wrong_type_says_what_was_expected() {
    for (from, to, expected) in [
        (
            "torque_pinion = 62.14",
            "torque_pinion = \"62.14\"",
            "invalid type: string \"62.14\", expected a number (an integer or a float)",
        ),
        (
            "order = \"auto\" ",
            "order = 5.5 ",
            "invalid type: floating point `5.5`, expected an integer order or \"auto\"",
        ),
    ] {
        let msg = parse(&edit(from, to)).expect_err("accepted").to_string();
        assert!(msg.contains(expected), "{msg}");
        assert!(!msg.contains("untagged"), "{msg}");
    }
    // integers where reals belong, and an integer order, are still numbers
    let c = parse(&edit("torque_pinion = 62.14", "torque_pinion = 62")).unwrap();
    assert_eq!(c.input().torque_pinion, 62.0);
    parse(&edit("order = \"auto\" ", "order = 8 ")).unwrap();
}
