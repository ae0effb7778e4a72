//! The attractor census of `examples/cases/nasa-like-backlash.toml` (docs/contact.md,
//! "Attractors and basins"): every start of the default 15 × 15 grid followed in time
//! until it settles, what `gearhbm attractors` computes.
//!
//! Groups:
//! - `attractors/{rpm}`: the census at 12,000 rpm (two period-1 attractors), 17,000
//!   (period 1 and 2) and 19,000 rpm (three attractors), on every core;
//! - `attractors_threads/{1,2}`: the census at 19,000 rpm in a rayon pool of 1 and 2
//!   threads (the same result: tested in gearhbm-core).
//!
//! Before them a summary gives each census's attractors, cycles followed and time.
//! `BENCH_QUICK=1` shortens every group.

use std::hint::black_box;
use std::path::Path;
use std::time::{Duration, Instant};

use criterion::Criterion;
use gearhbm::case::{AttractorOptions, Case, Outcome};

const CASE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/examples/cases/nasa-like-backlash.toml"
);

fn main() {
    let case = Case::load(Path::new(CASE)).expect("nasa-like-backlash case");
    let opts = AttractorOptions::default();
    println!(
        "nasa-like-backlash, census of {0} × {0} starts",
        opts.points
    );
    for rpm in [12000.0, 17000.0, 19000.0] {
        let t = Instant::now();
        let c = case.attractors(rpm, &opts).expect("census");
        let dt = t.elapsed().as_secs_f64();
        let cycles: usize = c
            .outcomes
            .iter()
            .map(|o| match o {
                Outcome::Settled { cycles, .. } => *cycles,
                _ => 0,
            })
            .sum();
        let kinds: Vec<String> = c
            .attractors
            .iter()
            .map(|a| format!("ν = {} ({} starts)", a.orbit.subharmonic, a.starts))
            .collect();
        println!(
            "  {rpm} rpm: {}; {cycles} mesh cycles to settle in all, {:.0} ms",
            kinds.join(", "),
            dt * 1e3
        );
    }
    let quick = std::env::var_os("BENCH_QUICK").is_some();
    let (warm, meas) = if quick { (0.2, 1.0) } else { (1.0, 8.0) };
    let mut c = Criterion::default()
        .warm_up_time(Duration::from_secs_f64(warm))
        .measurement_time(Duration::from_secs_f64(meas))
        .sample_size(10)
        .configure_from_args();
    {
        let mut g = c.benchmark_group("attractors");
        for rpm in [12000.0, 17000.0, 19000.0] {
            g.bench_function(format!("{rpm}"), |b| {
                b.iter(|| case.attractors(black_box(rpm), &opts).expect("census"))
            });
        }
        g.finish();
    }
    {
        let mut g = c.benchmark_group("attractors_threads");
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("pool");
            g.bench_function(format!("{threads}"), |b| {
                b.iter(|| pool.install(|| case.attractors(19000.0, &opts).expect("census")))
            });
        }
        g.finish();
    }
    c.final_summary();
}
