//! Scaling with the size of measured tables: a single-pair stiffness profile and a
//! static transmission error of 10³, 10⁴ and 10⁵ nodes on the nasa-like pair
//! (`examples/cases/nasa-like.toml`), see `benches/README.md`.
//!
//! Groups, each at the three sizes:
//!
//! - `model/{nodes}`: `GearModel::new` (tables to periodic functions, products, sums);
//! - `fourier/{nodes}`: the exact series of `K(τ)` and `C(τ)` to 512 harmonics (what the
//!   automatic order's maximum `N = 256` needs);
//! - `solve_auto/{nodes}`: `Solver::new` + `solve` at 2000 rpm, automatic order;
//! - `case_solve/{nodes}`: `Case::solve` at 2000 rpm: the automatic order, the Floquet
//!   check by shooting, mesh loads, friction and bearing motion (what `gearhbm solve`
//!   computes).
//!
//! Linear scaling shows as a tenfold time per tenfold nodes. `BENCH_QUICK=1` runs 10³ and
//! 10⁴ only.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion};
use gearhbm::case::Case;
use gearhbm::core::bearings::Bearings;
use gearhbm::core::geometry::PairInput;
use gearhbm::core::hbm::SolverOptions;
use gearhbm::core::model::{GearInput, GearModel};
use gearhbm::core::solver::Solver;
use gearhbm::core::stiffness::StiffnessInput;

const RPM: f64 = 2000.0;

/// The nasa-like pair with a profile of `nodes` nodes (a smooth hump with a ripple) and
/// a static error of `nodes` nodes (one sine and a 40th-order ripple).
fn input(nodes: usize) -> GearInput {
    let pair = PairInput {
        pinion_teeth: 28,
        gear_teeth: 28,
        base_radius_pinion: 0.04176934,
        base_radius_gear: 0.04176934,
        outside_radius_pinion: 0.047625,
        outside_radius_gear: 0.047625,
        center_distance: 0.0889,
        pressure_angle: 20f64.to_radians(),
    };
    let sigma = gearhbm::core::geometry::Geometry::new(&pair)
        .expect("nasa-like geometry")
        .contact_ratio;
    let rho: Vec<f64> = (0..nodes)
        .map(|j| sigma * j as f64 / (nodes - 1) as f64)
        .collect();
    let k = rho
        .iter()
        .map(|r| 1.5e7 + 8e7 * (std::f64::consts::PI * r / sigma).sin() + 1e5 * (37.0 * r).sin())
        .collect();
    let tau: Vec<f64> = (0..nodes).map(|j| j as f64 / nodes as f64).collect();
    let e = tau
        .iter()
        .map(|t| {
            1e-6 * (std::f64::consts::TAU * t).sin()
                + 1e-8 * (std::f64::consts::TAU * 40.0 * t).sin()
        })
        .collect();
    GearInput {
        pair,
        inertia_pinion: 2.0e-4,
        inertia_gear: 2.0e-4,
        torque_pinion: 62.14,
        torque_gear: None,
        friction_coefficient: 0.04,
        damping_ratio: 0.05,
        stiffness: StiffnessInput::Profile { rho, k },
        static_error: Some((tau, e)),
    }
}

fn bearings() -> Bearings {
    Bearings {
        mass_pinion: 0.6,
        mass_gear: 0.6,
        stiffness_x_pinion: 4.8e7,
        stiffness_y_pinion: 4.8e7,
        stiffness_x_gear: 4.8e7,
        stiffness_y_gear: 4.8e7,
        damping_ratio_pinion: 0.02,
        damping_ratio_gear: 0.02,
    }
}

fn sizes() -> Vec<usize> {
    if std::env::var_os("BENCH_QUICK").is_some() {
        vec![1_000, 10_000]
    } else {
        vec![1_000, 10_000, 100_000]
    }
}

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("large_tables");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(5));
    for nodes in sizes() {
        let inp = input(nodes);
        g.bench_with_input(BenchmarkId::new("model", nodes), &inp, |b, inp| {
            b.iter(|| GearModel::new(black_box(inp)).expect("model"))
        });
        let model = GearModel::new(&inp).expect("model");
        g.bench_with_input(BenchmarkId::new("fourier", nodes), &model, |b, m| {
            b.iter(|| (m.k_total.fourier(512), m.c_total.fourier(512)))
        });
        g.bench_with_input(BenchmarkId::new("solve_auto", nodes), &model, |b, m| {
            b.iter(|| {
                let s = Solver::new(m, SolverOptions::default()).expect("solver");
                s.solve(RPM).expect("solve")
            })
        });
        let case = Case::from_input(&inp, Some(&bearings()), Some(RPM)).expect("case");
        g.bench_with_input(BenchmarkId::new("case_solve", nodes), &case, |b, c| {
            b.iter(|| c.solve(RPM).expect("solve"))
        });
    }
    g.finish();
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    benches(&mut c);
    c.final_summary();
}
