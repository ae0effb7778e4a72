//! `[mesh.stiffness] kind = "geometry"`, `torque-sweep` and `mesh-table` end to end.

mod support;

use std::path::PathBuf;

use support::run;

const PERFECT: &str = include_str!("../examples/cases/geometry.toml");
const RELIEF: &str = include_str!("../examples/cases/geometry-relief.toml");

fn write_case(name: &str, text: &str) -> PathBuf {
    support::write_case("torque_sweep", name, text)
}

fn rows(csv: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = csv.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let data = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    (header, data)
}

fn col(header: &[String], name: &str) -> usize {
    header.iter().position(|h| h == name).unwrap()
}

/// Without relief the stiffness does not depend on the torque, so the linear model's DTE
/// scales with it exactly (to solver round-off, 1e-9) and y_p/x_p stays constant — the
/// paper's "perfect involute" curve of Fig. 11. With relief it does not.
#[test]
fn perfect_involute_scales_with_torque_relief_does_not() {
    let sweep = [
        "torque-sweep",
        "--from",
        "20",
        "--to",
        "120",
        "--steps",
        "3",
        "--order",
        "5",
    ];
    let p = write_case("perfect", PERFECT);
    let out = run(&p, &sweep);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (h, d) = rows(&String::from_utf8(out.stdout).unwrap());
    // at N = 5 the default --harmonics 8 gives the 5 harmonics there are, no padding
    assert_eq!(h[..4], ["torque_nm", "order", "dte_mean", "dte_amp_1"]);
    assert_eq!(h.len(), 3 + 5 + 5);
    assert_eq!(d.len(), 3);
    let (a1, r1) = (col(&h, "dte_amp_1"), col(&h, "yp_over_xp_1"));
    assert!((d[2][a1] / d[0][a1] - 6.0).abs() < 1e-9);
    assert!((d[2][r1] / d[0][r1] - 1.0).abs() < 1e-9);

    let p = write_case("relief", RELIEF);
    let out = run(&p, &sweep);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (h, d) = rows(&String::from_utf8(out.stdout).unwrap());
    let a1 = col(&h, "dte_amp_1");
    assert!((d[2][a1] / d[0][a1] - 6.0).abs() > 0.1);
}

#[test]
fn mesh_table_lists_stiffness_shares_and_ste() {
    let p = write_case("table", RELIEF);
    let out = run(&p, &["mesh-table", "--torque", "40"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (h, d) = rows(&String::from_utf8(out.stdout).unwrap());
    assert_eq!(h, ["tau", "k0", "k1", "share0", "share1", "ste"]);
    for r in &d {
        assert!((r[3] + r[4] - 1.0).abs() < 1e-12 && r[5] > 0.0);
    }
}

/// `[pair]` radii may be left out with kind = "geometry": the same results.
#[test]
fn pair_radii_may_be_derived() {
    let mut text = String::new();
    for l in PERFECT.lines() {
        if [
            "base_radius",
            "outside_radius",
            "center_distance",
            "pressure_angle_deg = 20.0",
        ]
        .iter()
        .any(|k| l.starts_with(k))
            && !l.contains("reference")
        {
            continue;
        }
        text.push_str(l);
        text.push('\n');
    }
    assert!(!text.contains("center_distance"));
    let a = run(
        &write_case("derived", &text),
        &["solve", "--format", "json", "--order", "4"],
    );
    let b = run(
        &write_case("given", PERFECT),
        &["solve", "--format", "json", "--order", "4"],
    );
    assert!(a.status.success(), "{}", String::from_utf8_lossy(&a.stderr));
    let va: serde_json::Value = serde_json::from_slice(&a.stdout).unwrap();
    let vb: serde_json::Value = serde_json::from_slice(&b.stdout).unwrap();
    let (x, y) = (
        va["dte"]["amplitude"][0].as_f64().unwrap(),
        vb["dte"]["amplitude"][0].as_f64().unwrap(),
    );
    assert!((x / y - 1.0).abs() < 1e-6);
}

#[track_caller]
fn refused(name: &str, text: &str, args: &[&str], needle: &str) {
    let p = write_case(name, text);
    let out_file = p.with_extension("csv");
    let _ = std::fs::remove_file(&out_file);
    let mut a: Vec<&str> = args.to_vec();
    let of = out_file.to_string_lossy().to_string();
    if a[0] == "torque-sweep" {
        a.extend(["--output", &of]);
    }
    let out = run(&p, &a);
    support::assert_refused(name, &out, needle);
    assert!(!out_file.exists(), "{name}: wrote the output file");
}

#[test]
fn refusals_name_the_key_and_write_nothing() {
    let sweep = [
        "torque-sweep",
        "--from",
        "20",
        "--to",
        "120",
        "--steps",
        "3",
    ];
    refused(
        "inconsistent",
        &PERFECT.replacen(
            "base_radius_pinion = 0.04176934",
            "base_radius_pinion = 0.0418",
            1,
        ),
        &sweep,
        "pair.base_radius_pinion",
    );
    refused(
        "unknown",
        &PERFECT.replacen("poisson_ratio = 0.3", "poisson_ratio = 0.3\nyoung = 1", 1),
        &sweep,
        "mesh.stiffness.young",
    );
    refused(
        "no_bore",
        &PERFECT.replacen("bore_radius_gear = 0.0175", "", 1),
        &sweep,
        "mesh.stiffness.bore_radius_gear",
    );
    refused(
        "both_starts",
        &RELIEF.replacen(
            "start_roll_deg = 23.18",
            "start_roll_deg = 23.18\nstart_diameter = 0.09",
            1,
        ),
        &sweep,
        "relief_pinion.start_diameter",
    );
    refused(
        "relief_too_high",
        &RELIEF.replacen("start_roll_deg = 23.18", "start_roll_deg = 60", 1),
        &sweep,
        "relief_pinion.start_roll_deg",
    );
    refused(
        "negative",
        PERFECT,
        &["torque-sweep", "--from", "-5", "--to", "10", "--steps", "2"],
        "--from",
    );
    refused(
        "zero_steps",
        PERFECT,
        &["torque-sweep", "--from", "5", "--to", "10", "--steps", "0"],
        "--steps",
    );
    refused(
        "one_step",
        PERFECT,
        &["torque-sweep", "--from", "5", "--to", "10", "--steps", "1"],
        "1 gives one value",
    );
    refused(
        "not_geometry",
        include_str!("../examples/cases/nasa-like.toml"),
        &sweep,
        "kind = \"geometry\"",
    );
}
