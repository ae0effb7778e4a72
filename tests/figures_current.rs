//! The committed figures in docs/figures/ are current: regenerating them (with
//! docs/figures/regenerate.sh's settings) gives the committed CSVs exactly. Figs. 1 and 5b
//! are checked in every build (no solves); every figure of `figures`, the stability map
//! and the backlash figures (docs/figures/backlash/), which solve hundreds of cases, in
//! release builds only. A failure means: run
//! `sh docs/figures/regenerate.sh` and commit the result.

use std::path::Path;

use gearhbm::case::Case;
use gearhbm::plot;

const NASA: &str = "examples/cases/nasa-like.toml";

fn committed(name: &str) -> String {
    std::fs::read_to_string(Path::new("docs/figures").join(name)).unwrap()
}

#[track_caller]
fn assert_current(name: &str, csv: &str) {
    assert!(
        csv == committed(name),
        "docs/figures/{name} is not what the code draws now: run sh docs/figures/regenerate.sh"
    );
}

#[test]
fn figures_1_and_5b_are_current() {
    let c = Case::load(NASA).unwrap();
    let f1 = plot::fig1::figure1("nasa-like", c.model()).unwrap();
    assert_current("fig1_stiffness_friction.csv", &f1.csv);
    let f5 = plot::fig5b::figure5b(
        "nasa-like",
        c.model(),
        c.bearings().unwrap(),
        plot::fig5b::RANGE,
        gearhbm::cli::figures::FIG5B_STEPS,
    )
    .unwrap();
    assert_current("fig5b_natural_frequencies.csv", &f5.csv);
}

/// Every figure of `figures` as regenerate.sh runs it (Figs. 1, 3–11 and the accuracy
/// figure of nasa-like, Fig. 11 from the two geometry cases): the CSV of each is the
/// committed one.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "every figure: sweeps, 6DOF shootings and 30 mesh geometries: run with --release"
)]
fn every_figure_of_the_figures_command_is_current() {
    use clap::Parser;
    #[derive(Parser)]
    struct Args {
        #[command(flatten)]
        figures: gearhbm::cli::figures::FiguresArgs,
    }
    let a = Args::try_parse_from([
        "figures",
        NASA,
        "--out",
        "unused",
        "--quiet",
        "--fig11",
        "examples/cases/fig11-involute.toml",
        "examples/cases/fig11-long-relief.toml",
    ])
    .unwrap();
    let (figures, skipped) = gearhbm::cli::figures::compute(&a.figures).unwrap();
    assert!(skipped.is_empty(), "{skipped:?}");
    // Figs. 1, 3, 4, 5b, 6–10, 11 and the accuracy figure
    assert_eq!(figures.len(), 11, "{} figures", figures.len());
    for f in &figures {
        assert_current(&format!("{}.csv", f.stem), &f.csv);
    }
}

#[test]
#[cfg_attr(debug_assertions, ignore = "6150 monodromies: run with --release")]
fn stability_map_is_current() {
    let c = Case::load(NASA).unwrap();
    let speeds = gearhbm::core::solver::speed_grid(3000.0, 40_000.0, 150);
    let values = gearhbm::core::solver::speed_grid(0.0, 0.1, 41);
    let map = c.stability_map(&speeds, "damping_ratio", &values).unwrap();
    let csv = gearhbm::cli::stability_map::map_csv(&map).unwrap();
    assert_current("stability_nasa_like.csv", &csv);
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "a continuation and two runs of 160 speeds of the backlash model: run with --release"
)]
fn backlash_figures_are_current() {
    let c = Case::load("examples/cases/nasa-like-backlash.toml").unwrap();
    let pb = indicatif::ProgressBar::hidden();
    // regenerate.sh's settings: the default --steps 160 and --time-steps 40
    let (f4, runs) =
        gearhbm::cli::figures::figure4_and_runs(&c, "nasa-like-backlash", 160, 40, &pb).unwrap();
    assert_current("backlash/fig4_mesh_orders.csv", &f4.csv);
    let gearhbm::cli::figures::RunFigure::Drawn(runs) = runs else {
        panic!("nasa-like-backlash loses contact: the run-up/run-down figure is drawn")
    };
    assert_current("backlash/fig_run_up_down.csv", &runs.csv);
}
