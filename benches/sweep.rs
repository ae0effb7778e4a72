//! Whole sweeps on `examples/cases/nasa-like.toml` (see `benches/README.md`), side by
//! side in one run: the default (automatic order by pole–residue sums,
//! `gearhbm_core::sweep`) against the time-domain reference at order 8 (default shooting
//! settings), both computing the same outputs per speed: 8 DTE harmonics, the mesh loads
//! and friction forces of every pair (8 harmonics) and the four bearing displacements.
//!
//! Groups:
//! - `sweep_10k_500_6000/{default,time8}_{parallel,serial}`: 10⁴ speeds 500–6,000 rpm;
//! - `sweep_10k_100_20000/{default,time8}_parallel`: 10⁴ speeds 100–20,000 rpm;
//! - `per_speed/{rpm}`: 1,000 speeds within ±1 % of `rpm`, default, parallel; the time
//!   per speed includes that band's decompositions (what the scipy peer is compared with).
//!
//! `BENCH_QUICK=1` uses 10³ speeds instead of 10⁴ (smoke test).

use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, Throughput};
use gearhbm::case::Case;
use gearhbm::core::bearings::{BearingMotion, Bearings};
use gearhbm::core::hbm::{Method, SolverOptions, Variant};
use gearhbm::core::solver::speed_grid;
use gearhbm::core::sweep::{SweepOptions, sweep};

const CASE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/cases/nasa-like.toml");

fn quick() -> bool {
    std::env::var_os("BENCH_QUICK").is_some()
}

/// The sweep and the bearing displacements of every point.
fn run(
    case: &Case,
    bearings: &Bearings,
    options: &SolverOptions,
    speeds: &[f64],
    parallel: bool,
) -> Vec<BearingMotion> {
    let s = sweep(
        case.model(),
        options,
        speeds,
        &SweepOptions {
            harmonics: 8,
            loads: true,
            parallel,
            route: Default::default(),
        },
    )
    .expect("sweep");
    s.points
        .iter()
        .map(|p| {
            bearings.respond(
                &p.loads,
                &p.friction,
                std::f64::consts::TAU * p.solution.fundamental(),
            )
        })
        .collect()
}

fn group(
    c: &mut Criterion,
    case: &Case,
    bearings: &Bearings,
    name: &str,
    (from, to): (f64, f64),
    serial: bool,
) {
    let n = if quick() { 1_000 } else { 10_000 };
    let speeds = speed_grid(from, to, n);
    let mut g = c.benchmark_group(name);
    g.throughput(Throughput::Elements(n as u64));
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(if quick() { 2 } else { 20 }));
    let default = SolverOptions::default();
    let time8 = SolverOptions::given(Method::Time, 8, Variant::Exact);
    let mut modes = vec![("parallel", true)];
    if serial {
        modes.push(("serial", false));
    }
    for (label, parallel) in modes {
        g.bench_function(format!("default_{label}"), |b| {
            b.iter(|| run(case, bearings, &default, black_box(&speeds), parallel))
        });
        g.bench_function(format!("time8_{label}"), |b| {
            b.iter(|| run(case, bearings, &time8, black_box(&speeds), parallel))
        });
    }
    g.finish();
}

fn per_speed(c: &mut Criterion, case: &Case, bearings: &Bearings) {
    let mut g = c.benchmark_group("per_speed");
    g.sample_size(10);
    g.throughput(Throughput::Elements(1000));
    let default = SolverOptions::default();
    for rpm in [500.0, 1000.0, 2000.0, 3000.0, 4000.0, 6000.0] {
        let speeds = speed_grid(0.99 * rpm, 1.01 * rpm, 1000);
        g.bench_with_input(BenchmarkId::from_parameter(rpm), &speeds, |b, s| {
            b.iter(|| run(case, bearings, &default, black_box(s), true))
        });
    }
    g.finish();
}

fn main() {
    let case = Case::load(Path::new(CASE)).expect("nasa-like case");
    let bearings = case.bearings().cloned().expect("nasa-like has [bearings]");
    let mut c = Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .configure_from_args();
    group(
        &mut c,
        &case,
        &bearings,
        "sweep_10k_500_6000",
        (500.0, 6000.0),
        true,
    );
    group(
        &mut c,
        &case,
        &bearings,
        "sweep_10k_100_20000",
        (100.0, 20000.0),
        false,
    );
    per_speed(&mut c, &case, &bearings);
    c.final_summary();
}
