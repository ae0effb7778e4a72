//! Command-line refusals of the robustness review: each names the flag the user gave
//! and the value to change, exits 1 and writes nothing.

mod support;

use support::{assert_refused, bin, run};

const CASE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/cases/nasa-like.toml");

#[track_caller]
fn refused(args: &[&str], needle: &str) {
    let case = std::path::PathBuf::from(CASE);
    let out = run(&case, args);
    assert_eq!(out.status.code(), Some(1), "{args:?}");
    assert_refused(&args.join(" "), &out, needle);
}

#[test]
fn flags_are_named_with_the_limit() {
    refused(
        &["solve", "--order", "-1"],
        "--order: must be a positive integer, got -1",
    );
    refused(
        &["solve", "--order", "9223372036854775807"],
        "--order: N = 9223372036854775807",
    );
    refused(&["solve", "--order", "5000"], "the limit is N = 2000");
    refused(
        &[
            "sweep",
            "--from",
            "500",
            "--to",
            "600",
            "--steps",
            "3",
            "--max-order",
            "1000000000",
        ],
        "--max-order",
    );
    refused(
        &["solve", "--speed-rpm", "1e300"],
        "--speed-rpm: 1e300 rpm gives a pitch-line velocity",
    );
    refused(&["kh", "--speed-rpm", "1e-300"], "--speed-rpm");
    refused(
        &["sweep", "--from", "1e300", "--to", "2e300", "--steps", "2"],
        "--from",
    );
    refused(
        &[
            "sweep",
            "--from",
            "500",
            "--to",
            "600",
            "--steps",
            "100000000000",
        ],
        "--steps: 100000000000 speeds: the limit is 10000000",
    );
    refused(
        &[
            "sweep",
            "--from",
            "500",
            "--to",
            "600",
            "--steps",
            "3",
            "--harmonics",
            "1000000000",
        ],
        "--harmonics",
    );
    refused(&["kh", "--order", "1500"], "kh prints orders up to 1000");
    refused(&["modes", "--orders", "100000000000"], "--orders");
    refused(&["solve", "--subharmonic", "1000"], "--subharmonic");
}

#[test]
fn invalid_utf8_gets_a_position() {
    let text = std::fs::read(CASE).unwrap();
    let mut bad = b"[pair]\n#".to_vec();
    bad.push(0xff);
    bad.extend_from_slice(&text);
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("robustness");
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("utf8.toml");
    std::fs::write(&p, bad).unwrap();
    let out = bin().arg("solve").arg(&p).output().unwrap();
    assert_refused(
        "utf8",
        &out,
        "invalid UTF-8 at line 2, column 2 (byte 8, 0xff)",
    );
}
