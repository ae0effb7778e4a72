//! `gearhbm attractors`: the text, the JSON, the basins CSV and the plot agree with each
//! other, the period-1 attractor is the orbit `solve --method time` reports, and bad
//! requests are refused with nothing written. (The census itself is checked against the
//! flow in gearhbm-core's `contact::shooting::census_tests`.)

mod support;

use std::path::PathBuf;

use support::{assert_refused, ok, run};

const BACKLASH: &str = "examples/cases/nasa-like-backlash.toml";
const LINEAR: &str = "examples/cases/nasa-like.toml";

fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli_attractors");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// At 19,000 rpm on a 4 × 4 grid: the JSON's attractors, their shares and the basins
/// CSV tell the same story; the period-1 orbit that keeps contact is the one the
/// shooting reference reports from the linear state (its harmonics to 1e-9 of `|δ₁|`:
/// both are Newton-converged shooting orbits, closed to about 1e-12); the text lists
/// every attractor; the plot and its data are written.
#[test]
fn attractors_json_csv_text_and_plot_agree() {
    let case = PathBuf::from(BACKLASH);
    let basins = scratch("b19_starts.csv");
    let plot = scratch("b19.svg");
    let args = [
        "attractors",
        "--speed-rpm",
        "19000",
        "--grid",
        "4",
        "--format",
        "json",
        "--basins",
        basins.to_str().unwrap(),
        "--plot",
        plot.to_str().unwrap(),
    ];
    let v: serde_json::Value = serde_json::from_str(&ok(&run(&case, &args))).unwrap();
    assert_eq!(v["starts"], 16);
    let attractors = v["attractors"].as_array().unwrap();
    assert!(!attractors.is_empty());
    let settled: u64 = attractors
        .iter()
        .map(|a| a["starts"].as_u64().unwrap())
        .sum();
    assert_eq!(
        settled + v["unsettled"].as_u64().unwrap() + v["failed"].as_u64().unwrap(),
        16
    );
    for a in attractors {
        let share = a["share"].as_f64().unwrap();
        assert!((share - a["starts"].as_f64().unwrap() / 16.0).abs() < 1e-15);
        assert_eq!(a["stable"], true);
        assert!(a["max_floquet_multiplier"].as_f64().unwrap() < 1.0);
        let period = a["period"].as_u64().unwrap() as usize;
        assert_eq!(a["state"].as_array().unwrap().len(), period);
        let c = &a["contact"];
        let sum: f64 = ["drive_fraction", "separated_fraction", "back_fraction"]
            .iter()
            .map(|k| c[k].as_f64().unwrap())
            .sum();
        assert!((sum - 1.0).abs() < 1e-12);
    }

    // the basins CSV: one row per start, each attractor counted as often as the JSON says
    let rows = std::fs::read_to_string(&basins).unwrap();
    let mut lines = rows.lines();
    assert_eq!(
        lines.next(),
        Some("delta0_m,velocity0_m_s,attractor,cycles,outcome")
    );
    let mut counts = vec![0u64; attractors.len()];
    let mut n = 0;
    for line in lines {
        n += 1;
        let f: Vec<&str> = line.split(',').collect();
        if let Ok(i) = f[2].parse::<usize>() {
            counts[i] += 1;
        }
    }
    assert_eq!(n, 16);
    let json_counts: Vec<u64> = attractors
        .iter()
        .map(|a| a["starts"].as_u64().unwrap())
        .collect();
    assert_eq!(counts, json_counts);
    assert!(std::fs::read_to_string(&plot).unwrap().starts_with("<svg"));
    assert!(plot.with_extension("csv").exists());

    // the attractor that keeps contact against solve --method time
    let keeps = attractors
        .iter()
        .find(|a| a["period"] == 1 && a["contact"]["impact"] == "none")
        .expect("the orbit that keeps contact attracts some of the 16 starts");
    let solve: serde_json::Value = serde_json::from_str(&ok(&run(
        &case,
        &[
            "solve",
            "--speed-rpm",
            "19000",
            "--method",
            "time",
            "--order",
            "8",
            "--format",
            "json",
        ],
    )))
    .unwrap();
    let amp = |v: &serde_json::Value| -> Vec<f64> {
        v["amplitude"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    let (a, b) = (amp(&keeps["dte"]), amp(&solve["dte"]));
    assert_eq!(a.len(), 8);
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() <= 1e-9 * b[0], "{a:?} against {b:?}");
    }

    let text = ok(&run(
        &case,
        &["attractors", "--speed-rpm", "19000", "--grid", "4"],
    ));
    assert!(text.contains("from 16 starts"), "{text}");
    for i in 0..attractors.len() {
        assert!(text.contains(&format!("\n{i:>3}  period")), "{text}");
    }
}

#[test]
fn attractors_refusals_write_nothing() {
    let backlash = PathBuf::from(BACKLASH);
    let plot = scratch("refused.svg");
    let basins_clash = scratch("refused.csv");
    let cases: [(&str, &PathBuf, Vec<&str>, &str); 8] = [
        ("linear", &PathBuf::from(LINEAR), vec![], "contact.model"),
        ("grid", &backlash, vec!["--grid", "1"], "--grid"),
        (
            "period",
            &backlash,
            vec!["--max-period", "9"],
            "--max-period",
        ),
        (
            "cycles",
            &backlash,
            vec!["--max-cycles", "0"],
            "--max-cycles",
        ),
        ("delta", &backlash, vec!["--delta", "2e-5:1e-5"], "--delta"),
        (
            "velocity",
            &backlash,
            vec!["--velocity", "nan:1"],
            "--velocity",
        ),
        (
            "harmonics",
            &backlash,
            vec!["--harmonics", "0"],
            "--harmonics",
        ),
        (
            "basins on the plot's CSV",
            &backlash,
            vec![
                "--plot",
                plot.to_str().unwrap(),
                "--basins",
                basins_clash.to_str().unwrap(),
            ],
            "--basins",
        ),
    ];
    for (name, case, extra, needle) in cases {
        let mut args = vec!["attractors", "--speed-rpm", "19000"];
        if !extra.contains(&"--grid") {
            args.extend(["--grid", "2"]);
        }
        args.extend(extra.iter().copied());
        let out = run(case, &args);
        assert_refused(name, &out, needle);
    }
    assert!(!plot.exists() && !basins_clash.exists());
    // the same file named twice, and a file that cannot be written: nothing is left
    let same = scratch("same.txt");
    let out = run(
        &backlash,
        &[
            "attractors",
            "--speed-rpm",
            "19000",
            "--grid",
            "2",
            "--output",
            same.to_str().unwrap(),
            "--basins",
            same.to_str().unwrap(),
        ],
    );
    assert_refused("one file twice", &out, "--basins");
    assert!(!same.exists());
    let basins = scratch("written_first.csv");
    let nowhere = scratch("no/such/dir/p.svg");
    let out = run(
        &backlash,
        &[
            "attractors",
            "--speed-rpm",
            "19000",
            "--grid",
            "2",
            "--basins",
            basins.to_str().unwrap(),
            "--plot",
            nowhere.to_str().unwrap(),
        ],
    );
    assert!(!out.status.success());
    assert!(
        !basins.exists(),
        "a failed command left {}",
        basins.display()
    );
    let out = run(&backlash, &["attractors", "--speed-rpm", "-5"]);
    assert_refused("speed", &out, "--speed-rpm");
}

/// `continue --from-attractor K` follows the branch of attractor K of the census at
/// `--from` (with `--grid` as `attractors --grid`): the period-2 orbit with back-flank
/// impacts at 19,000 rpm gives a period-2 branch whose first point is that attractor and
/// which turns back at a fold between 16,000 and 17,000 rpm (16,377.9 rpm:
/// docs/contact.md); an attractor that does not exist, or a --subharmonic that is not its
/// period, is refused with nothing written.
#[test]
fn continue_from_an_attractor() {
    let case = PathBuf::from(BACKLASH);
    let census: serde_json::Value = serde_json::from_str(&ok(&run(
        &case,
        &[
            "attractors",
            "--speed-rpm",
            "19000",
            "--grid",
            "4",
            "--format",
            "json",
        ],
    )))
    .unwrap();
    let attractors = census["attractors"].as_array().unwrap();
    let k = attractors
        .iter()
        .position(|a| a["period"] == 2 && a["contact"]["impact"] == "double-sided")
        .expect("the double-sided period-2 orbit attracts some of the 16 starts");
    let k = k.to_string();
    let base = [
        "continue", "--from", "19000", "--to", "16000", "--grid", "4", "--quiet",
    ];
    let mut args = base.to_vec();
    args.extend([
        "--from-attractor",
        &k,
        "--max-points",
        "30",
        "--format",
        "json",
    ]);
    let b: serde_json::Value = serde_json::from_str(&ok(&run(&case, &args))).unwrap();
    assert_eq!(b["subharmonic"], 2);
    let first = &b["points"][0];
    assert_eq!(first["speed_rpm"], 19000.0);
    assert_eq!(first["stable"], true);
    let fold = b["folds_rpm"][0].as_f64().unwrap();
    assert!(fold > 16_000.0 && fold < 17_000.0, "{fold}");

    let count = attractors.len().to_string();
    for (name, extra, needle) in [
        (
            "no such attractor",
            vec!["--from-attractor", count.as_str()],
            "--from-attractor",
        ),
        (
            "wrong period",
            vec!["--from-attractor", &k, "--subharmonic", "1"],
            "--subharmonic",
        ),
    ] {
        let mut args = base.to_vec();
        args.extend(extra);
        assert_refused(name, &run(&case, &args), needle);
    }
}
