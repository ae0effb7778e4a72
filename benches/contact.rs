//! Benchmarks of the backlash model's nonlinear harmonic balance on
//! `examples/cases/nasa-like.toml` with `b_l = 0.1 mm` (docs/contact.md).
//!
//! Before the criterion groups run, a summary (printed to stdout) gives for each branch
//! its points, fold speeds and the CPU time of one continuation, measured with
//! `std::time::Instant` on a single thread.
//!
//! Groups:
//! - `contact_branch/{N16,N16_stability,N32_stability}`: the continuation from 12,000 to
//!   19,000 rpm through both folds (the target: ≥ 200 points in under 0.1 s);
//! - `contact_solve/{rpm}`: one speed by the automatic order (Newton from the linear
//!   solution, or the homotopy), without stability.
//!
//! `BENCH_QUICK=1` shortens every group.

use std::hint::black_box;
use std::path::Path;
use std::time::{Duration, Instant};

use criterion::Criterion;
use gearhbm::case::Case;
use gearhbm::core::contact::branch::{OrbitStability, SpeedBranchOptions, continue_speed};
use gearhbm::core::contact::harmonic_balance::BacklashHbm;
use gearhbm::core::contact::{Backlash, BacklashSolver, ContactDamping};
use gearhbm::core::hbm::SolverOptions;
use gearhbm::core::model::GearModel;

const CASE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/cases/nasa-like.toml");
const BACKLASH: f64 = 1.0e-4;
const FROM: f64 = 12000.0;
const TO: f64 = 19000.0;

fn model() -> GearModel {
    Case::load(Path::new(CASE))
        .expect("nasa-like case")
        .model()
        .clone()
}

fn law() -> Backlash {
    Backlash::new(BACKLASH, ContactDamping::Contact).expect("backlash")
}

fn quick() -> bool {
    std::env::var_os("BENCH_QUICK").is_some()
}

/// One branch: points, folds, seconds.
fn branch(hbm: &BacklashHbm<'_>, n: usize, stability: bool) -> (usize, Vec<f64>, f64) {
    let opts = SpeedBranchOptions {
        order: n,
        ..Default::default()
    };
    let t = Instant::now();
    let b = if stability {
        let mut oracle = OrbitStability::new(hbm);
        continue_speed(hbm, FROM, TO, &opts, Some(&mut oracle), &mut |_| true)
    } else {
        continue_speed(hbm, FROM, TO, &opts, None, &mut |_| true)
    }
    .expect("branch");
    let dt = t.elapsed().as_secs_f64();
    let folds = b.folds().iter().map(|&i| b.points[i].speed_rpm).collect();
    (b.points.len(), folds, dt)
}

fn main() {
    let model = model();
    let law = law();
    println!("nasa-like, backlash {BACKLASH} m, continuation {FROM}..{TO} rpm");
    for (n, stab) in [(16, false), (16, true), (32, true)] {
        let hbm = BacklashHbm::new(&model, law, n, 1).expect("hbm");
        // the median of 5 runs
        let mut runs: Vec<(usize, Vec<f64>, f64)> = (0..5).map(|_| branch(&hbm, n, stab)).collect();
        runs.sort_by(|a, b| a.2.total_cmp(&b.2));
        let (points, folds, dt) = &runs[2];
        println!(
            "  N = {n:2}, stability {stab:5}: {points} points, folds {folds:.1?} rpm, {:.1} ms per branch, {:.0} µs per point",
            dt * 1e3,
            dt / *points as f64 * 1e6
        );
    }
    let (warm, meas) = if quick() { (0.2, 0.5) } else { (1.0, 5.0) };
    let mut c = Criterion::default()
        .warm_up_time(Duration::from_secs_f64(warm))
        .measurement_time(Duration::from_secs_f64(meas))
        .sample_size(10)
        .configure_from_args();
    {
        let mut g = c.benchmark_group("contact_branch");
        for (id, n, stab) in [
            ("N16", 16, false),
            ("N16_stability", 16, true),
            ("N32_stability", 32, true),
        ] {
            let hbm = BacklashHbm::new(&model, law, n, 1).expect("hbm");
            g.bench_function(id, |b| b.iter(|| black_box(branch(&hbm, n, stab))));
        }
        g.finish();
    }
    {
        let solver = BacklashSolver::new(&model, law, &SolverOptions::default()).expect("solver");
        let mut g = c.benchmark_group("contact_solve");
        for rpm in [12000.0, 14000.0, 15500.0, 17000.0] {
            g.bench_function(format!("{rpm}"), |b| {
                b.iter(|| solver.solve(black_box(rpm)).expect("solve"))
            });
        }
        g.finish();
    }
    c.final_summary();
}
