//! `method = "fixed"` (compile-time unrolled formulas) against the run-time Galerkin
//! assembly, assemble + solve of `K_h` at N = 1..8, from the same coefficient series.
//!
//! Both start from per-pair Fourier series (three pairs, variant E: `k_i, s_i k_i,
//! f0 s_i k_i, c_i, …` up to `2N`): `fixed` runs `solve_gear` (sums, unrolled `K_h`,
//! fixed-size LU, no allocation); `galerkin` sums the series, builds `P[K]`, `P[C] D`
//! (`gearhbm_core::hbm::projection`), `HarmonicOperator::at` and solves (nalgebra LU).
//! Variant T is benched the same way at the end (the T products are part of both).
//!
//! `BENCH_QUICK=1` shortens the measurement (smoke test).

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion};
use gearhbm::core::fixed::{
    BUILT_IN_ORDERS, GearInputs, MAX_PAIRS, SERIES_LEN, Variant, solve_gear,
};
use gearhbm::core::series::Series;

#[path = "../gearhbm-core/tests/common/runtime_galerkin.rs"]
mod runtime_galerkin;
use runtime_galerkin::runtime_galerkin;

fn inputs() -> GearInputs {
    let mut g = GearInputs::ZERO;
    let mut x = 0.37f64;
    let mut next = || {
        x = (x * 9301.0 + 0.49297).fract();
        x - 0.5
    };
    for i in 0..MAX_PAIRS {
        for arr in [
            &mut g.k[i],
            &mut g.c[i],
            &mut g.s[i],
            &mut g.fs[i],
            &mut g.sk[i],
            &mut g.fsk[i],
            &mut g.sc[i],
            &mut g.fsc[i],
        ] {
            for v in arr.iter_mut().take(SERIES_LEN) {
                *v = next();
            }
        }
        g.k[i][0] += 3.0;
        g.a[i] = 0.05 * next();
    }
    g.b = 0.01;
    g.m_e = 1.0;
    g.t_c = 0.7;
    g.f_e = 1.0;
    g
}

/// The run-time path from the same per-pair series: sum, project, solve.
fn galerkin(order: usize, variant: Variant, g: &GearInputs) -> Series {
    let op = runtime_galerkin(order, variant, g);
    op.at(g.t_c).solve().expect("regular")
}

fn main() {
    let quick = std::env::var_os("BENCH_QUICK").is_some();
    let mut c = Criterion::default()
        .warm_up_time(Duration::from_millis(if quick { 50 } else { 300 }))
        .measurement_time(Duration::from_millis(if quick { 100 } else { 1000 }))
        .sample_size(if quick { 10 } else { 30 })
        .configure_from_args();
    let g = inputs();
    for (variant, name) in [(Variant::Exact, "exact"), (Variant::Truncated, "truncated")] {
        let mut group = c.benchmark_group(format!("fixed_vs_galerkin_{name}"));
        for &n in BUILT_IN_ORDERS {
            // same answer (checked in tests/ to 1e-12; here a cheap sanity check)
            let f = solve_gear(n, variant, &g).expect("regular");
            let r = galerkin(n, variant, &g);
            assert!((f.delta[0] - r.mean).abs() <= 1e-9 * r.mean.abs());
            group.bench_with_input(BenchmarkId::new("fixed", n), &n, |b, &n| {
                b.iter(|| solve_gear(black_box(n), variant, black_box(&g)))
            });
            group.bench_with_input(BenchmarkId::new("galerkin", n), &n, |b, &n| {
                b.iter(|| galerkin(black_box(n), variant, black_box(&g)))
            });
        }
        group.finish();
    }
    c.final_summary();
}
