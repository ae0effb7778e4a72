//! `gearhbm resonances`: the mesh-harmonic resonances of nasa-like against the critical
//! speeds of `gearhbm modes`, the three formats, and the refusals.

mod support;

use std::path::PathBuf;

use support::{assert_refused, bin};

fn nasa() -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/cases/nasa-like.toml"
    ))
}

fn run(args: &[&str]) -> std::process::Output {
    bin()
        .arg("resonances")
        .arg(nasa())
        .args(args)
        .output()
        .unwrap()
}

fn stdout(out: &std::process::Output) -> String {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout.clone()).unwrap()
}

/// Mesh harmonics 1–4 of nasa-like resonate near the SDOF critical speeds of `modes`
/// (mode 0, `60 f_n/(n z_p)` with `f_n` of the mean stiffness), each within the bound the
/// periodic stiffness allows. Derivation: with `x = e^{−ct/2m} y` the free vibration obeys
/// `y'' + (K(τ)/m_e − (c/2m_e)²) y = 0`, so by Sturm comparison its frequency `ω_F`
/// lies between `sqrt(K_min/m_e − (c/2m_e)²)` and `sqrt(K_max/m_e − (c/2m_e)²)`, and the
/// pole's modulus `q|λ| = sqrt(ω_F² + (c/2m_e)²)` between `sqrt(K_min/m_e)` and
/// `sqrt(K_max/m_e)`: the damping moves the real part of the pole, not its modulus. The
/// speed of a resonance over its critical speed is therefore within
/// `[sqrt(K_min/k_m), sqrt(K_max/k_m)]`, widened by `ζ²` (the modal damping ratio
/// squared) because `C(τ)` is periodic as well and the substitution holds for its mean
/// only. A wrong harmonic, pole or speed conversion misses by a factor `q/(q ± 1)` or
/// more, far outside. (Measured: the four resonances lie 0.5–0.65 % below.)
#[test]
fn principal_resonances_agree_with_modes_critical_speeds() {
    let case = gearhbm_case::Case::load(nasa()).unwrap();
    let model = case.model();
    let k_m = model.mean_mesh_stiffness();
    let samples: Vec<f64> = (0..4000)
        .map(|i| model.k_total.eval(i as f64 / 4000.0))
        .collect();
    let k_min = samples.iter().copied().fold(f64::INFINITY, f64::min);
    let k_max = samples.iter().copied().fold(0.0, f64::max);
    let modes = bin()
        .arg("modes")
        .arg(nasa())
        .args(["--orders", "4"])
        .output()
        .unwrap();
    let modes: serde_json::Value = serde_json::from_str(&stdout(&modes)).unwrap();
    let json = stdout(&run(&[
        "--from", "1500", "--to", "20000", "--format", "json",
    ]));
    let rs: Vec<serde_json::Value> = serde_json::from_str(&json).unwrap();
    let crit: Vec<(f64, f64)> = modes["critical_speeds_rpm"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["mode"] == 0)
        .map(|c| {
            (
                c["order"].as_f64().unwrap(),
                c["speed_rpm"].as_f64().unwrap(),
            )
        })
        .collect();
    assert_eq!(crit.len(), 4);
    for (order, speed) in crit {
        let hits: Vec<&serde_json::Value> = rs
            .iter()
            .filter(|r| r["mesh_harmonic"].as_f64() == Some(order))
            .collect();
        assert_eq!(hits.len(), 1, "mesh harmonic {order}: {hits:?}");
        let r = hits[0];
        let zeta = r["damping_ratio"].as_f64().unwrap();
        let (lo, hi) = (
            (k_min / k_m).sqrt() * (1.0 - zeta * zeta),
            (k_max / k_m).sqrt() * (1.0 + zeta * zeta),
        );
        let ratio = r["speed_rpm"].as_f64().unwrap() / speed;
        eprintln!("order {order}: resonance / critical speed {ratio:.5}, bound [{lo:.4}, {hi:.4}]");
        assert!(
            lo <= ratio && ratio <= hi,
            "order {order}: {ratio} not in [{lo}, {hi}]"
        );
        // the natural frequency reported, harmonic × |pole| / 2π, within the same bound
        let f = r["natural_frequency_hz"].as_f64().unwrap();
        let f_n = modes["sdof_hz"].as_f64().unwrap();
        assert!(lo <= f / f_n && f / f_n <= hi, "{f} Hz vs {f_n} Hz");
    }
}

/// CSV, JSON and text carry the same resonances, in speed order.
#[test]
fn formats_agree() {
    let args = ["--from", "2000", "--to", "20000"];
    let csv = stdout(&run(&[&args[..], &["--format", "csv"]].concat()));
    let json = stdout(&run(&[&args[..], &["--format", "json"]].concat()));
    let text = stdout(&run(&args));
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("speed_rpm,mesh_harmonic,natural_frequency_hz,damping_ratio,pole_re,pole_im")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    let rs: Vec<serde_json::Value> = serde_json::from_str(&json).unwrap();
    assert_eq!(rows.len(), rs.len());
    assert!(
        rows.len() >= 7,
        "harmonics 1-7 resonate from 2000 rpm: {csv}"
    );
    // serde_json's parser is not correctly rounded (its float_roundtrip feature is off),
    // so the JSON reads back within a few ulp of the CSV's shortest round-trip numbers
    let same = |a: f64, b: &serde_json::Value| {
        (a - b.as_f64().unwrap()).abs() <= 4.0 * f64::EPSILON * a.abs()
    };
    for (row, r) in rows.iter().zip(&rs) {
        assert!(same(row[0], &r["speed_rpm"]), "{row:?} {r}");
        assert!(same(row[1], &r["mesh_harmonic"]), "{row:?} {r}");
        assert!(same(row[5], &r["pole_im"]), "{row:?} {r}");
        assert!((2000.0..=20000.0).contains(&row[0]));
    }
    assert!(rows.windows(2).all(|w| w[0][0] <= w[1][0]));
    assert!(
        text.starts_with(&format!("{} resonances", rows.len())),
        "{text}"
    );
    assert_eq!(text.lines().count(), rows.len() + 2);
}

/// Refusals name the flag, exit 1 and write nothing (no `--output` file either).
#[test]
fn refusals() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("resonances");
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("refused.csv");
    let _ = std::fs::remove_file(&out);
    let o = out.to_str().unwrap();
    for (args, needle) in [
        (vec!["--from", "5000", "--to", "2000"], "--to"),
        (vec!["--from", "-1", "--to", "2000"], "--from"),
        (vec!["--from", "1000", "--to", "inf"], "--to"),
        // harmonic 157 of the fundamental at 100 rpm: more than an order of 256 resolves
        (vec!["--from", "100", "--to", "2000"], "--from"),
        (
            vec!["--from", "1000", "--to", "2000", "--subharmonic", "0"],
            "--subharmonic",
        ),
    ] {
        let r = run(&[&args[..], &["--output", o]].concat());
        assert_refused(&format!("{args:?}"), &r, needle);
        assert_eq!(r.status.code(), Some(1), "{args:?}");
        assert!(!out.exists(), "{args:?} left {o}");
    }
    let r = run(&["--from", "1000", "--to", "2000", "--format", "xml"]);
    assert_eq!(r.status.code(), Some(2));
}
