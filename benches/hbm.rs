//! Harmonic balance benchmarks on `examples/cases/nasa-like.toml` (see `benches/README.md`).
//!
//! Before the criterion groups run, a calibration pass (printed to stdout) computes, per
//! speed, the automatic order's actual error against a tight reference (the `time`
//! method at default settings) and the coarsest `time` settings that are at least as
//! accurate; the `equal_accuracy/time` group benches those settings.
//!
//! Error measure everywhere: `max_{n=1..4} |δ_n − δ_n^ref| / |δ_1^ref|` with
//! `δ_n = A_n − i B_n` (the scale of the automatic order's own estimate).
//!
//! `BENCH_QUICK=1` shortens every group (smoke test); `BENCH_SKIP_CALIBRATION=1` skips
//! the calibration and the equal-accuracy group.

use std::hint::black_box;
use std::path::Path;
use std::time::{Duration, Instant};

use criterion::{BatchSize, BenchmarkId, Criterion, Throughput};
use gearhbm::case::Case;
use gearhbm::core::hbm::galerkin::galerkin_operator;
use gearhbm::core::hbm::{Method, Order, SolverOptions, Variant};
use gearhbm::core::model::GearModel;
use gearhbm::core::series::Series;
use gearhbm::core::solver::{Solver, speed_grid};
use gearhbm::core::time::ShootingOptions;

const CASE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/cases/nasa-like.toml");
/// Speeds of the per-speed comparison (auto HBM vs time vs scipy); 2,150 rpm lies in the
/// band (2,064–2,232 rpm) where the automatic order takes N = 64 after a first ratio
/// just above `R_REGULAR` (docs/performance.md, "A stall after a drop").
const SPEEDS: [f64; 10] = [
    500.0, 1000.0, 1500.0, 2000.0, 2150.0, 3000.0, 4000.0, 6000.0, 10000.0, 20000.0,
];
/// Order of every `time` solve (harmonics reported).
const TIME_ORDER: usize = 8;

fn model() -> GearModel {
    Case::load(Path::new(CASE))
        .expect("nasa-like case")
        .model()
        .clone()
}

fn galerkin(n: usize) -> SolverOptions {
    SolverOptions {
        method: Method::Galerkin,
        order: Order::Given(n),
        variant: Variant::Exact,
        points: 0,
        subharmonic: 1,
    }
}

fn auto() -> SolverOptions {
    SolverOptions {
        order: Order::Auto {
            tolerance: 1e-4,
            max_order: 256,
        },
        ..galerkin(8)
    }
}

fn time_method() -> SolverOptions {
    SolverOptions {
        method: Method::Time,
        ..galerkin(TIME_ORDER)
    }
}

fn quick() -> bool {
    std::env::var_os("BENCH_QUICK").is_some()
}

/// `max_{n=1..4} |δ_n − δ_n^ref| / |δ_1^ref|`.
fn error(x: &Series, reference: &Series) -> f64 {
    let scale = reference.amplitude(1);
    (1..=4)
        .map(|n| {
            let (a, b) = x.coef(n);
            let (ar, br) = reference.coef(n);
            (a - ar).hypot(b - br)
        })
        .fold(0.0, f64::max)
        / scale
}

/// Seconds per call: the median of 7 batches, each long enough (≥ 20 ms) to time.
fn seconds_per_call(mut f: impl FnMut()) -> f64 {
    let t = Instant::now();
    f();
    let once = t.elapsed().as_secs_f64().max(1e-8);
    let reps = ((0.02 / once).ceil() as usize).clamp(1, 1_000_000);
    let mut v: Vec<f64> = (0..7)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..reps {
                f();
            }
            t.elapsed().as_secs_f64() / reps as f64
        })
        .collect();
    v.sort_by(f64::total_cmp);
    v[3]
}

/// The calibration result at one speed.
struct Calibrated {
    rpm: f64,
    auto_order: usize,
    auto_estimate: f64,
    auto_error: f64,
    auto_seconds: f64,
    /// Chosen `time` settings (cheapest that is at least as accurate as auto).
    shooting: ShootingOptions,
    time_error: f64,
    time_seconds: f64,
    /// The default-settings `time` solve (the reference itself).
    reference_seconds: f64,
    reference: Series,
}

const STAGES: [usize; 6] = [2, 3, 4, 5, 6, 8];
const SCALES: [f64; 25] = [
    1.0, 1.25, 1.6, 2.0, 2.5, 3.2, 4.0, 5.0, 6.4, 8.0, 10.0, 12.8, 16.0, 20.0, 25.0, 32.0, 40.0,
    50.0, 64.0, 80.0, 100.0, 128.0, 160.0, 200.0, 256.0,
];
const MIN_STEPS: [usize; 2] = [1, 2];

fn calibrate(model: &GearModel) -> Vec<Calibrated> {
    let auto_solver = Solver::new(model, auto()).unwrap();
    let mut time_solver = Solver::new(model, time_method()).unwrap();
    let mut out = Vec::new();
    for &rpm in &SPEEDS {
        time_solver.shooting = ShootingOptions::default();
        let reference = time_solver.solve(rpm).unwrap().dte;
        let reference_seconds = seconds_per_call(|| {
            black_box(time_solver.solve(black_box(rpm)).unwrap());
        });
        let a = auto_solver.solve(rpm).unwrap();
        let auto_error = error(&a.dte, &reference);
        let auto_seconds = seconds_per_call(|| {
            black_box(auto_solver.solve(black_box(rpm)).unwrap());
        });
        // For each stage count: the coarsest step scale such that it and every finer
        // scale of the list are at least as accurate as auto; then the cheapest of those.
        let mut best: Option<(ShootingOptions, f64, f64)> = None;
        for (&stages, &min_steps) in STAGES
            .iter()
            .flat_map(|s| MIN_STEPS.iter().map(move |m| (s, m)))
        {
            let mut chosen: Option<(ShootingOptions, f64)> = None;
            for &step_scale in &SCALES {
                let s = ShootingOptions {
                    stages,
                    step_scale,
                    min_steps_per_segment: min_steps,
                    ..ShootingOptions::default()
                };
                time_solver.shooting = s.clone();
                let e = match time_solver.solve(rpm) {
                    Ok(sol) => error(&sol.dte, &reference),
                    Err(_) => f64::INFINITY,
                };
                if e <= auto_error {
                    chosen = Some((s, e));
                } else {
                    break;
                }
            }
            if let Some((s, e)) = chosen {
                time_solver.shooting = s.clone();
                let secs = seconds_per_call(|| {
                    black_box(time_solver.solve(black_box(rpm)).unwrap());
                });
                if best.as_ref().is_none_or(|b| secs < b.2) {
                    best = Some((s, e, secs));
                }
            }
        }
        let (shooting, time_error, time_seconds) =
            best.expect("no time setting reaches the automatic order's accuracy");
        out.push(Calibrated {
            rpm,
            auto_order: a.order,
            auto_estimate: a.error_estimate.unwrap_or(f64::NAN),
            auto_error,
            auto_seconds,
            shooting,
            time_error,
            time_seconds,
            reference_seconds,
            reference,
        });
    }
    out
}

fn print_calibration(cal: &[Calibrated]) {
    println!("\n== equal-accuracy calibration (quick timing: median of 7 batches) ==");
    println!(
        "{:>6} {:>4} {:>9} {:>9} {:>10} | {:>6} {:>6} {:>9} {:>10} {:>10} | {:>8}",
        "rpm",
        "N",
        "estimate",
        "auto err",
        "auto µs",
        "st/min",
        "scale",
        "time err",
        "time µs",
        "ref µs",
        "time/auto"
    );
    for c in cal {
        println!(
            "{:>6} {:>4} {:>9.2e} {:>9.2e} {:>10.2} | {:>4}/{} {:>6} {:>9.2e} {:>10.2} {:>10.2} | {:>8.2}",
            c.rpm,
            c.auto_order,
            c.auto_estimate,
            c.auto_error,
            c.auto_seconds * 1e6,
            c.shooting.stages,
            c.shooting.min_steps_per_segment,
            c.shooting.step_scale,
            c.time_error,
            c.time_seconds * 1e6,
            c.reference_seconds * 1e6,
            c.time_seconds / c.auto_seconds
        );
    }
    // The reference, for benches/scipy_peer.py --reference (same layout as
    // tests/data/nasa-like.expected.json: amplitude and phase of arg(A_n − i B_n)).
    let speeds: Vec<String> = cal
        .iter()
        .map(|c| {
            let amp: Vec<String> = (1..=4).map(|n| format!("{:e}", c.reference.amplitude(n))).collect();
            let ph: Vec<String> = (1..=4).map(|n| format!("{:e}", c.reference.phase(n))).collect();
            format!(
                "{{\"speed_rpm\": {}, \"auto_error\": {:e}, \"dte_mean\": {:e}, \"dte_amplitude\": [{}], \"dte_phase\": [{}]}}",
                c.rpm,
                c.auto_error,
                c.reference.mean,
                amp.join(", "),
                ph.join(", ")
            )
        })
        .collect();
    let json = format!("{{\"speeds\": [\n  {}\n]}}\n", speeds.join(",\n  "));
    let dir = std::env::var("CARGO_TARGET_DIR").unwrap_or_else(|_| "target".into());
    let path = Path::new(&dir).join("hbm_reference.json");
    match std::fs::write(&path, json) {
        Ok(()) => println!("reference written to {}", path.display()),
        Err(e) => println!("could not write {}: {e}", path.display()),
    }
}

/// One speed through `Solver` (prepared outside the loop): the run-time Galerkin at
/// N = 1..8, 16, 64 and the compile-time generated (fixed, prepared) solvers at N = 1..8.
fn bench_orders(c: &mut Criterion, model: &GearModel) {
    let mut g = c.benchmark_group("solve_2000rpm_galerkin_exact");
    for n in [1usize, 2, 3, 4, 5, 6, 7, 8, 16, 64] {
        let solver = Solver::new(model, galerkin(n)).unwrap();
        g.bench_with_input(BenchmarkId::new("galerkin", n), &n, |b, _| {
            b.iter(|| solver.solve(black_box(2000.0)).unwrap())
        });
        if n <= 8 {
            let fixed = Solver::new(
                model,
                SolverOptions {
                    method: Method::Fixed,
                    ..galerkin(n)
                },
            )
            .unwrap();
            g.bench_with_input(BenchmarkId::new("fixed", n), &n, |b, _| {
                b.iter(|| fixed.solve(black_box(2000.0)).unwrap())
            });
        }
    }
    g.finish();
}

/// Per-speed cost split at order N: `K_h` assembly from the prepared maximum-order
/// operator (`at_order`, what the automatic order does) vs the checked LU solve.
fn bench_split(c: &mut Criterion, model: &GearModel) {
    let op = galerkin_operator(model, Variant::Exact, 256, 1).unwrap();
    let t_c = model.mesh_period_rpm(500.0);
    let mut g = c.benchmark_group("split");
    for n in [5usize, 8, 16, 32, 64, 128, 256] {
        let sys = op.at_order(n, t_c);
        g.bench_with_input(BenchmarkId::new("assemble", n), &n, |b, &n| {
            b.iter(|| op.at_order(black_box(n), black_box(t_c)))
        });
        g.bench_with_input(BenchmarkId::new("solve_checked", n), &n, |b, _| {
            b.iter_batched(
                || sys.clone(),
                |s| s.solve().unwrap(),
                BatchSize::LargeInput,
            )
        });
        g.bench_with_input(BenchmarkId::new("lu_only", n), &n, |b, _| {
            b.iter_batched(
                || sys.matrix.clone(),
                |m| m.lu().solve(&sys.rhs).unwrap(),
                BatchSize::LargeInput,
            )
        });
    }
    g.finish();
}

/// 1,000 speeds, 100..6000 rpm, at N = 5 and at the automatic order.
fn bench_sweep(c: &mut Criterion, model: &GearModel) {
    let speeds = speed_grid(100.0, 6000.0, 1000);
    let mut g = c.benchmark_group("sweep_1000");
    g.throughput(Throughput::Elements(speeds.len() as u64));
    g.sample_size(10);
    let n5 = Solver::new(model, galerkin(5)).unwrap();
    g.bench_function("N5", |b| {
        b.iter(|| {
            for &rpm in &speeds {
                black_box(n5.solve(black_box(rpm)).unwrap());
            }
        })
    });
    if !quick() {
        let a = Solver::new(model, auto()).unwrap();
        g.measurement_time(Duration::from_secs(20));
        g.bench_function("auto", |b| {
            b.iter(|| {
                for &rpm in &speeds {
                    black_box(a.solve(black_box(rpm)).unwrap());
                }
            })
        });
    }
    g.finish();
}

/// Automatic order, per speed.
fn bench_auto(c: &mut Criterion, model: &GearModel) {
    let solver = Solver::new(model, auto()).unwrap();
    let mut g = c.benchmark_group("auto");
    for rpm in SPEEDS {
        g.bench_with_input(BenchmarkId::from_parameter(rpm), &rpm, |b, &rpm| {
            b.iter(|| solver.solve(black_box(rpm)).unwrap())
        });
    }
    g.finish();
}

/// `time` at order 8 with default shooting settings (the tight reference).
fn bench_time_default(c: &mut Criterion, model: &GearModel) {
    let solver = Solver::new(model, time_method()).unwrap();
    let mut g = c.benchmark_group("time_default");
    for rpm in [500.0, 2000.0, 6000.0] {
        g.bench_with_input(BenchmarkId::from_parameter(rpm), &rpm, |b, &rpm| {
            b.iter(|| solver.solve(black_box(rpm)).unwrap())
        });
    }
    g.finish();
}

/// `time` at the automatic order's accuracy (settings from the calibration).
fn bench_time_equal(c: &mut Criterion, model: &GearModel, cal: &[Calibrated]) {
    let mut solver = Solver::new(model, time_method()).unwrap();
    let mut g = c.benchmark_group("equal_accuracy_time");
    for k in cal {
        solver.shooting = k.shooting.clone();
        let id = format!(
            "{}rpm_s{}_m{}_x{}",
            k.rpm, k.shooting.stages, k.shooting.min_steps_per_segment, k.shooting.step_scale
        );
        g.bench_function(id, |b| b.iter(|| solver.solve(black_box(k.rpm)).unwrap()));
    }
    g.finish();
}

fn main() {
    let model = model();
    let cal = if std::env::var_os("BENCH_SKIP_CALIBRATION").is_some() {
        Vec::new()
    } else {
        let cal = calibrate(&model);
        print_calibration(&cal);
        cal
    };
    let (warm, meas) = if quick() { (0.2, 0.5) } else { (1.0, 3.0) };
    let mut c = Criterion::default()
        .warm_up_time(Duration::from_secs_f64(warm))
        .measurement_time(Duration::from_secs_f64(meas))
        .sample_size(30)
        .configure_from_args();
    bench_orders(&mut c, &model);
    bench_auto(&mut c, &model);
    if !cal.is_empty() {
        bench_time_equal(&mut c, &model, &cal);
    }
    bench_time_default(&mut c, &model);
    bench_split(&mut c, &model);
    bench_sweep(&mut c, &model);
    c.final_summary();
}
