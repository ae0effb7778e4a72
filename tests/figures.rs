//! The plot commands: well-formed SVG with the expected series, and CSV beside each
//! figure equal to what the solver returns. Few speeds, so it stays fast.

mod support;

use std::path::Path;

use support::bin;

use gearhbm::case::Case;
use gearhbm::core::hbm::{Method, SolverOptions, Variant};
use gearhbm::core::solver::{Solver, speed_grid};
use gearhbm::plot::{self, fig3, fig4, style::Scale};

const CASE: &str = "examples/cases/nasa-like.toml";

/// `(panel, series, x, y)` rows of a figure CSV.
fn parse_rows(csv_text: &str) -> Vec<(String, String, f64, f64)> {
    let mut r = csv::Reader::from_reader(csv_text.as_bytes());
    assert_eq!(
        r.headers().unwrap().iter().collect::<Vec<_>>(),
        ["panel", "series", "x_quantity", "x", "y_quantity", "y"]
    );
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

fn series(rows: &[(String, String, f64, f64)], panel: &str, name: &str) -> Vec<(f64, f64)> {
    rows.iter()
        .filter(|r| r.0 == panel && r.1 == name)
        .map(|r| (r.2, r.3))
        .collect()
}

/// Polylines of the SVG drawn in `color` (`#RRGGBB`), with their point counts.
fn polylines(doc: &roxmltree::Document<'_>, color: &str) -> Vec<usize> {
    doc.descendants()
        .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke") == Some(color))
        .map(|n| {
            n.attribute("points")
                .unwrap_or("")
                .split_whitespace()
                .count()
        })
        .collect()
}

#[test]
fn sweep_plot_svg_and_csv_match_the_solver() {
    let dir = std::env::temp_dir().join(format!("gearhbm-sweep-plot-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg_path = dir.join("s.svg");
    let out = bin()
        .args([
            "sweep", CASE, "--from", "1000", "--to", "9000", "--steps", "5",
        ])
        .args(["--order", "8", "--plot"])
        .arg(&svg_path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let svg = std::fs::read_to_string(&svg_path).unwrap();
    let doc = roxmltree::Document::parse(&svg).expect("well-formed SVG");
    // one polyline per mesh order (plus its legend line), 5 points each
    for color in ["#1F5FB4", "#D62728", "#2C8C2C", "#E0700A"] {
        let p = polylines(&doc, color);
        assert_eq!(p.len(), 2, "{color}: {p:?}");
        assert!(p.contains(&5), "{color}: {p:?}");
    }
    let texts: Vec<String> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text().map(str::to_string))
        .collect();
    assert!(texts.iter().any(|t| t.contains("mesh frequency (Hz)")));
    assert!(texts.iter().any(|t| t.contains("(µm)")));
    assert!(
        texts.iter().any(|t| t.contains("2×: 7905")),
        "critical speed mark {texts:?}"
    );
    // with [bearings] the line-of-action modes are marked too, unlabelled, and named
    // in the subtitle (modes of nasa-like: 1301.0, 1423.5, 8072.6 Hz)
    assert!(
        texts
            .iter()
            .any(|t| t.contains("bearing modes 1301, 1424, 8073 Hz")),
        "coupled mode mark {texts:?}"
    );

    let csv_text = std::fs::read_to_string(dir.join("s.csv")).unwrap();
    let rows = parse_rows(&csv_text);
    let c = Case::load(Path::new(CASE)).unwrap();
    let solver = Solver::new(
        c.model(),
        SolverOptions::given(Method::Galerkin, 8, Variant::Exact),
    )
    .unwrap();
    for n in 1..=4 {
        let s = series(&rows, "a", &format!("mesh order {n}"));
        assert_eq!(s.len(), 5);
        for ((rpm, amp), want) in s.iter().zip(speed_grid(1000.0, 9000.0, 5)) {
            assert_eq!(*rpm, want);
            let sol = solver.solve(want).unwrap();
            assert!((amp - sol.dte.amplitude(n)).abs() <= 1e-12 * amp.abs().max(1e-30));
        }
    }
    // the resonances from the poles inside the swept speeds, each on the curve of its
    // mesh harmonic (1-4 drawn here) or on the largest drawn amplitude, labelled q×
    let marked = series(&rows, "a", "resonances (poles), q×");
    let want: Vec<_> = c
        .resonances(1000.0, 9000.0)
        .unwrap()
        .into_iter()
        .filter(|r| r.mesh_harmonic >= 1.0)
        .collect();
    assert_eq!(marked.len(), want.len(), "{marked:?} {want:?}");
    assert!(want.iter().any(|r| r.mesh_harmonic == 2.0));
    for ((rpm, amp), r) in marked.iter().zip(&want) {
        assert_eq!(*rpm, r.speed_rpm);
        assert!(*amp > 0.0);
    }
    assert!(texts.iter().any(|t| t == "2×"), "resonance label {texts:?}");
    // without --output the figure and its CSV are the output: nothing on stdout, the
    // files named on stderr
    assert!(
        out.stdout.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("s.svg"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn sweep_plot_png_and_log_linear_switch() {
    let c = Case::load(Path::new(CASE)).unwrap();
    let solver = Solver::new(
        c.model(),
        SolverOptions::given(Method::Galerkin, 8, Variant::Exact),
    )
    .unwrap();
    let sols: Vec<_> = speed_grid(1000.0, 3000.0, 3)
        .into_iter()
        .map(|r| solver.solve(r).unwrap())
        .collect();
    for scale in [Scale::Log, Scale::Linear] {
        let f = plot::sweep::figure_of(
            "x",
            "nasa-like",
            "galerkin E, N = 8",
            c.model(),
            c.bearings(),
            &sols,
            &c.resonances(1000.0, 3000.0).unwrap(),
            scale,
        )
        .unwrap();
        roxmltree::Document::parse(&f.svg).unwrap();
        let png = plot::png::render(&f.svg).unwrap();
        assert_eq!(&png[1..4], b"PNG");
    }
}

#[test]
fn sweep_plot_refuses_and_writes_nothing() {
    let dir = std::env::temp_dir().join(format!("gearhbm-sweep-refuse-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = bin()
        .args([
            "sweep", CASE, "--from", "1000", "--to", "2000", "--steps", "2", "--log", "--linear",
            "--plot",
        ])
        .arg(dir.join("a.svg"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    let out = bin()
        .args([
            "sweep", CASE, "--from", "1000", "--to", "2000", "--steps", "2", "--plot",
        ])
        .arg(dir.join("a.svg"))
        .arg("--output")
        .arg(dir.join("a.csv"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(out.stdout.is_empty());
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn figure3_csv_is_the_solver_output() {
    let c = Case::load(Path::new(CASE)).unwrap();
    let default = *c.options();
    let d = fig3::compute(c.model(), &default, 500.0).unwrap();
    let f = fig3::figure3("nasa-like", &d).unwrap();
    let doc = roxmltree::Document::parse(&f.svg).unwrap();
    // (a): four time histories, each with its legend line
    for color in ["#1F5FB4", "#202020", "#D62728", "#2C8C2C"] {
        assert_eq!(polylines(&doc, color).len(), 2, "{color}");
    }
    // dashed styles reached the SVG
    assert!(svg_has(&f.svg, "stroke-dasharray"));
    let rows = parse_rows(&f.csv);
    let reference = Solver::new(
        c.model(),
        SolverOptions::given(Method::Time, 16, Variant::Exact),
    )
    .unwrap()
    .solve(500.0)
    .unwrap()
    .dte;
    let five = Solver::new(
        c.model(),
        SolverOptions::given(Method::Fixed, 5, Variant::Truncated),
    )
    .unwrap()
    .solve(500.0)
    .unwrap()
    .dte;
    let t = series(&rows, "b", "time reference");
    assert_eq!(t.len(), fig3::HARMONICS + 1);
    for &(n, a) in &t[1..] {
        assert_eq!(a, reference.amplitude(n as usize));
    }
    let v = series(&rows, "b", "five-term HBM (fixed T, N = 5)");
    assert_eq!(v.len(), 6);
    assert_eq!(v[0].1, five.mean.abs());
    for &(n, a) in &v[1..] {
        assert_eq!(a, five.amplitude(n as usize));
    }
    // the time history of (a) is the sampled reference: its mean is δ_0 to quadrature
    let h = series(&rows, "a", "time reference");
    let one: Vec<_> = h.iter().filter(|p| p.0 < 1.0).collect();
    let mean = one.iter().map(|p| p.1).sum::<f64>() / one.len() as f64;
    assert!((mean - reference.mean).abs() < 1e-3 * reference.mean);
}

fn svg_has(svg: &str, s: &str) -> bool {
    svg.contains(s)
}

#[test]
fn figure4_csv_is_the_solver_output() {
    let c = Case::load(Path::new(CASE)).unwrap();
    let default = *c.options();
    let pb = indicatif::ProgressBar::hidden();
    let d = fig4::compute(c.model(), &default, (2000.0, 6000.0), 3, 2, &pb).unwrap();
    let f = fig4::figure4("nasa-like", c.model(), &d, None).unwrap();
    let doc = roxmltree::Document::parse(&f.svg).unwrap();
    // 4 panels × (HBM line + legend line)
    assert_eq!(polylines(&doc, "#1F5FB4").len(), 8);
    // time-reference crosses: 2 per panel + 1 legend glyph, each two <line>s
    let crosses = doc
        .descendants()
        .filter(|n| n.has_tag_name("line") && n.attribute("stroke") == Some("#D62728"))
        .count();
    assert_eq!(crosses, 4 * (2 + 1) * 2);
    let rows = parse_rows(&f.csv);
    let time = Solver::new(
        c.model(),
        SolverOptions::given(Method::Time, 8, Variant::Exact),
    )
    .unwrap();
    for (panel, n) in [("a", 1), ("b", 2), ("c", 3), ("d", 4)] {
        let t = series(&rows, panel, "time reference");
        assert_eq!(t.len(), 2);
        for (rpm, a) in t {
            assert_eq!(a, time.solve(rpm).unwrap().dte.amplitude(n));
        }
    }
}

#[test]
fn figure1_and_accuracy_are_well_formed() {
    let c = Case::load(Path::new(CASE)).unwrap();
    let f = plot::fig1::figure1("nasa-like", c.model()).unwrap();
    let doc = roxmltree::Document::parse(&f.svg).unwrap();
    assert_eq!(
        polylines(&doc, "#1F5FB4").len(),
        4,
        "k0 and f0, each with legend"
    );
    let rows = parse_rows(&f.csv);
    for (tau, k) in series(&rows, "a", "k1(τ)") {
        if tau < 1.0 {
            let exact = c.model().pairs[1].k.eval(tau);
            let left = c.model().pairs[1].k.eval_left(tau);
            assert!(k == exact || k == left, "k1({tau})");
        }
    }
    let s = gearhbm::accuracy::study(c.model(), 2000.0, &[8, 32]).unwrap();
    let f = plot::accuracy::figure_accuracy("nasa-like", std::slice::from_ref(&s)).unwrap();
    roxmltree::Document::parse(&f.svg).unwrap();
    let rows = parse_rows(&f.csv);
    let e = series(&rows, "a", "galerkin E (default)");
    assert_eq!(e, vec![(8.0, s.exact[0]), (32.0, s.exact[1])]);
    assert!(s.exact[1] < s.truncated[1]);
}

#[test]
fn figures_command_draws_every_figure() {
    let dir = std::env::temp_dir().join(format!("gearhbm-figures-{}", std::process::id()));
    let text = support::figures_quick(Path::new(CASE), &[], 3, &dir);
    assert!(!text.contains("skipped"), "{text}");
    for stem in [
        "fig1_stiffness_friction",
        "fig3_time_history",
        "fig4_mesh_orders",
        "fig_accuracy_vs_order",
        "fig5b_natural_frequencies",
        "fig6_sdof_vs_6dof",
        "fig7_xp_kb100",
        "fig8_yp_kb100",
        "fig9_xp_kb0p37",
        "fig10_yp_kb0p37",
    ] {
        let svg = std::fs::read_to_string(dir.join(format!("{stem}.svg"))).unwrap();
        roxmltree::Document::parse(&svg).unwrap();
        assert!(dir.join(format!("{stem}.csv")).exists());
    }
    std::fs::remove_dir_all(&dir).ok();
    // a bad case writes nothing
    let bad = std::env::temp_dir().join(format!("gearhbm-figures-bad-{}", std::process::id()));
    let out = bin()
        .args(["figures", "no-such-case.toml", "--quiet", "--out"])
        .arg(&bad)
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(!bad.exists());
    // a --fig11 case without the gear geometry is named with its flag, and nothing written
    let out = bin()
        .args([
            "figures",
            CASE,
            "--quiet",
            "--steps",
            "3",
            "--time-steps",
            "2",
        ])
        .args(["--fig11", CASE, CASE, "--out"])
        .arg(&bad)
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && e.contains("--fig11") && e.contains(CASE),
        "{e}"
    );
    assert!(!bad.exists());
}

#[test]
fn figures_command_skips_the_bearing_figures_without_bearings() {
    let dir = std::env::temp_dir().join(format!("gearhbm-figures-nb-{}", std::process::id()));
    let case = std::env::temp_dir().join(format!("gearhbm-nb-{}.toml", std::process::id()));
    let text = std::fs::read_to_string(CASE).unwrap();
    let start = text.find("[bearings]").unwrap();
    let end = start + text[start..].find("[solver]").unwrap();
    std::fs::write(&case, format!("{}{}", &text[..start], &text[end..])).unwrap();
    let out = bin()
        .arg("figures")
        .arg(&case)
        .args(["--steps", "3", "--time-steps", "2", "--quiet", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(text.matches("skipped Fig.").count(), 6, "{text}");
    assert!(text.contains("skipped Fig. 5b"));
    assert!(text.contains("the case has no [bearings]"));
    assert!(!dir.join("fig6_sdof_vs_6dof.svg").exists());
    std::fs::remove_dir_all(&dir).ok();
    std::fs::remove_file(&case).ok();
}

#[test]
fn figure5b_csv_is_loa_natural_frequencies() {
    let c = Case::load(Path::new(CASE)).unwrap();
    let b = c.bearings().cloned().unwrap();
    let f = plot::fig5b::figure5b("nasa-like", c.model(), &b, (0.05, 100.0), 5).unwrap();
    let doc = roxmltree::Document::parse(&f.svg).unwrap();
    // f_N1 (blue): curve + legend line
    assert_eq!(polylines(&doc, "#1F5FB4").len(), 2);
    let rows = parse_rows(&f.csv);
    let km = c.model().mean_mesh_stiffness();
    for (i, name) in ["f_N1", "f_N2", "f_N3"].iter().enumerate() {
        let s = series(&rows, "a", name);
        assert_eq!(s.len(), 5);
        for (r, hz) in [s[0], s[4]] {
            let mut bb = b.clone();
            bb.stiffness_x_pinion = r * km;
            bb.stiffness_y_pinion = r * km;
            bb.stiffness_x_gear = r * km;
            bb.stiffness_y_gear = r * km;
            let w = gearhbm::core::modes::loa_natural_frequencies(km, c.model().m_e, &bb).unwrap();
            assert_eq!(hz, w[i] / std::f64::consts::TAU);
        }
    }
    assert!((series(&rows, "a", "f_N1")[0].0 - 0.05).abs() < 1e-12);
    let sdof: Vec<_> = rows
        .iter()
        .filter(|r| r.1.starts_with("SDOF f_NS"))
        .collect();
    assert_eq!(sdof.len(), 2);
}

#[test]
fn figures_6_to_10_csv_are_the_one_way_and_6dof_solutions() {
    use gearhbm::plot::{fig6, fig7_10, section4};
    let c = Case::load(Path::new(CASE)).unwrap();
    let b = c.bearings().cloned().unwrap();
    let pb = indicatif::ProgressBar::hidden();
    let d = section4::compute(
        c.model(),
        &b,
        &section4::RATIOS,
        (3000.0, 9000.0),
        3,
        2,
        &pb,
    )
    .unwrap();
    assert_eq!(d.len(), 2);
    let f = fig6::figure6("nasa-like", c.model(), &d).unwrap();
    roxmltree::Document::parse(&f.svg).unwrap();
    let rows = parse_rows(&f.csv);
    // per panel: 4 SDOF lines and 4 6DOF marker series
    for panel in ["a", "b"] {
        let names: std::collections::BTreeSet<_> = rows
            .iter()
            .filter(|r| r.0 == panel)
            .map(|r| r.1.clone())
            .collect();
        assert_eq!(names.len(), 8, "{names:?}");
    }
    let time = Solver::new(
        c.model(),
        SolverOptions::given(Method::Time, section4::ORDER, Variant::Exact),
    )
    .unwrap();
    let gal = Solver::new(
        c.model(),
        SolverOptions::given(Method::Galerkin, section4::ORDER, Variant::Exact),
    )
    .unwrap();
    for (panel, ratio) in [("a", 100.0), ("b", 0.37)] {
        let bb = section4::scaled(c.model(), &b, ratio);
        let six = series(&rows, panel, "6DOF δ₂");
        assert_eq!(six.len(), 2);
        let r = time.solve_sixdof(&bb, six[1].0).unwrap();
        assert_eq!(six[1].1, r.dte_composite.amplitude(2));
        let sd = series(&rows, panel, "SDOF δ₁");
        assert_eq!(sd.len(), 3);
        assert_eq!(sd[0].1, gal.solve(sd[0].0).unwrap().dte.amplitude(1));
    }
    for (k, axis, stem) in [
        (0, fig7_10::Axis::X, "fig7_xp_kb100"),
        (0, fig7_10::Axis::Y, "fig8_yp_kb100"),
        (1, fig7_10::Axis::X, "fig9_xp_kb0p37"),
        (1, fig7_10::Axis::Y, "fig10_yp_kb0p37"),
    ] {
        let f = fig7_10::figure_bearing("nasa-like", c.model(), &d[k], axis).unwrap();
        assert_eq!(f.stem, stem);
        let doc = roxmltree::Document::parse(&f.svg).unwrap();
        // 4 panels × (one-way line + legend line)
        assert_eq!(polylines(&doc, "#1F5FB4").len(), 8, "{stem}");
        let rows = parse_rows(&f.csv);
        let bb = section4::scaled(c.model(), &b, section4::RATIOS[k]);
        let pick = |m: &gearhbm::core::bearings::BearingMotion, n: usize| match axis {
            fig7_10::Axis::X => m.xp.amplitude(n),
            fig7_10::Axis::Y => m.yp.amplitude(n),
        };
        for (panel, n) in [("a", 1), ("d", 4)] {
            let ow = series(&rows, panel, "one-way coupling (SDOF)");
            assert_eq!(ow.len(), 3);
            let s = gal.solve(ow[2].0).unwrap();
            let m = section4::one_way(c.model(), &bb, &s).unwrap();
            assert_eq!(ow[2].1, pick(&m, n));
            let six = series(&rows, panel, "6DOF shooting");
            assert_eq!(six.len(), 2);
            let r = time.solve_sixdof(&bb, six[0].0).unwrap();
            assert_eq!(six[0].1, pick(&r.motion, n));
        }
    }
}

#[test]
fn torque_sweep_plot_draws_the_ratio_per_order() {
    let dir = std::env::temp_dir().join(format!("gearhbm-fig11-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg_path = dir.join("t.svg");
    let csv_out = dir.join("t-sweep.csv");
    let out = bin()
        .args([
            "torque-sweep",
            "examples/cases/geometry.toml",
            "--from",
            "30",
            "--to",
            "90",
            "--steps",
            "3",
            "--output",
        ])
        .arg(&csv_out)
        .arg("--plot")
        .arg(&svg_path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let svg = std::fs::read_to_string(&svg_path).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    // order 1 (blue): its line in panel (a) |x_p| and panel (b) the ratio (the legend
    // shows its markers)
    assert_eq!(polylines(&doc, "#1F5FB4").len(), 2);
    let rows = parse_rows(&std::fs::read_to_string(dir.join("t.csv")).unwrap());
    let mut sweep = csv::Reader::from_path(&csv_out).unwrap();
    let h = sweep.headers().unwrap().clone();
    let recs: Vec<csv::StringRecord> = sweep.records().map(|r| r.unwrap()).collect();
    assert_eq!(recs.len(), 3);
    for n in 1..=4 {
        let s = series(&rows, "b", &format!("n = {n}"));
        assert_eq!(s.len(), 3);
        let col = h
            .iter()
            .position(|c| c == format!("yp_over_xp_{n}"))
            .unwrap();
        for (rec, (t, y)) in recs.iter().zip(&s) {
            assert_eq!(*t, rec[0].parse::<f64>().unwrap());
            assert_eq!(*y, rec[col].parse::<f64>().unwrap());
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}
