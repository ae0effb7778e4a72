//! The case API: loading, writing back, changing keys, building in code.

use std::path::Path;

use gearhbm_case::{Case, CaseError, Outputs, SolverOverrides, SweepOptions};
use gearhbm_core::hbm::{Method, Variant};

fn nasa() -> Case {
    Case::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/cases/nasa-like.toml"
    ))
    .unwrap()
}

/// The TOML a case writes reads back into the same model, bearings and options.
#[test]
fn to_toml_round_trips() {
    let c = nasa();
    let back = Case::parse(&c.to_toml(), "back", Path::new(".")).unwrap();
    assert_eq!(back.model(), c.model());
    assert_eq!(back.bearings(), c.bearings());
    assert_eq!(back.options(), c.options());
    assert_eq!(back.speed_rpm(), c.speed_rpm());
}

/// `with` equals editing the file: the model built from the edited text.
#[test]
fn with_equals_editing_the_text() {
    let text = include_str!("../../examples/cases/nasa-like.toml");
    let edited = text.replacen(
        "friction_coefficient = 0.04",
        "friction_coefficient = 0.07",
        1,
    );
    let want = Case::parse(&edited, "edited", Path::new(".")).unwrap();
    let got = nasa().with("friction_coefficient", 0.07).unwrap();
    assert_eq!(got.model(), want.model());
    let got = nasa().with("mesh.friction_coefficient", 0.07).unwrap();
    assert_eq!(got.model(), want.model());
}

/// Every refusal of a changed key names the key, like the case file's.
#[test]
fn with_refusals_name_the_key() {
    let c = nasa();
    let e = c.with("damping_ratio", 0.1).unwrap_err();
    assert!(e.to_string().contains("bearings.damping_ratio"), "{e}");
    let e = c.with("friction_coefficient", -0.1).unwrap_err();
    assert_eq!(e.key(), Some("mesh.friction_coefficient"), "{e}");
    let e = c.with("no_such_key", 1.0).unwrap_err();
    assert!(e.to_string().contains("no_such_key"), "{e}");
    let e = c.with("mesh.no_such_key", 1.0).unwrap_err();
    assert!(matches!(e, CaseError::Syntax { .. }), "{e}");
    assert!(e.to_string().contains("no_such_key"), "{e}");
}

/// A refused value of a case file is named with the line and column of its key: an
/// unknown key of `[mesh.stiffness]` (checked after parsing, as it depends on the kind),
/// a value out of range; `key()` still names the key. A rule about a key that the text
/// does not write has no position to give.
#[test]
fn refusals_of_a_case_file_give_the_line_of_the_key() {
    let text = include_str!("../../examples/cases/nasa-like.toml");
    let at = |needle: &str| {
        let i = text.find(needle).unwrap();
        let line = text[..i].matches('\n').count() + 1;
        (i, line)
    };
    let (i, line) = at("k = [");
    let bad = format!("{}kk = 3\n{}", &text[..i], &text[i..]);
    let e = Case::parse(&bad, "case.toml", std::path::Path::new(".")).unwrap_err();
    assert_eq!(e.key(), Some("mesh.stiffness.kk"));
    assert_eq!(
        e.to_string(),
        format!(
            "case.toml: line {line}, column 1: mesh.stiffness.kk: unknown key for kind = \"profile\""
        )
    );
    let (i, line) = at("damping_ratio = 0.05");
    let bad = format!("{}  damping_ratio = -0.05{}", &text[..i], &text[i + 20..]);
    let e = Case::parse(&bad, "case.toml", std::path::Path::new(".")).unwrap_err();
    assert!(
        matches!(e, CaseError::InFile { line: l, column: 3, .. } if l == line),
        "{e}"
    );
    assert_eq!(e.key(), Some("mesh.damping_ratio"));
    // method "time" refuses the default order, a key this text does not write
    let (i, _) = at("order = \"auto\"");
    let end = i + text[i..].find('\n').unwrap();
    let bad = format!("{}{}", &text[..i], &text[end..]).replace("\"galerkin\"", "\"time\"");
    let e = Case::parse(&bad, "case.toml", std::path::Path::new(".")).unwrap_err();
    assert_eq!(e.key(), Some("solver.order"));
    assert!(matches!(e, CaseError::Model { .. }), "{e}");
}

/// A case built in code from the loaded input is the same case.
#[test]
fn from_input_builds_the_same_case() {
    let c = nasa();
    let b = Case::from_input(c.input(), c.bearings(), c.speed_rpm()).unwrap();
    assert_eq!(b.model(), c.model());
    assert_eq!(b.bearings(), c.bearings());
    let (x, y) = (c.solve(2000.0).unwrap(), b.solve(2000.0).unwrap());
    assert_eq!(x.solution.dte, y.solution.dte);
}

/// A stiffness table read from CSV is written back inline: the TOML alone is the case.
#[test]
fn csv_tables_are_inlined() {
    let dir = std::env::temp_dir().join(format!("gearhbm-case-csv-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("k.csv"),
        "rho,k\n0,1.5e7\n0.1,4e7\n0.3,8e7\n0.64,9.5e7\n1.0,9.5e7\n1.34,8e7\n1.54,4e7\n1.64,1.5e7\n",
    )
    .unwrap();
    let text = include_str!("../../examples/cases/nasa-like.toml");
    let i = text.find("rho = [").unwrap();
    let j = text[i..].find("[bearings]").unwrap() + i;
    let with_file = format!("{}file = \"k.csv\"\n\n{}", &text[..i], &text[j..]);
    let c = Case::parse(&with_file, "csv", &dir).unwrap();
    let toml = c.to_toml();
    assert!(!toml.contains("k.csv") && toml.contains("rho"), "{toml}");
    let back = Case::parse(&toml, "back", Path::new("/nonexistent")).unwrap();
    assert_eq!(back.model(), c.model());
    assert_eq!(c.model(), nasa().model());
    // a file with only its header, or nothing, is named, not the column it lacks
    for (csv, want) in [
        ("rho,k\n", "k.csv has a header and no rows"),
        ("", "k.csv is empty"),
    ] {
        std::fs::write(dir.join("k.csv"), csv).unwrap();
        let e = Case::parse(&with_file, "csv", &dir)
            .unwrap_err()
            .to_string();
        assert!(e.contains("mesh.stiffness.file") && e.contains(want), "{e}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// Solver overrides replace `[solver]` keys and are checked like them.
#[test]
fn solver_overrides() {
    let c = nasa()
        .with_solver(&SolverOverrides {
            method: Some(Method::Fixed),
            order: Some(gearhbm_case::OrderValue::Number(5)),
            coefficients: Some(Variant::Truncated),
            ..Default::default()
        })
        .unwrap();
    let r = c.solve(2000.0).unwrap();
    assert_eq!(r.solution.order, 5);
    assert_eq!(r.solution.method, Method::Fixed);
    let back = Case::parse(&c.to_toml(), "back", Path::new(".")).unwrap();
    assert_eq!(back.options(), c.options());
    let e = nasa()
        .with_solver(&SolverOverrides {
            tolerance: Some(0.0),
            order: Some(gearhbm_case::OrderValue::Number(8)),
            ..Default::default()
        })
        .unwrap_err();
    // a rule holds for every key given, used or not
    assert_eq!(e.key(), Some("solver.tolerance"), "{e}");
}

/// A sweep returns the responses of single solves, in order, with or without the
/// derived outputs.
#[test]
fn sweep_equals_single_solves() {
    let c = nasa()
        .with_solver(&SolverOverrides {
            order: Some(gearhbm_case::OrderValue::Number(12)),
            ..Default::default()
        })
        .unwrap();
    let speeds = [900.0, 3100.0, 1700.0];
    let all = c.sweep(&speeds, &SweepOptions::default()).unwrap();
    let dte = c
        .sweep(
            &speeds,
            &SweepOptions {
                outputs: Outputs::Dte,
                ..Default::default()
            },
        )
        .unwrap();
    for ((rpm, a), d) in speeds.iter().zip(&all).zip(&dte) {
        let one = c.solve(*rpm).unwrap();
        assert_eq!(a.solution.speed_rpm, *rpm);
        assert_eq!(a.solution.dte, one.solution.dte);
        assert_eq!(a.loads, one.loads);
        assert_eq!(a.bearings, one.bearings);
        assert_eq!(d.solution.dte, one.solution.dte);
        assert!(d.loads.is_empty() && d.bearings.is_none());
    }
    let e = c
        .sweep(&[1000.0, -5.0], &SweepOptions::default())
        .unwrap_err();
    assert!(e.to_string().contains("-5"), "{e}");
}
