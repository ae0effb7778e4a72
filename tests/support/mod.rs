//! What the command-line tests share: the binary and case files written for a test.
#![allow(dead_code)] // each test binary uses a part

use std::path::PathBuf;
use std::process::{Command, Output};

/// The `gearhbm` binary of this build.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gearhbm"))
}

/// Writes `text` as `<group>/<name>.toml` under the test scratch directory and returns
/// its path.
pub fn write_case(group: &str, name: &str, text: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(group);
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(format!("{name}.toml"));
    std::fs::write(&p, text).unwrap();
    p
}

/// Runs `gearhbm <args[0]> <case> <args[1..]>`.
pub fn run(case: &PathBuf, args: &[&str]) -> Output {
    bin()
        .arg(args[0])
        .arg(case)
        .args(&args[1..])
        .output()
        .unwrap()
}

/// The stdout of a command that must have succeeded (its stderr in the failure message).
#[track_caller]
pub fn ok(out: &Output) -> String {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout.clone()).unwrap()
}

/// Asserts that the command was refused: non-zero exit, nothing on stdout, and a
/// message on stderr that contains `needle`.
#[track_caller]
pub fn assert_refused(name: &str, out: &Output, needle: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{name}: accepted; stderr {stderr}");
    assert!(out.stdout.is_empty(), "{name}: wrote to stdout");
    assert!(
        stderr.contains(needle),
        "{name}: message {stderr:?} does not contain {needle:?}"
    );
}

/// Runs `gearhbm figures <case> <extra…> --steps <steps>` with the fewest time-history and
/// 6DOF steps, quietly, into `dir`; asserts success and returns stdout (the list of
/// figures written and skipped).
#[track_caller]
pub fn figures_quick(
    case: &std::path::Path,
    extra: &[&str],
    steps: u32,
    dir: &std::path::Path,
) -> String {
    let out = bin()
        .arg("figures")
        .arg(case)
        .args(extra)
        .args(["--steps", &steps.to_string()])
        .args([
            "--time-steps",
            "2",
            "--sixdof-steps",
            "2",
            "--quiet",
            "--out",
        ])
        .arg(dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stderr.is_empty(), "no progress bar with --quiet");
    String::from_utf8_lossy(&out.stdout).into_owned()
}
