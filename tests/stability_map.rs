//! `gearhbm stability-map`: CSV layout, key resolution, refusals, the figure.

mod support;

use std::path::PathBuf;
use support::{assert_refused, run};

fn nasa() -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/cases/nasa-like.toml"
    ))
}

#[test]
fn csv_rows_are_speeds_of_each_value_in_turn() {
    let out = run(
        &nasa(),
        &[
            "stability-map",
            "--from",
            "30000",
            "--to",
            "34000",
            "--steps",
            "3",
            "--param",
            "damping_ratio",
            "--values",
            "0.02:0.08:2",
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let rows: Vec<Vec<&str>> = text.lines().map(|l| l.split(',').collect()).collect();
    assert_eq!(
        rows[0],
        ["speed_rpm", "mesh.damping_ratio", "max_floquet_multiplier"]
    );
    assert_eq!(rows.len(), 1 + 6);
    let speeds: Vec<&str> = rows[1..].iter().map(|r| r[0]).collect();
    assert_eq!(
        speeds,
        [
            "30000.0", "32000.0", "34000.0", "30000.0", "32000.0", "34000.0"
        ]
    );
    assert!(rows[1..4].iter().all(|r| r[1] == "0.02"));
    assert!(rows[4..].iter().all(|r| r[1] == "0.08"));
    // 32,000 rpm lies in the principal tongue at ζ = 0.02, which ζ = 0.08 closes
    let m = |k: usize| rows[k][2].parse::<f64>().unwrap();
    assert!(m(2) > 1.0 && m(5) < 1.0, "{} {}", m(2), m(5));
}

#[test]
fn bearing_keys_and_bad_values_are_refused() {
    let base = [
        "stability-map",
        "--from",
        "30000",
        "--to",
        "34000",
        "--steps",
        "3",
    ];
    let with = |extra: &[&str]| {
        let mut v = base.to_vec();
        v.extend_from_slice(extra);
        run(&nasa(), &v)
    };
    let out = with(&["--param", "stiffness_x", "--values", "1e7:1e8:2"]);
    assert_refused(
        "bearing key",
        &out,
        "bearings.stiffness_x: not a stability-map parameter",
    );
    let out = with(&["--param", "friction_coefficient", "--values", "0:0.1:0"]);
    assert_refused("no values", &out, "--values");
    let out = with(&["--param", "friction_coefficient", "--values", "0:0.1"]);
    assert!(!out.status.success() && out.stdout.is_empty());
    let out = with(&["--param", "friction_coefficient", "--values", "-0.1:0.1:2"]);
    assert_refused("negative μ", &out, "mesh.friction_coefficient");
}

#[test]
fn plot_writes_the_figure_and_its_csv_only() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("stability_map");
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("map.svg");
    let out = run(
        &nasa(),
        &[
            "stability-map",
            "--from",
            "28000",
            "--to",
            "36000",
            "--steps",
            "9",
            "--param",
            "damping_ratio",
            "--values",
            "0:0.08:5",
            "--plot",
            svg.to_str().unwrap(),
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stdout.is_empty());
    let text = std::fs::read_to_string(&svg).unwrap();
    roxmltree::Document::parse(&text).unwrap();
    // the principal tongue is labelled and bounded
    assert!(text.contains(">2f_n<"), "no tongue label");
    let csv = std::fs::read_to_string(dir.join("map.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 45);
}
