//! What the commands print: bounded CSV columns, the order and estimate per row, one
//! number format, `--output` streamed, `--plot` alone, exit codes.

mod support;

use std::path::{Path, PathBuf};

use support::{bin, run};

const CASE: &str = "examples/cases/nasa-like.toml";

fn case() -> PathBuf {
    PathBuf::from(CASE)
}

fn stdout(out: &std::process::Output) -> String {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout.clone()).unwrap()
}

fn header_and_rows(csv: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_reader(csv.as_bytes());
    let h = r.headers().unwrap().iter().map(str::to_string).collect();
    let rows = r
        .records()
        .map(|x| x.unwrap().iter().map(str::to_string).collect())
        .collect();
    (h, rows)
}

fn count(h: &[String], prefix: &str) -> usize {
    h.iter().filter(|c| c.starts_with(prefix)).count()
}

/// The automatic order goes up to N = 128 at 300 rpm, yet the CSV has `--harmonics`
/// columns (8 by default: 8 DTE, 16 x_p, 24 y_p), with the order and the estimate per row.
#[test]
fn sweep_columns_are_bounded() {
    let text = stdout(&run(
        &case(),
        &["sweep", "--from", "300", "--to", "3000", "--steps", "3"],
    ));
    let (h, rows) = header_and_rows(&text);
    assert_eq!(
        h[..6],
        [
            "speed_rpm",
            "mesh_hz",
            "order",
            "error_estimate",
            "dte_mean",
            "dte_amp_1"
        ]
    );
    assert_eq!(count(&h, "dte_amp_"), 8);
    assert_eq!(count(&h, "xp_amp_"), 16);
    assert_eq!(count(&h, "yp_amp_"), 24);
    for r in &rows {
        assert_eq!(r.len(), h.len());
        let n: usize = r[2].parse().unwrap();
        assert!(n >= 8, "order {n}");
        let est: f64 = r[3].parse().unwrap();
        assert!(est > 0.0 && est < 1e-4, "estimate {est}");
        for cell in &r[4..] {
            let v: f64 = cell.parse().unwrap();
            assert!(v.is_finite());
        }
    }
    assert!(
        rows[0][2].parse::<usize>().unwrap() > 8,
        "300 rpm needs a high order"
    );

    // an explicit order: no estimate, and never more harmonics than it has
    let text = stdout(&run(
        &case(),
        &[
            "sweep",
            "--from",
            "1000",
            "--to",
            "2000",
            "--steps",
            "2",
            "--order",
            "5",
            "--harmonics",
            "12",
        ],
    ));
    let (h, rows) = header_and_rows(&text);
    assert_eq!(count(&h, "dte_amp_"), 5);
    assert_eq!(count(&h, "xp_amp_"), 10);
    assert!(rows.iter().all(|r| r[2] == "5" && r[3].is_empty()));
    let text = stdout(&run(
        &case(),
        &[
            "sweep",
            "--from",
            "1000",
            "--to",
            "2000",
            "--steps",
            "2",
            "--harmonics",
            "3",
        ],
    ));
    let (h, _) = header_and_rows(&text);
    assert_eq!(
        (
            count(&h, "dte_amp_"),
            count(&h, "xp_amp_"),
            count(&h, "yp_amp_")
        ),
        (3, 6, 9)
    );
}

/// `mesh_hz` is `z_p n / 60` as written from the speed, and numbers round-trip.
#[test]
fn mesh_frequency_without_noise() {
    let text = stdout(&run(
        &case(),
        &[
            "sweep", "--from", "500", "--to", "700", "--steps", "3", "--order", "4",
        ],
    ));
    let (_, rows) = header_and_rows(&text);
    let mesh: Vec<&str> = rows.iter().map(|r| r[1].as_str()).collect();
    let want: Vec<String> = [500.0_f64, 600.0, 700.0]
        .iter()
        .map(|n| format!("{:?}", 28.0 * n / 60.0))
        .collect();
    assert_eq!(mesh, want);
    assert_eq!(mesh[1], "280.0");
}

/// An automatic order that stops at its maximum says so, and what to do: at 500 rpm
/// nasa-like needs N = 64, more than `--max-order 16` allows.
#[test]
fn an_unconverged_order_says_what_to_do() {
    let text = stdout(&run(
        &case(),
        &["solve", "--speed-rpm", "500", "--max-order", "16"],
    ));
    assert!(
        text.contains(
            "NOT converged at the maximum order: raise --max-order, or use --method time"
        ),
        "{text}"
    );
    let converged = stdout(&run(&case(), &["solve", "--speed-rpm", "500"]));
    assert!(converged.contains("(converged)"), "{converged}");
}

/// `--output` gets what stdout would, and stdout nothing; a refused run leaves no file,
/// not even a partial one.
#[test]
fn output_file_is_complete_or_absent() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli_output");
    std::fs::create_dir_all(&dir).unwrap();
    let args = [
        "sweep", "--from", "800", "--to", "1600", "--steps", "4", "--order", "8",
    ];
    let want = stdout(&run(&case(), &args));
    let file = dir.join("sweep.csv");
    let _ = std::fs::remove_file(&file);
    let out = bin()
        .args(["sweep", CASE])
        .args(&args[1..])
        .arg("--output")
        .arg(&file)
        .output()
        .unwrap();
    assert!(out.status.success() && out.stdout.is_empty());
    assert_eq!(std::fs::read_to_string(&file).unwrap(), want);

    let bad = dir.join("refused.csv");
    let out = bin()
        .args([
            "sweep", CASE, "--from", "800", "--to", "1600", "--steps", "4",
        ])
        .args(["--method", "time"])
        .arg("--output")
        .arg(&bad)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(!bad.exists());
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".partial-"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

/// Refusals exit with 1 and name the key or flag; usage errors with 2.
#[test]
fn exit_codes() {
    let out = run(&case(), &["solve", "--order", "-1"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("solver.order"));
    let out = run(&case(), &["solve", "--method", "bogus"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    let out = run(&case(), &["solve", "--order", "five"]);
    assert_eq!(out.status.code(), Some(2));
    let out = bin().args(["sweep", "--help"]).output().unwrap();
    let help = String::from_utf8_lossy(&out.stdout);
    assert!(help.contains("Exit status"), "{help}");
    assert!(help.contains("overrides [solver]"), "{help}");
    assert!(
        help.contains("default: [solver] order, else auto"),
        "{help}"
    );
}

/// `torque-sweep` writes `torque_nm` and the order, and an absent ratio as an empty cell.
#[test]
fn torque_sweep_columns() {
    let text = stdout(&run(
        &PathBuf::from("examples/cases/geometry.toml"),
        &[
            "torque-sweep",
            "--from",
            "30",
            "--to",
            "60",
            "--steps",
            "2",
            "--order",
            "6",
            "--harmonics",
            "4",
        ],
    ));
    let (h, rows) = header_and_rows(&text);
    assert_eq!(h[..3], ["torque_nm", "order", "dte_mean"]);
    assert_eq!(count(&h, "dte_amp_"), 4);
    assert_eq!(count(&h, "yp_over_xp_"), 4);
    assert_eq!(rows[0][0], "30.0");
}

/// An `--output` that cannot be written leaves none of the command's other files (its
/// `--plot` figure and the figure's CSV): each command writes them all or none.
#[test]
fn an_unwritable_output_leaves_no_plot_behind() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli_output_unwritable");
    std::fs::create_dir_all(&dir).unwrap();
    let unwritable = dir.join("no-such-dir").join("o.csv");
    let cases = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/cases");
    let runs: [(&str, &str, &[&str]); 3] = [
        (
            "torque-sweep",
            "geometry.toml",
            &["--from", "10", "--to", "20", "--steps", "2"],
        ),
        (
            "continue",
            "nasa-like-backlash.toml",
            &["--from", "8000", "--to", "9000"],
        ),
        (
            "stability-map",
            "nasa-like.toml",
            &[
                "--from",
                "1000",
                "--to",
                "2000",
                "--steps",
                "3",
                "--param",
                "damping_ratio",
                "--values",
                "0:0.1:2",
            ],
        ),
    ];
    for (command, case, args) in runs {
        let plot = dir.join(format!("{command}.svg"));
        let beside = dir.join(format!("{command}.csv"));
        let _ = std::fs::remove_file(&plot);
        let _ = std::fs::remove_file(&beside);
        let out = bin()
            .arg(command)
            .arg(cases.join(case))
            .args(args)
            .arg("--output")
            .arg(&unwritable)
            .arg("--plot")
            .arg(&plot)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1), "{command}");
        assert!(out.stdout.is_empty(), "{command}");
        assert!(
            !plot.exists() && !beside.exists(),
            "{command} left its plot"
        );
    }
}
