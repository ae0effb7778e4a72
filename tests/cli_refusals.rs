//! Every refusal rule of docs/case-file.md and docs/cli.md: the command exits non-zero, names the key, and
//! writes nothing (stdout empty, no output file).

mod support;

use std::path::PathBuf;

use support::{assert_refused, bin, run};

const BASE: &str = include_str!("../examples/cases/nasa-like.toml");

fn write_case(name: &str, text: &str) -> PathBuf {
    support::write_case("refusals", name, text)
}

/// The base case with `from` replaced by `to` (which must occur).
fn edit(from: &str, to: &str) -> String {
    assert!(
        BASE.contains(from),
        "test bug: {from:?} not in the base case"
    );
    BASE.replacen(from, to, 1)
}

#[track_caller]
fn refused(name: &str, text: &str, args: &[&str], needle: &str) {
    let p = write_case(name, text);
    assert_refused(name, &run(&p, args), needle);
}

#[track_caller]
fn case_refused(name: &str, text: &str, needle: &str) {
    refused(name, text, &["solve"], needle);
}

#[test]
fn the_base_case_is_accepted() {
    let p = write_case("base", BASE);
    let out = bin()
        .args(["solve"])
        .arg(&p)
        .args(["--format", "json"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["method"], "galerkin");
    assert_eq!(v["stable"], true);
}

#[test]
fn geometry_rules() {
    // contact ratio below 1 (short teeth: about 0.49)
    case_refused(
        "sigma",
        &edit(
            "outside_radius_pinion = 0.047625\noutside_radius_gear = 0.047625",
            "outside_radius_pinion = 0.0453\noutside_radius_gear = 0.0453",
        ),
        "is below 1: contact is lost between pairs",
    );
    // tip circles that do not overlap on the line of action (the contact ratio formula
    // gives -0.29 here): named as such, not as a negative contact ratio
    case_refused(
        "no_path",
        &edit(
            "outside_radius_pinion = 0.047625\noutside_radius_gear = 0.047625",
            "outside_radius_pinion = 0.0440\noutside_radius_gear = 0.0440",
        ),
        "no path of contact: the tip circles do not overlap",
    );
    case_refused(
        "pitch",
        &edit("base_radius_gear = 0.04176934", "base_radius_gear = 0.0418"),
        "base pitches differ",
    );
    case_refused(
        "center",
        &edit("center_distance = 0.0889", "center_distance = 0.0891"),
        "pair.center_distance",
    );
    case_refused(
        "ra_le_rb",
        &edit(
            "outside_radius_gear = 0.047625",
            "outside_radius_gear = 0.0417",
        ),
        "pair.outside_radius_gear",
    );
    case_refused(
        "interference",
        &edit(
            "outside_radius_pinion = 0.047625",
            "outside_radius_pinion = 0.0600",
        ),
        "interference",
    );
    // pitch point before the start of contact: short gear addendum, long pinion addendum
    case_refused(
        "pitch_point",
        &edit(
            "outside_radius_pinion = 0.047625\noutside_radius_gear = 0.047625",
            "outside_radius_pinion = 0.048937\noutside_radius_gear = 0.044381",
        ),
        "pitch point",
    );
}

#[test]
fn positive_and_non_negative_numbers() {
    for (from, to, key) in [
        ("pinion_teeth = 28", "pinion_teeth = 0", "pair.pinion_teeth"),
        ("gear_teeth = 28", "gear_teeth = -28", "pair.gear_teeth"),
        (
            "inertia_pinion = 2.0e-4",
            "inertia_pinion = -2.0e-4",
            "pair.inertia_pinion",
        ),
        (
            "inertia_gear = 2.0e-4",
            "inertia_gear = nan",
            "pair.inertia_gear",
        ),
        ("mass_pinion = 0.6", "mass_pinion = 0.0", "pair.mass_pinion"),
        (
            "center_distance = 0.0889",
            "center_distance = -0.0889",
            "pair.center_distance",
        ),
        (
            "torque_pinion = 62.14",
            "torque_pinion = -62.14",
            "load.torque_pinion",
        ),
        (
            "torque_pinion = 62.14",
            "torque_pinion = 62.14\ntorque_gear = 0.0",
            "load.torque_gear",
        ),
        ("speed_rpm = 500.0", "speed_rpm = -500.0", "load.speed_rpm"),
        (
            "friction_coefficient = 0.04",
            "friction_coefficient = -0.04",
            "mesh.friction_coefficient",
        ),
        (
            "damping_ratio = 0.05",
            "damping_ratio = inf",
            "mesh.damping_ratio",
        ),
        (
            "stiffness_x = 4.8e7",
            "stiffness_x = 0.0",
            "bearings.stiffness_x",
        ),
        (
            "damping_ratio = 0.02",
            "damping_ratio = -0.02",
            "bearings.damping_ratio",
        ),
        (
            "k = [1.5e7, 4.0e7",
            "k = [-1.5e7, 4.0e7",
            "mesh.stiffness.k",
        ),
    ] {
        case_refused(key, &edit(from, to), key);
    }
    // an angle is echoed as given, not as its round trip through radians (59.99999999999999)
    let geometry = include_str!("../examples/cases/geometry.toml").replacen(
        "pressure_angle_deg = 20.0      #",
        "pressure_angle_deg = 60.0      #",
        1,
    );
    case_refused("angle_echo", &geometry, "degrees, got 60\n");
    // a missing table is named, not pointed at line 1 (a comment)
    case_refused(
        "no_load",
        &edit("[load]\ntorque_pinion = 62.14\nspeed_rpm = 500.0\n", ""),
        "the [load] table is missing",
    );
    // a count beyond u32 is refused by its limit, not as "not positive"
    case_refused(
        "teeth_beyond_u32",
        &edit("pinion_teeth = 28", "pinion_teeth = 4294967296"),
        "the limit is 10000",
    );
    // a speed given on the command line
    refused("speed_cli", BASE, &["solve", "--speed-rpm", "0"], "speed");
    refused(
        "sweep_from",
        BASE,
        &["sweep", "--from", "-1", "--to", "100", "--steps", "3"],
        "--from: the speed must be a positive",
    );
}

#[test]
fn unknown_keys() {
    case_refused(
        "unknown_pair",
        &edit("[pair]", "[pair]\nmodule = 3.175"),
        "module",
    );
    case_refused(
        "unknown_section",
        &format!("{BASE}\n[extra]\na = 1\n"),
        "extra",
    );
    case_refused(
        "unknown_stiffness_key",
        &edit("kind = \"profile\"", "kind = \"profile\"\ntau = [0.0]"),
        "mesh.stiffness.tau",
    );
    case_refused(
        "unknown_kind",
        &edit("kind = \"profile\"", "kind = \"fe\""),
        "mesh.stiffness.kind",
    );
    case_refused(
        "unknown_method",
        &edit("method = \"galerkin\"", "method = \"newmark\""),
        "solver.method",
    );
}

#[test]
fn tables() {
    case_refused(
        "decreasing",
        &edit("rho = [0.0, 0.1, 0.3", "rho = [0.0, 0.3, 0.1"),
        "non-decreasing",
    );
    case_refused(
        "three_times",
        &edit("rho = [0.0, 0.1, 0.3", "rho = [0.0, 0.3, 0.3").replacen("0.64, 1.0", "0.3, 1.0", 1),
        "three times",
    );
    case_refused(
        "start",
        &edit("rho = [0.0, 0.1", "rho = [0.05, 0.1"),
        "must start at rho = 0",
    );
    case_refused("short", &edit("1.54, 1.64]", "1.54, 1.6]"), "1.638");
    let table = edit(
        "kind = \"profile\"\nrho = [0.0, 0.1, 0.3, 0.64, 1.0, 1.34, 1.54, 1.64]\nk = [1.5e7, 4.0e7, 8.0e7, 9.5e7, 9.5e7, 8.0e7, 4.0e7, 1.5e7]",
        "kind = \"table\"\ntau = [0.0, 0.5]\nk0 = [1.0e8, 1.0e8]",
    );
    case_refused("columns", &table, "one column per tooth pair");
    let table = edit(
        "kind = \"profile\"\nrho = [0.0, 0.1, 0.3, 0.64, 1.0, 1.34, 1.54, 1.64]\nk = [1.5e7, 4.0e7, 8.0e7, 9.5e7, 9.5e7, 8.0e7, 4.0e7, 1.5e7]",
        "kind = \"table\"\ntau = [0.0, 0.5]\nk0 = [0.0, 0.0]\nk1 = [1.0e8, 1.0e8]",
    );
    case_refused("window", &table, "pair 0 has no positive stiffness");
    case_refused(
        "static_jump",
        &edit(
            "[bearings]",
            "[mesh.static_error]\ntau = [0.0, 0.5, 0.5]\ne = [0.0, 1.0e-6, 0.0]\n\n[bearings]",
        ),
        "continuous",
    );
    case_refused(
        "csv_missing",
        &edit(
            "rho = [0.0, 0.1, 0.3, 0.64, 1.0, 1.34, 1.54, 1.64]\nk = [1.5e7, 4.0e7, 8.0e7, 9.5e7, 9.5e7, 8.0e7, 4.0e7, 1.5e7]",
            "file = \"no-such-file.csv\"",
        ),
        "mesh.stiffness.file",
    );
}

#[test]
fn solver_rules() {
    case_refused("n0", &edit("order = \"auto\"", "order = 0"), "solver.order");
    case_refused(
        "auto_time",
        &edit("method = \"galerkin\"", "method = \"time\""),
        "solver.order",
    );
    case_refused(
        "auto_truncated",
        &edit(
            "method = \"galerkin\"",
            "method = \"galerkin\"\ncoefficients = \"truncated\"",
        ),
        "solver.order",
    );
    refused(
        "fixed_order",
        BASE,
        &["solve", "--method", "fixed", "--order", "9"],
        "built-in orders: 1, 2, 3, 4, 5, 6, 7, 8",
    );
    refused(
        "points_few",
        BASE,
        &[
            "solve",
            "--method",
            "collocation",
            "--order",
            "8",
            "--points",
            "16",
        ],
        "solver.points",
    );
    refused(
        "points_nu",
        BASE,
        &[
            "solve",
            "--method",
            "collocation",
            "--order",
            "8",
            "--points",
            "35",
            "--subharmonic",
            "2",
        ],
        "multiple of the subharmonic",
    );
    refused(
        "nu0",
        BASE,
        &["solve", "--order", "8", "--subharmonic", "0"],
        "solver.subharmonic",
    );
    refused(
        "tol",
        BASE,
        &["solve", "--tolerance", "-1"],
        "solver.tolerance",
    );
    refused(
        "max_order",
        BASE,
        &["solve", "--max-order", "8"],
        "solver.max_order",
    );
    case_refused(
        "bearings_masses",
        &edit("mass_pinion = 0.6\nmass_gear = 0.6\n", ""),
        "pair.mass_pinion",
    );
}

/// A refused sweep (here: `--method time` without an order) writes neither `--output`
/// nor the `--plot` figure and its CSV.
#[test]
fn refused_sweep_writes_no_file() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("refusals");
    std::fs::create_dir_all(&dir).unwrap();
    let p = write_case("plot", BASE);
    let out_file = dir.join("plot-out.csv");
    let plot = dir.join("plot-fig.svg");
    for f in [&out_file, &plot, &dir.join("plot-fig.csv")] {
        let _ = std::fs::remove_file(f);
    }
    let out = bin()
        .arg("sweep")
        .arg(&p)
        .args([
            "--from", "100", "--to", "200", "--steps", "2", "--method", "time",
        ])
        .arg("--plot")
        .arg(&plot)
        .arg("--output")
        .arg(&out_file)
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(out.stdout.is_empty());
    assert!(String::from_utf8_lossy(&out.stderr).contains("solver.order"));
    for f in [&out_file, &plot, &dir.join("plot-fig.csv")] {
        assert!(!f.exists(), "{} was written", f.display());
    }
}

/// Two outputs that are one file, however the paths are spelled (`./x.csv` is `x.csv`), are
/// refused before anything is written: `--output` and the plot's CSV of `sweep` and
/// `stability-map`, `--output` and the figure itself.
#[test]
fn outputs_that_are_one_file_are_refused() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("refusals-same-file");
    std::fs::create_dir_all(&dir).unwrap();
    let p = write_case("same-file", BASE);
    let run_in = |args: &[&str]| bin().current_dir(&dir).args(args).output().unwrap();
    let case = p.to_str().unwrap();
    let sweep = [
        "sweep", case, "--from", "1000", "--to", "2000", "--steps", "2",
    ];
    let map = [
        "stability-map",
        case,
        "--from",
        "3000",
        "--to",
        "4000",
        "--steps",
        "2",
        "--param",
        "damping_ratio",
        "--values",
        "0:0.1:2",
    ];
    for (name, base, extra, needle) in [
        (
            "sweep: ./ and the plot's CSV",
            &sweep[..],
            ["--output", "./s.csv", "--plot", "s.svg"],
            "--plot",
        ),
        (
            "sweep: the figure itself",
            &sweep[..],
            ["--output", "s.svg", "--plot", "./s.svg"],
            "--output",
        ),
        (
            "stability-map: ./ and the plot's CSV",
            &map[..],
            ["--output", "./m.csv", "--plot", "m.svg"],
            "--plot",
        ),
    ] {
        let mut args = base.to_vec();
        args.extend(extra);
        let out = run_in(&args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{name}: accepted");
        assert!(
            out.stdout.is_empty() && stderr.contains(needle),
            "{name}: {stderr}"
        );
    }
    for f in ["s.csv", "s.svg", "m.csv", "m.svg"] {
        assert!(!dir.join(f).exists(), "{f} was written");
    }
}

#[test]
fn modes_and_6dof_rules() {
    refused("modes_orders", BASE, &["modes", "--orders", "0"], "orders");
    refused(
        "modes_margin",
        BASE,
        &["modes", "--margin", "1.0"],
        "margin",
    );
    refused(
        "modes_margin_neg",
        BASE,
        &["modes", "--margin", "-0.1"],
        "margin",
    );
    refused(
        "6dof_method",
        BASE,
        &["solve", "--model", "6dof", "--order", "4"],
        "time",
    );
    refused(
        "6dof_bearings",
        &edit(
            "[bearings]\nstiffness_x = 4.8e7\nstiffness_y = 4.8e7\ndamping_ratio = 0.02\n",
            "",
        ),
        &[
            "solve", "--model", "6dof", "--method", "time", "--order", "4",
        ],
        "bearings",
    );
}

#[test]
fn figures_without_a_speed_names_the_key_and_offers_no_flag_it_lacks() {
    let dir = std::env::temp_dir().join(format!("gearhbm-figures-nospeed-{}", std::process::id()));
    let out = dir.to_string_lossy().into_owned();
    refused(
        "figures-nospeed",
        &edit("speed_rpm = 500.0", ""),
        &["figures", "--out", &out],
        "load.speed_rpm: figures needs [load] speed_rpm in the case file",
    );
    assert!(!dir.exists(), "figures created its output directory");
}
