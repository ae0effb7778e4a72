//! Stability maps: a 100 × 100 grid (speed × one case key) of largest Floquet
//! multipliers, one 2×2 monodromy by shooting per point, all points in parallel.
//! Run with `cargo bench --bench stability_map`.

use criterion::{Criterion, criterion_group, criterion_main};
use gearhbm::case::Case;

fn case() -> Case {
    Case::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/cases/nasa-like.toml"
    ))
    .unwrap()
}

fn grid(from: f64, to: f64, n: usize) -> Vec<f64> {
    gearhbm::core::solver::speed_grid(from, to, n)
}

fn bench(c: &mut Criterion) {
    let case = case();
    let speeds = grid(5_000.0, 40_000.0, 100);
    let mut g = c.benchmark_group("stability_map_100x100");
    g.sample_size(10);
    for (key, lo, hi) in [
        ("friction_coefficient", 0.0, 0.3),
        ("damping_ratio", 0.0, 0.1),
    ] {
        let values = grid(lo, hi, 100);
        g.bench_function(format!("nasa-like 5000-40000 rpm x {key}"), |b| {
            b.iter(|| case.stability_map(&speeds, key, &values).unwrap())
        });
    }
    // the same map from 1000 rpm: below 5000 rpm a period needs up to ~100 steps
    let low = grid(1_000.0, 40_000.0, 100);
    let values = grid(0.0, 0.1, 100);
    g.bench_function("nasa-like 1000-40000 rpm x damping_ratio", |b| {
        b.iter(|| case.stability_map(&low, "damping_ratio", &values).unwrap())
    });
    g.finish();
    // one point, for the per-point cost
    c.bench_function("max_multiplier nasa-like 20000 rpm", |b| {
        b.iter(|| case.max_multiplier(20_000.0).unwrap())
    });
    // the monodromy by the general 2s-unknown stepper against the reduced s-unknown one
    // (what the map uses), side by side at two speeds
    let model = case.model();
    let opts = gearhbm::core::time::ShootingOptions {
        harmonics: 0,
        ..Default::default()
    };
    let mut g = c.benchmark_group("monodromy");
    for rpm in [2_000.0, 20_000.0] {
        let sys = gearhbm::core::reference::SdofSystem::new(model, model.mesh_period_rpm(rpm));
        g.bench_function(format!("general {rpm} rpm"), |b| {
            b.iter(|| gearhbm::core::time::monodromy(&sys, &opts).unwrap())
        });
        g.bench_function(format!("second_order {rpm} rpm"), |b| {
            b.iter(|| gearhbm::core::time::monodromy_second_order(&sys, &opts).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
