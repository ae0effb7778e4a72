//! Whole sweeps through the library's `Case::sweep` (what `gearhbm sweep`, the figures and
//! the Python `Case.sweep` call) on `examples/cases/nasa-like.toml`, side by side in one
//! run (see `benches/README.md`). Every side returns every output of a response: the DTE
//! (all harmonics of its order, of which the CLI prints 8), the mesh loads and friction
//! forces of every pair, the four bearing displacements, the contact summary. The
//! `…_csv8` sides compute what `gearhbm sweep`'s CSV prints at its default
//! `--harmonics 8`: the loads and `x` to 16, the friction and `y` to 24 harmonics
//! (`Outputs::Truncated { harmonics: 8 }`, the same numbers to round-off). The
//! `…_csv8_stream` sides take the same responses through `Case::sweep_map_each`, as
//! `gearhbm sweep` does: each response is reduced on its worker thread to the numbers of
//! its CSV row (the amplitudes, `min_deflection`) and dropped, so no sweep-long
//! `Vec<Response>` is built, filled and freed.
//!
//! Groups:
//! - `case_sweep_10k_500_6000/{default,time8}{,_csv8,_csv8_stream}`: 10⁴ speeds
//!   500–6,000 rpm, the default (automatic order, pole–residue sums where cheaper)
//!   against `method = "time"`, `order = 8`;
//! - `case_sweep_10k_100_20000/…`: the same six over 10⁴ speeds 100–20,000 rpm;
//! - `threads_2000/{1,2}`: the default over 2,000 speeds 500–6,000 rpm in a rayon pool of
//!   1 and of 2 threads (the results are bit-identical, gearhbm-case/tests/sweep_route.rs);
//!   `threads_2000/{1,2}_stream` the same with the CSV's outputs streamed (no
//!   `Vec<Response>` to fill and free on the calling thread).
//!
//! `BENCH_QUICK=1` uses 10³ speeds instead of 10⁴ (smoke test).

use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use criterion::{Criterion, Throughput};
use gearhbm::case::{Case, OrderValue, Outputs, SolverOverrides, SweepOptions};
use gearhbm::core::hbm::Method;
use gearhbm::core::solver::speed_grid;

const CASE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/cases/nasa-like.toml");

fn quick() -> bool {
    std::env::var_os("BENCH_QUICK").is_some()
}

fn sweep(case: &Case, speeds: &[f64]) -> usize {
    sweep_of(case, speeds, Outputs::All)
}

fn sweep_of(case: &Case, speeds: &[f64], outputs: Outputs) -> usize {
    let options = SweepOptions {
        outputs,
        ..SweepOptions::default()
    };
    case.sweep(speeds, &options).expect("sweep").len()
}

/// The numbers of a CSV row of `gearhbm sweep` at `--harmonics 8` (the DTE mean and
/// amplitudes, `x_p` and `y_p` amplitudes, the minimum deflection), summed so that the
/// optimiser keeps them, from responses streamed as the CLI streams them.
fn streamed(case: &Case, speeds: &[f64]) -> f64 {
    let options = SweepOptions {
        outputs: Outputs::Truncated { harmonics: 8 },
        ..SweepOptions::default()
    };
    let amplitudes = |s: &gearhbm::core::series::Series| -> f64 {
        (1..=s.harmonics()).map(|q| s.amplitude(q)).sum()
    };
    let mut total = 0.0;
    case.sweep_map_each(
        speeds,
        &options,
        |r| {
            let dte = &r.solution.dte;
            let mut row = dte.mean + r.contact.min_deflection;
            row += (1..=dte.harmonics().min(8))
                .map(|q| dte.amplitude(q))
                .sum::<f64>();
            if let Some(b) = &r.bearings {
                row += amplitudes(&b.xp) + amplitudes(&b.yp);
            }
            Ok(row)
        },
        |row| {
            total += row;
            Ok(())
        },
    )
    .expect("sweep");
    total
}

fn ranges(c: &mut Criterion, default: &Case, time8: &Case) {
    let n = if quick() { 1_000 } else { 10_000 };
    for (name, from, to) in [
        ("case_sweep_10k_500_6000", 500.0, 6000.0),
        ("case_sweep_10k_100_20000", 100.0, 20000.0),
    ] {
        let speeds = speed_grid(from, to, n);
        let mut g = c.benchmark_group(name);
        g.throughput(Throughput::Elements(n as u64));
        g.sample_size(10);
        g.measurement_time(Duration::from_secs(if quick() { 2 } else { 20 }));
        g.bench_function("default", |b| b.iter(|| sweep(default, black_box(&speeds))));
        g.bench_function("time8", |b| b.iter(|| sweep(time8, black_box(&speeds))));
        let csv8 = Outputs::Truncated { harmonics: 8 };
        g.bench_function("default_csv8", |b| {
            b.iter(|| sweep_of(default, black_box(&speeds), csv8))
        });
        g.bench_function("time8_csv8", |b| {
            b.iter(|| sweep_of(time8, black_box(&speeds), csv8))
        });
        g.bench_function("default_csv8_stream", |b| {
            b.iter(|| streamed(default, black_box(&speeds)))
        });
        g.bench_function("time8_csv8_stream", |b| {
            b.iter(|| streamed(time8, black_box(&speeds)))
        });
        g.finish();
    }
}

fn threads(c: &mut Criterion, case: &Case) {
    let speeds = speed_grid(500.0, 6000.0, 2000);
    let mut g = c.benchmark_group("threads_2000");
    g.throughput(Throughput::Elements(speeds.len() as u64));
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(if quick() { 2 } else { 10 }));
    for t in [1usize, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build()
            .expect("rayon pool");
        g.bench_function(t.to_string(), |b| {
            b.iter(|| pool.install(|| sweep(case, black_box(&speeds))))
        });
        g.bench_function(format!("{t}_stream"), |b| {
            b.iter(|| pool.install(|| streamed(case, black_box(&speeds))))
        });
    }
    g.finish();
}

fn main() {
    let default = Case::load(Path::new(CASE)).expect("nasa-like case");
    let time8 = default
        .with_solver(&SolverOverrides {
            method: Some(Method::Time),
            order: Some(OrderValue::Number(8)),
            ..Default::default()
        })
        .expect("time, order 8");
    let mut c = Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .configure_from_args();
    threads(&mut c, &default);
    ranges(&mut c, &default, &time8);
    c.final_summary();
}
