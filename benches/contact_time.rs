//! The shooting reference of the backlash model (`--method time`) on
//! `examples/cases/nasa-like.toml` with 0.1 mm backlash (see `benches/README.md`).
//!
//! A calibration pass (printed to stdout) first continues the branch 12,000 → 19,000 rpm
//! at tight settings (8 Gauss–Legendre stages, step scale 0.5: the reference), takes
//! every 8th point of it as a probe (stable and unstable, both folds' neighbourhoods
//! included), and for each accuracy target finds the cheapest shooting settings whose
//! orbits at every probe are within the target:
//!
//! ```text
//! error = max_probe max_{n=1..4} |δ_n − δ_n^ref| / |δ_1^ref|,   δ_n = A_n − i B_n
//! ```
//!
//! (the targets: 1e-4, the harmonic balance tests' tolerance, and the two accuracies at
//! which the scipy peer was measured, 3.6e-6 and 7e-8). The criterion groups then time
//! the whole continuation at those settings (`continuation/*`), one corrected point
//! (`point/*`: Newton at 15,500 rpm from the orbit at 15,450 rpm, the work of one
//! continuation step) and one flow with its monodromy (`flow`).
//!
//! It also writes the reference orbits of the scipy peer's sweep (every stable period-1
//! orbit at 12,000, 12,500, …, 19,000 rpm) to `$CARGO_TARGET_DIR/contact_reference.json`
//! for `benches/scipy_contact_peer.sh --reference`.
//!
//! `BENCH_QUICK=1` shortens every group.

use std::hint::black_box;
use std::path::Path;
use std::time::{Duration, Instant};

use criterion::{BenchmarkId, Criterion};
#[path = "support/contact_reference.rs"]
mod contact_reference;
use contact_reference::{error, write_peer_reference};
use gearhbm::case::Case;
use gearhbm::core::contact::shooting::{
    BacklashReference, ContactOrbit, OrbitGuess, ShootingBranch, ShootingContinuationOptions,
};
use gearhbm::core::contact::{Backlash, ContactDamping};
use gearhbm::core::model::GearModel;
use gearhbm::core::time::ShootingOptions;
use gearhbm::core::time::switched::OrbitOptions;

const CASE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/cases/nasa-like.toml");
const FROM: f64 = 12000.0;
const TO: f64 = 19000.0;
const TARGETS: [f64; 3] = [1e-4, 3.6e-6, 7e-8];
const STAGES: [usize; 6] = [2, 3, 4, 5, 6, 8];
const SCALES: [f64; 17] = [
    1.0, 1.25, 1.6, 2.0, 2.5, 3.2, 4.0, 5.0, 6.4, 8.0, 10.0, 12.8, 16.0, 20.0, 25.0, 32.0, 40.0,
];

fn quick() -> bool {
    std::env::var_os("BENCH_QUICK").is_some()
}

fn model() -> GearModel {
    Case::load(Path::new(CASE))
        .expect("nasa-like case")
        .model()
        .clone()
}

fn law() -> Backlash {
    Backlash::new(1e-4, ContactDamping::Contact).expect("backlash")
}

fn reference(model: &GearModel, shooting: ShootingOptions) -> BacklashReference<'_> {
    BacklashReference::new(model, law(), shooting, OrbitOptions::default()).expect("reference")
}

fn branch(r: &BacklashReference<'_>) -> ShootingBranch {
    r.continuation(
        FROM,
        TO,
        &OrbitGuess::Linear,
        &ShootingContinuationOptions::default(),
        &mut |_| true,
    )
    .expect("continuation")
}

/// One calibrated setting.
struct Setting {
    target: f64,
    shooting: ShootingOptions,
    error: f64,
    /// Seconds per probe orbit (Newton from the reference state), quick timing.
    seconds_per_orbit: f64,
}

fn probe_error(model: &GearModel, s: &ShootingOptions, probes: &[ContactOrbit]) -> f64 {
    let r = reference(model, s.clone());
    probes
        .iter()
        .map(
            |p| match r.orbit(p.speed_rpm, &OrbitGuess::State(p.x0), 1) {
                Ok(o) => error(&o.dte, p),
                Err(_) => f64::INFINITY,
            },
        )
        .fold(0.0, f64::max)
}

fn probe_seconds(model: &GearModel, s: &ShootingOptions, probes: &[ContactOrbit]) -> f64 {
    let r = reference(model, s.clone());
    let mut best = f64::INFINITY;
    for _ in 0..3 {
        let t = Instant::now();
        for p in probes {
            black_box(r.orbit(p.speed_rpm, &OrbitGuess::State(p.x0), 1).ok());
        }
        best = best.min(t.elapsed().as_secs_f64() / probes.len() as f64);
    }
    best
}

/// For each target and stage count: the coarsest step scale such that it and every finer
/// scale of the list meet the target at every probe; then the cheapest of those.
fn calibrate(model: &GearModel, probes: &[ContactOrbit]) -> Vec<Setting> {
    let mut errors: Vec<(usize, Vec<f64>)> = Vec::new();
    for &stages in &STAGES {
        let e: Vec<f64> = SCALES
            .iter()
            .map(|&step_scale| {
                let s = ShootingOptions {
                    stages,
                    step_scale,
                    min_steps_per_segment: 1,
                    harmonics: 8,
                    ..ShootingOptions::default()
                };
                probe_error(model, &s, probes)
            })
            .collect();
        errors.push((stages, e));
    }
    let mut out = Vec::new();
    for &target in &TARGETS {
        let mut best: Option<Setting> = None;
        for (stages, e) in &errors {
            let Some(k) = e
                .iter()
                .position(|&x| x > target)
                .map_or(Some(e.len()), |k| if k == 0 { None } else { Some(k) })
            else {
                continue;
            };
            let s = ShootingOptions {
                stages: *stages,
                step_scale: SCALES[k - 1],
                min_steps_per_segment: 1,
                harmonics: 8,
                ..ShootingOptions::default()
            };
            let secs = probe_seconds(model, &s, probes);
            if best.as_ref().is_none_or(|b| secs < b.seconds_per_orbit) {
                best = Some(Setting {
                    target,
                    shooting: s,
                    error: e[k - 1],
                    seconds_per_orbit: secs,
                });
            }
        }
        if let Some(b) = best {
            out.push(b);
        }
    }
    out
}

fn label(s: &ShootingOptions) -> String {
    format!("s{}_x{}", s.stages, s.step_scale)
}

fn main() {
    let model = model();
    let tight = ShootingOptions {
        step_scale: 0.5,
        harmonics: 8,
        ..ShootingOptions::default()
    };
    let t = Instant::now();
    let tight_reference = reference(&model, tight);
    let reference_branch = branch(&tight_reference);
    println!(
        "\n== reference branch (s8, step scale 0.5): {} points, {:.3} s ==",
        reference_branch.points.len(),
        t.elapsed().as_secs_f64()
    );
    write_peer_reference(
        &tight_reference,
        &reference_branch,
        FROM,
        TO,
        "contact::shooting reference, 8 Gauss-Legendre stages, step scale 0.5; every stable period-1 orbit",
    );
    let probes: Vec<ContactOrbit> = reference_branch
        .points
        .iter()
        .step_by(8)
        .map(|p| p.orbit.clone())
        .collect();
    let default = ShootingOptions {
        harmonics: 8,
        ..ShootingOptions::default()
    };
    let mut settings = vec![Setting {
        target: f64::NAN,
        error: probe_error(&model, &default, &probes),
        seconds_per_orbit: probe_seconds(&model, &default, &probes),
        shooting: default,
    }];
    settings.extend(calibrate(&model, &probes));
    println!(
        "{} probes; error = max_probe max_(n=1..4) |d_n - d_n^ref| / |d_1^ref|",
        probes.len()
    );
    println!(
        "{:>8} {:>10} {:>10} {:>12} | {:>7} {:>9} {:>11} {:>6}",
        "target", "settings", "error", "orbit µs", "points", "branch s", "µs/point", "folds"
    );
    for s in &settings {
        let r = reference(&model, s.shooting.clone());
        let t = Instant::now();
        let b = branch(&r);
        let secs = t.elapsed().as_secs_f64();
        let folds: Vec<String> = b
            .special
            .iter()
            .map(|p| format!("{:.2}", p.speed_rpm))
            .collect();
        println!(
            "{:>8.1e} {:>10} {:>10.2e} {:>12.1} | {:>7} {:>9.3} {:>11.1} {}",
            s.target,
            label(&s.shooting),
            s.error,
            s.seconds_per_orbit * 1e6,
            b.points.len(),
            secs,
            secs / b.points.len() as f64 * 1e6,
            folds.join(" ")
        );
    }

    let (warm, meas) = if quick() { (0.2, 1.0) } else { (1.0, 5.0) };
    let mut c = Criterion::default()
        .warm_up_time(Duration::from_secs_f64(warm))
        .measurement_time(Duration::from_secs_f64(meas))
        .sample_size(10)
        .configure_from_args();
    let mut g = c.benchmark_group("contact_time/continuation_12000_19000");
    for s in &settings {
        let r = reference(&model, s.shooting.clone());
        g.bench_function(BenchmarkId::from_parameter(label(&s.shooting)), |b| {
            b.iter(|| black_box(branch(&r)))
        });
    }
    g.finish();
    let mut g = c.benchmark_group("contact_time/point");
    for s in &settings {
        let r = reference(&model, s.shooting.clone());
        let start = r
            .orbit(15450.0, &OrbitGuess::Linear, 1)
            .expect("orbit at 15,450 rpm");
        g.bench_function(BenchmarkId::from_parameter(label(&s.shooting)), |b| {
            b.iter(|| {
                black_box(
                    r.orbit(black_box(15500.0), &OrbitGuess::State(start.x0), 1)
                        .expect("orbit"),
                )
            })
        });
    }
    g.finish();
    let r = reference(
        &model,
        ShootingOptions {
            harmonics: 8,
            ..ShootingOptions::default()
        },
    );
    let o = r.orbit(15500.0, &OrbitGuess::Linear, 1).expect("orbit");
    c.bench_function("contact_time/flow_15500_s8", |b| {
        b.iter(|| black_box(r.monodromy(15500.0, black_box(o.x0), 1).expect("flow")))
    });
    c.final_summary();
}
