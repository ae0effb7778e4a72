//! The contact model on the command line: the `contact` object and text warning of
//! `solve`, the contact columns of `sweep`, and `continue` (CSV, JSON, plot, refusals).

mod support;

use std::path::PathBuf;

use support::{assert_refused, ok, run};

const LINEAR: &str = "examples/cases/nasa-like.toml";
const BACKLASH: &str = "examples/cases/nasa-like-backlash.toml";

fn json(args: &[&str], case: &str) -> serde_json::Value {
    serde_json::from_str(&ok(&run(&PathBuf::from(case), args))).unwrap()
}

/// The linear result says where it does not hold, in JSON and in the text.
#[test]
fn solve_reports_contact() {
    let v = json(
        &["solve", "--speed-rpm", "15500", "--format", "json"],
        LINEAR,
    );
    let c = &v["contact"];
    assert_eq!(c["model"], "linear");
    assert_eq!(c["contact_loss"], true);
    assert!(c["min_deflection"].as_f64().unwrap() < 0.0);
    assert_eq!(c["impact"], "single-sided");
    let text = ok(&run(
        &PathBuf::from(LINEAR),
        &["solve", "--speed-rpm", "15500"],
    ));
    assert!(text.contains("the linear model does not hold"), "{text}");
    let text = ok(&run(
        &PathBuf::from(LINEAR),
        &["solve", "--speed-rpm", "5000"],
    ));
    assert!(!text.contains("does not hold"), "{text}");

    let v = json(
        &["solve", "--speed-rpm", "15500", "--format", "json"],
        BACKLASH,
    );
    let c = &v["contact"];
    assert_eq!(c["model"], "backlash");
    assert!(c["separated_fraction"].as_f64().unwrap() > 0.05);
    let sum = ["drive_fraction", "separated_fraction", "back_fraction"]
        .iter()
        .map(|k| c[k].as_f64().unwrap())
        .sum::<f64>();
    assert!((sum - 1.0).abs() < 1e-12);
}

/// `sweep` ends its rows with `min_deflection,contact_loss` (linear) or the three
/// fractions (backlash), before the multiplier.
#[test]
fn sweep_contact_columns() {
    let args = [
        "sweep", "--from", "13000", "--to", "16000", "--steps", "4", "--order", "16",
    ];
    let text = ok(&run(&PathBuf::from(LINEAR), &args));
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        header[header.len() - 2..],
        ["min_deflection", "contact_loss"]
    );
    let flags: Vec<String> = lines
        .map(|l| l.rsplit(',').next().unwrap().to_string())
        .collect();
    assert_eq!(flags, ["0", "1", "1", "1"]);
    let text = ok(&run(&PathBuf::from(BACKLASH), &args));
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    assert_eq!(
        header[header.len() - 4..],
        [
            "min_deflection",
            "drive_fraction",
            "separated_fraction",
            "back_fraction"
        ]
    );
}

/// `continue` follows the branch through both folds: CSV columns, the fold flags, the
/// JSON summary, and the same folds from the shooting reference to 1e-3.
#[test]
fn continue_through_the_folds() {
    let case = PathBuf::from(BACKLASH);
    let args = [
        "continue",
        "--from",
        "12000",
        "--to",
        "19000",
        "--order",
        "16",
        "--harmonics",
        "4",
    ];
    let text = ok(&run(&case, &args));
    let mut r = csv::Reader::from_reader(text.as_bytes());
    let h: Vec<String> = r.headers().unwrap().iter().map(str::to_string).collect();
    assert_eq!(
        h,
        [
            "point",
            "speed_rpm",
            "mesh_hz",
            "stable",
            "max_floquet_multiplier",
            "fold",
            "dte_mean",
            "dte_amp_1",
            "dte_amp_2",
            "dte_amp_3",
            "dte_amp_4",
            "min_deflection",
            "drive_fraction",
            "separated_fraction",
            "back_fraction"
        ]
    );
    let rows: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
    assert!(rows.len() >= 200, "{} points", rows.len());
    let folds: Vec<f64> = rows
        .iter()
        .filter(|r| &r[5] == "1")
        .map(|r| r[1].parse().unwrap())
        .collect();
    assert_eq!(folds.len(), 2, "{folds:?}");
    let v = json(&[&args[..], &["--format", "json"]].concat(), BACKLASH);
    let hbm: Vec<f64> = v["folds_rpm"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(hbm.len(), 2);
    assert_eq!(v["complete"], true);
    assert_eq!(v["end"], "reached");
    // a given order: every point at it, no estimates (those come with the automatic order)
    for p in v["points"].as_array().unwrap() {
        assert_eq!(p["order"], 16);
        assert!(p["error_estimate"].is_null());
    }
    let t = json(
        &[
            "continue", "--from", "12000", "--to", "19000", "--method", "time", "--order", "8",
            "--format", "json",
        ],
        BACKLASH,
    );
    let time: Vec<f64> = t["folds_rpm"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    for (a, b) in hbm.iter().zip(&time) {
        assert!((a - b).abs() <= 1e-3 * b, "{a} vs {b}");
    }
}

/// `continue --plot` alone writes the figure and its CSV and nothing to stdout.
#[test]
fn continue_plot() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli_contact");
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("branch.svg");
    let out = support::bin()
        .args([
            "continue", BACKLASH, "--from", "12000", "--to", "19000", "--order", "16",
        ])
        .arg("--plot")
        .arg(&svg)
        .output()
        .unwrap();
    assert!(out.status.success() && out.stdout.is_empty());
    let text = std::fs::read_to_string(&svg).unwrap();
    roxmltree::Document::parse(&text).expect("well-formed SVG");
    let labels = text
        .split("fold ")
        .skip(1)
        .filter(|t| t.starts_with(|c: char| c.is_ascii_digit()))
        .count();
    assert_eq!(labels, 2, "two fold marks");
    let csv = std::fs::read_to_string(dir.join("branch.csv")).unwrap();
    for series in ["linear model", "backlash, stable", "backlash, unstable"] {
        assert!(csv.contains(series), "{series}");
    }
}

#[test]
fn continue_refusals() {
    let linear = PathBuf::from(LINEAR);
    assert_refused(
        "linear",
        &run(&linear, &["continue", "--from", "12000", "--to", "19000"]),
        "contact.model",
    );
    let case = PathBuf::from(BACKLASH);
    assert_refused(
        "same speed",
        &run(&case, &["continue", "--from", "12000", "--to", "12000"]),
        "--to",
    );
    assert_refused(
        "fixed",
        &run(
            &case,
            &[
                "continue", "--from", "12000", "--to", "13000", "--method", "fixed", "--order", "5",
            ],
        ),
        "solver.method",
    );
    assert_refused(
        "time auto",
        &run(
            &case,
            &[
                "continue", "--from", "12000", "--to", "13000", "--method", "time",
            ],
        ),
        "solver.order",
    );
}

/// A branch stopped by `--max-points` is written as it is, says why in the JSON and warns
/// on stderr, for both methods; a limit below 2 is refused.
#[test]
fn continue_point_limit() {
    let case = PathBuf::from(BACKLASH);
    for method in [
        &["--order", "16"][..],
        &["--method", "time", "--order", "4"],
    ] {
        let args = [
            &[
                "continue",
                "--from",
                "12000",
                "--to",
                "19000",
                "--max-points",
                "5",
            ][..],
            method,
            &["--format", "json"],
        ]
        .concat();
        let out = run(&case, &args);
        let v: serde_json::Value = serde_json::from_str(&ok(&out)).unwrap();
        assert_eq!(v["points"].as_array().unwrap().len(), 5, "{method:?}");
        assert_eq!(v["complete"], false);
        assert_eq!(v["end"], "point_limit");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            stderr.contains("warning: the branch did not reach 19000 rpm")
                && stderr.contains("--max-points"),
            "{method:?}: {stderr}"
        );
    }
    let out = run(
        &case,
        &[
            "continue", "--from", "12000", "--to", "19000", "--order", "16",
        ],
    );
    assert!(!String::from_utf8_lossy(&out.stderr).contains("warning"));
    for bad in ["1", "-3"] {
        assert_refused(
            bad,
            &run(
                &case,
                &[
                    "continue",
                    "--from",
                    "12000",
                    "--to",
                    "19000",
                    "--max-points",
                    bad,
                ],
            ),
            "--max-points",
        );
    }
}

/// Where the motion settles on no orbit of the mesh period (tests/data/unsettled-pair.toml
/// at 15,630.1 rpm: no period-1 orbit is stable, and the transient from the linear state
/// reaches none), the shooting reference still reports the periodic solution, unstable,
/// as the harmonic balance does (INTERFACE: every method reports it): Newton from the
/// harmonic balance's solution. Both give the same orbit: mesh orders 1–4 within 1e-4 of
/// `|δ₁|` (the automatic order's tolerance), the largest multiplier within 1e-3 of each
/// other (the harmonic balance's multipliers come from its own truncated orbit; an
/// independent integrator found 3.22).
#[test]
fn the_reference_reports_an_unstable_orbit_where_nothing_settles() {
    let case = "tests/data/unsettled-pair.toml";
    let speed = ["solve", "--speed-rpm", "15630.1", "--format", "json"];
    let time = json(
        &[&speed[..], &["--method", "time", "--order", "16"]].concat(),
        case,
    );
    let hbm = json(&speed, case);
    let cplx = |v: &serde_json::Value, q: usize| {
        let d = &v["dte"];
        (d["cos"][q].as_f64().unwrap(), d["sin"][q].as_f64().unwrap())
    };
    let d1 = time["dte"]["amplitude"][0].as_f64().unwrap();
    for q in 0..4 {
        let (a, b) = (cplx(&time, q), cplx(&hbm, q));
        let err = (a.0 - b.0).hypot(a.1 - b.1);
        assert!(err < 1e-4 * d1, "order {}: {err:e} of {d1:e}", q + 1);
    }
    for v in [&time, &hbm] {
        assert_eq!(v["stable"], false);
    }
    let mu = |v: &serde_json::Value| v["max_floquet_multiplier"].as_f64().unwrap();
    assert!(mu(&time) > 3.0, "{}", mu(&time));
    assert!(
        (mu(&time) / mu(&hbm) - 1.0).abs() < 1e-3,
        "{} {}",
        mu(&time),
        mu(&hbm)
    );
}

/// Where the backlash orbit keeps contact (nasa-like-backlash at 500 rpm) it is the
/// linear orbit, and the time reference's loads and bearing motion, integrated on its
/// own orbit by the event-located integrator, are the linear reference's (within 1e-12
/// of the largest harmonic: two integrators of the same orbit, each to about 1e-13).
/// Formed from the 16 harmonics of `δ` instead, `x_p` was off by 14 % of its largest
/// harmonic (docs/model.md).
#[test]
fn the_backlash_references_loads_where_contact_is_kept_are_the_linear_ones() {
    let args = [
        "solve",
        "--speed-rpm",
        "500",
        "--method",
        "time",
        "--order",
        "16",
        "--format",
        "json",
    ];
    let (b, l) = (json(&args, BACKLASH), json(&args, LINEAR));
    assert!(b["contact"]["min_deflection"].as_f64().unwrap() > 0.0);
    let values = |v: &serde_json::Value| -> Vec<f64> {
        let mut out = Vec::new();
        for key in ["cos", "sin"] {
            out.extend(
                v[key]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap()),
            );
        }
        out
    };
    for (key, pairs) in [
        ("mesh_load", true),
        ("friction_force", true),
        ("xp", false),
        ("yp", false),
    ] {
        let (bs, ls) = if pairs {
            (b[key][0].clone(), l[key][0].clone())
        } else {
            (b[key].clone(), l[key].clone())
        };
        let (bv, lv) = (values(&bs), values(&ls));
        assert_eq!(bv.len(), lv.len(), "{key}");
        let scale = lv.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (x, y) in bv.iter().zip(&lv) {
            assert!((x - y).abs() <= 1e-12 * scale, "{key}: {x:e} vs {y:e}");
        }
    }
}
