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
use gearhbm::core::hbm::HarmonicOperator;
use gearhbm::core::hbm::projection::{multiplication_matrix, projection_vector, times_derivative};
use gearhbm::core::series::Series;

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

fn series(s: &[f64], h: usize) -> Series {
    Series::from_slice(&s[..2 * h + 1])
}

/// The run-time path from the same per-pair series: sum, project, solve.
fn galerkin(order: usize, variant: Variant, g: &GearInputs) -> Series {
    let (hf, hp) = (order, 2 * order);
    let mut k = Series::zeros(hp);
    let mut c = Series::zeros(hp);
    for i in 0..MAX_PAIRS {
        match variant {
            Variant::Truncated => {
                let gi = Series::constant(1.0, hf)
                    .add_scaled(g.a[i], &series(&g.s[i], hf))
                    .add_scaled(g.b, &series(&g.fs[i], hf));
                k = k.add_scaled(1.0, &series(&g.k[i], hf).product(&gi, hp));
                c = c.add_scaled(1.0, &series(&g.c[i], hf).product(&gi, hp));
            }
            Variant::Exact => {
                k = k
                    .add_scaled(1.0, &series(&g.k[i], hp))
                    .add_scaled(g.a[i], &series(&g.sk[i], hp))
                    .add_scaled(g.b, &series(&g.fsk[i], hp));
                c = c
                    .add_scaled(1.0, &series(&g.c[i], hp))
                    .add_scaled(g.a[i], &series(&g.sc[i], hp))
                    .add_scaled(g.b, &series(&g.fsc[i], hp));
            }
        }
    }
    // the static-error terms, as the fixed solvers compute them (T: K ε, C ε′ products)
    let (k_eps, c_deps) = match variant {
        Variant::Truncated => (
            k.product(&series(&g.eps, hf), hf),
            c.product(&series(&g.deps, hf), hf),
        ),
        Variant::Exact => (series(&g.qk, hf), series(&g.qc, hf)),
    };
    let mut rhs_static = projection_vector(order, &|q| k_eps.coef(q));
    rhs_static[0] += g.f_e;
    let op = HarmonicOperator {
        order,
        subharmonic: 1,
        m_e: g.m_e,
        stiffness: multiplication_matrix(order, &|q| k.coef(q)),
        damping: times_derivative(&multiplication_matrix(order, &|q| c.coef(q))),
        rhs_rate: projection_vector(order, &|q| c_deps.coef(q)),
        rhs_static,
    };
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
