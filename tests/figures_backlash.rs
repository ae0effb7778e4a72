//! `figures` with the backlash model (docs/figures.md): Fig. 4 with the backlash branch
//! beside the linear curves and shaded where the linear solution loses contact, and the
//! run-up/run-down figure. Checked against what they are drawn from by other routes: the
//! contact loss of the linear solution against `solve`, the branch against `continue`,
//! and the jumps of the runs against the folds of the branch (a run jumps where the
//! stable branch it is on ends, so within a speed step of a fold).

mod support;

use std::path::{Path, PathBuf};

use support::{assert_refused, bin};

const CASE: &str = "examples/cases/nasa-like-backlash.toml";
const LINEAR: &str = "examples/cases/nasa-like.toml";

/// `(panel, series, x, y)` rows of a figure CSV.
fn rows(path: &Path) -> Vec<(String, String, f64, f64)> {
    let mut r = csv::Reader::from_path(path).unwrap();
    r.records()
        .map(|rec| {
            let rec = rec.unwrap();
            (
                rec[0].to_string(),
                rec[1].to_string(),
                rec[3].parse().unwrap(),
                rec[5].parse().unwrap(),
            )
        })
        .collect()
}

fn series<'r>(
    rows: &'r [(String, String, f64, f64)],
    panel: &'r str,
    pick: impl Fn(&str) -> bool + 'r,
) -> impl Iterator<Item = (f64, f64)> + 'r {
    rows.iter()
        .filter(move |r| r.0 == panel && pick(&r.1))
        .map(|r| (r.2, r.3))
}

fn out_dir(tag: &str) -> PathBuf {
    std::env::temp_dir().join(format!("gearhbm-figbl-{tag}-{}", std::process::id()))
}

#[test]
fn bad_backlash_flags_are_refused_and_nothing_is_written() {
    // clap takes `-1e-4` after a space for a flag (its negative-number test knows no
    // exponents); `--backlash=-1e-4` reaches the check
    for (tag, v) in [
        ("zero", "--backlash=0"),
        ("negative", "--backlash=-1e-4"),
        ("negative-decimal", "--backlash=-0.0001"),
        ("inf", "--backlash=inf"),
        ("nan", "--backlash=NaN"),
    ] {
        let dir = out_dir(tag);
        let out = bin()
            .args(["figures", LINEAR, "--quiet", v, "--out"])
            .arg(&dir)
            .output()
            .unwrap();
        assert_refused(tag, &out, "--backlash");
        assert_eq!(out.status.code(), Some(1), "{tag}: exit status");
        assert!(!dir.exists(), "{tag}: wrote {}", dir.display());
    }
}

/// The largest change between neighbours of a run, as `(from rpm, to rpm, |Δ|)`.
fn jump(run: &[(f64, f64)]) -> (f64, f64, f64) {
    run.windows(2)
        .map(|w| (w[0].0, w[1].0, (w[1].1 - w[0].1).abs()))
        .fold((0.0, 0.0, 0.0), |a, b| if b.2 > a.2 { b } else { a })
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "a continuation, two runs of 40 speeds and a linear sweep: run with --release"
)]
fn backlash_figures_agree_with_solve_continue_and_the_folds() {
    let dir = out_dir("fig");
    let text = support::figures_quick(Path::new(CASE), &[], 40, &dir);
    assert!(!text.contains("skipped"), "{text}");
    for stem in ["fig4_mesh_orders", "fig_run_up_down"] {
        for ext in ["svg", "csv"] {
            let p = dir.join(format!("{stem}.{ext}"));
            let len = std::fs::metadata(&p).map(|m| m.len()).unwrap_or(0);
            assert!(len > 0, "{} missing or empty", p.display());
        }
        let svg = std::fs::read_to_string(dir.join(format!("{stem}.svg"))).unwrap();
        roxmltree::Document::parse(&svg).unwrap();
    }

    // the shaded band of Fig. 4: the linear solution's contact loss, as `solve` reports it
    let f4 = rows(&dir.join("fig4_mesh_orders.csv"));
    let lost: Vec<f64> = series(&f4, "a", |s| s.ends_with("contact loss"))
        .map(|p| p.0)
        .collect();
    let lines: Vec<f64> = series(&f4, "a", |s| s == "galerkin E, N auto")
        .map(|p| p.0)
        .collect();
    assert_eq!(lines.len(), 40);
    assert!(!lost.is_empty() && lost.len() < lines.len(), "{lost:?}");
    let kept: Vec<f64> = lines
        .iter()
        .copied()
        .filter(|x| !lost.contains(x))
        .collect();
    // the edges of the band, and one speed well inside each side
    let probes = [
        (lost[0], true),
        (lost[lost.len() / 2], true),
        (lost[lost.len() - 1], true),
        (kept[kept.len() / 2], false),
        (*kept.last().unwrap(), false),
    ];
    for (rpm, want) in probes {
        let out = bin()
            .args(["solve", LINEAR, "--format", "json", "--speed-rpm"])
            .arg(rpm.to_string())
            .output()
            .unwrap();
        assert!(out.status.success());
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(
            v["contact"]["contact_loss"].as_bool(),
            Some(want),
            "solve at {rpm} rpm"
        );
    }

    // the branch of Fig. 4 is the one `continue` computes from the first speed with
    // contact loss divided by 1.1 (docs/figures.md) to the end of the range
    let branch: Vec<(f64, f64)> = series(&f4, "a", |s| s.starts_with("backlash b_l")).collect();
    assert!(branch.len() > 20, "{} branch points", branch.len());
    let to = *lines.last().unwrap();
    let cont = bin()
        .args(["continue", CASE, "--quiet", "--from"])
        .arg((lost[0] / 1.1).to_string())
        .arg("--to")
        .arg(to.to_string())
        .output()
        .unwrap();
    assert!(cont.status.success());
    let mut r = csv::Reader::from_reader(cont.stdout.as_slice());
    let h = r.headers().unwrap().clone();
    let col = |name: &str| h.iter().position(|c| c == name).unwrap();
    let (sc, ac, fc) = (col("speed_rpm"), col("dte_amp_1"), col("fold"));
    let mut points = Vec::new();
    let mut folds = Vec::new();
    for rec in r.records() {
        let rec = rec.unwrap();
        let x: f64 = rec[sc].parse().unwrap();
        points.push((x, rec[ac].parse::<f64>().unwrap()));
        if &rec[fc] == "1" {
            folds.push(x);
        }
    }
    for (x, y) in [branch[0], branch[branch.len() / 2], *branch.last().unwrap()] {
        assert!(
            points.contains(&(x, y)),
            "({x}, {y}) of Fig. 4 not on the continued branch"
        );
    }
    assert!(folds.len() >= 2, "folds {folds:?}");

    // the runs jump where the stable branch they are on ends: within a speed step of a
    // fold (the runs are on a grid; a fold lies between the last speed on the old branch
    // and the first on the new one, and the step itself is known only to that grid)
    let runs = rows(&dir.join("fig_run_up_down.csv"));
    let up: Vec<(f64, f64)> = series(&runs, "a", |s| s == "run-up").collect();
    let down: Vec<(f64, f64)> = series(&runs, "a", |s| s == "run-down").collect();
    assert_eq!(up.len(), 40);
    assert_eq!(down.len(), 40);
    let step = up[1].0 - up[0].0;
    let (lo, hi) = (
        folds.iter().copied().fold(f64::INFINITY, f64::min),
        folds.iter().copied().fold(0.0, f64::max),
    );
    let (u0, u1, du) = jump(&up);
    let (d0, d1, dd) = jump(&down);
    eprintln!(
        "folds {folds:?}; run-up jump {u0}–{u1} rpm by {du:e} m; run-down {d1}–{d0} rpm by {dd:e} m"
    );
    // softening: the run-up jumps up at the upper fold, the run-down down at the lower one
    assert!(
        u0 - step <= hi && hi <= u1 + step,
        "run-up jump {u0}–{u1}, folds {folds:?}"
    );
    assert!(
        d1 - step <= lo && lo <= d0 + step,
        "run-down jump {d0}–{d1}, folds {folds:?}"
    );
    let up_at = |x: f64| up.iter().find(|p| p.0 == x).unwrap().1;
    assert!(up_at(u1) > up_at(u0), "the run-up jumps up");
    let down_at = |x: f64| down.iter().find(|p| p.0 == x).unwrap().1;
    assert!(down_at(d1) < down_at(d0), "the run-down jumps down");
    // between the folds the two runs are on different stable branches
    let mid = 0.5 * (lo + hi);
    let near = |run: &[(f64, f64)]| {
        run.iter()
            .min_by(|a, b| (a.0 - mid).abs().total_cmp(&(b.0 - mid).abs()))
            .unwrap()
            .1
    };
    assert!(near(&down) > 1.5 * near(&up), "hysteresis at {mid} rpm");
    std::fs::remove_dir_all(&dir).ok();
}

/// With damping enough that the linear solution keeps contact everywhere, the backlash
/// model's response is the linear one: Fig. 4 is drawn without a branch and the
/// run-up/run-down figure is listed as skipped.
#[test]
fn without_contact_loss_the_run_figure_is_skipped() {
    let text = std::fs::read_to_string(LINEAR).unwrap();
    let from = "damping_ratio = 0.05";
    assert!(text.contains(from), "test bug: {from:?} not in {LINEAR}");
    // at ζ = 0.25 the mesh resonance of nasa-like peaks at 5.9 µm of |δ₁| (14,100 rpm)
    // about a mean DTE of 12.8 µm: min d stays above 7 µm (sweep, measured)
    let case = support::write_case(
        "figures-backlash",
        "damped",
        &text.replacen(from, "damping_ratio = 0.25", 1),
    );
    let dir = out_dir("damped");
    let text = support::figures_quick(&case, &["--backlash=1e-4"], 20, &dir);
    assert!(
        text.contains(
            "skipped run-up/run-down (backlash model): the linear solution keeps contact"
        ),
        "{text}"
    );
    assert!(!dir.join("fig_run_up_down.svg").exists());
    let f4 = rows(&dir.join("fig4_mesh_orders.csv"));
    assert!(
        f4.iter()
            .all(|r| !r.1.starts_with("backlash") && !r.1.ends_with("contact loss"))
    );
    std::fs::remove_dir_all(&dir).ok();
}
