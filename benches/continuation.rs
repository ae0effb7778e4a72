//! The backlash model's continuation, harmonic balance against shooting, side by side in
//! one run (`examples/cases/nasa-like-backlash.toml`: nasa-like with 0.1 mm backlash,
//! contact damping; see benches/README.md and docs/performance.md).
//!
//! A calibration pass (printed to stdout) first continues the branch 12,000 → 19,000 rpm
//! by shooting at tight settings (8 Gauss–Legendre stages, step scale 0.25: the
//! reference) and takes its orbits at three probes: 17,000 rpm (one period-1 orbit) and
//! 12,500 rpm on the lower (contact) and the upper (separated) stable branch of the
//! hysteresis range. At every probe it measures, against the reference,
//!
//! ```text
//! error = max_{n=1..4} |δ_n − δ_n^ref| / |δ_1^ref|,   δ_n = A_n − i B_n
//! ```
//!
//! of the harmonic balance at each order of [`ORDERS`] and of the shooting at each
//! (stages, step scale). For each accuracy target the setting of each method is the
//! cheapest whose error, and that of every finer setting of its list, is within the target
//! at all three probes. The criterion groups then time, at those settings:
//!
//! - `continuation/branch/{target}/{setting}`: the whole branch 12,000 → 19,000 rpm
//!   through both folds, every point with its Floquet multipliers (the harmonic balance
//!   also without them, `_nostab`);
//! - `continuation/point/{probe}/{target}/{setting}`: one corrected point, Newton at the
//!   probe speed from the same method's solution 50 rpm above it on the same branch (the
//!   work of one continuation step), the harmonic balance without and with its
//!   multipliers (`_stab`); shooting has them from its monodromy.
//!
//! It also writes the tight reference's stable orbits at 12,000, 12,500, …, 19,000 rpm
//! to `$CARGO_TARGET_DIR/contact_reference.json` for `benches/scipy_contact_peer.sh`.
//!
//! `BENCH_QUICK=1` shortens every group; `BENCH_PROFILE_ORDER=N` only runs the harmonic
//! balance branch at order `N` (without stability) 20 times, for a profiler.

use std::hint::black_box;
use std::path::Path;
use std::time::{Duration, Instant};

use criterion::{BenchmarkId, Criterion};
use gearhbm::case::Case;
use gearhbm::core::contact::branch::{
    OrbitStability, SpeedBranch, SpeedBranchOptions, StabilityOracle, continue_speed,
    continue_speed_auto, continue_speed_lifted,
};
use gearhbm::core::contact::harmonic_balance::{BacklashHbm, resize, to_series};
use gearhbm::core::contact::shooting::{
    BacklashReference, ContactOrbit, OrbitGuess, ShootingBranch, ShootingContinuationOptions,
};
use gearhbm::core::contact::{Backlash, ContactModel};
use gearhbm::core::model::GearModel;
use gearhbm::core::series::Series;
use gearhbm::core::time::ShootingOptions;
use gearhbm::core::time::switched::OrbitOptions;
use nalgebra::DVector;

#[path = "support/contact_reference.rs"]
mod contact_reference;
use contact_reference::{error, write_peer_reference};

const CASE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/examples/cases/nasa-like-backlash.toml"
);
const FROM: f64 = 12000.0;
const TO: f64 = 19000.0;
/// Accuracy targets (error as in the module documentation).
const TARGETS: [f64; 2] = [1e-5, 1e-7];
/// Harmonic balance orders tried.
const ORDERS: [usize; 12] = [8, 12, 16, 20, 24, 32, 40, 48, 64, 80, 96, 128];
const STAGES: [usize; 5] = [3, 4, 5, 6, 8];
const SCALES: [f64; 19] = [
    0.5, 0.8, 1.0, 1.25, 1.6, 2.0, 2.5, 3.2, 4.0, 5.0, 6.4, 8.0, 10.0, 12.8, 16.0, 20.0, 25.0,
    32.0, 40.0,
];
/// The probe speeds (rpm): one in the hysteresis range (both stable branches), one above
/// it (a single period-1 orbit).
const HYSTERESIS_RPM: f64 = 12500.0;
const SINGLE_RPM: f64 = 17000.0;
/// The start of a corrected point lies this far above the probe speed, rpm.
const NEIGHBOUR_RPM: f64 = 50.0;

fn quick() -> bool {
    std::env::var_os("BENCH_QUICK").is_some()
}

fn case() -> (GearModel, Backlash) {
    let case = Case::load(Path::new(CASE)).expect("nasa-like-backlash case");
    let ContactModel::Backlash(law) = *case.contact() else {
        panic!("the case has no backlash");
    };
    (case.model().clone(), law)
}

fn shooting(stages: usize, step_scale: f64) -> ShootingOptions {
    ShootingOptions {
        stages,
        step_scale,
        min_steps_per_segment: 1,
        harmonics: 8,
        ..ShootingOptions::default()
    }
}

fn label(s: &ShootingOptions) -> String {
    format!("shoot_s{}_x{}", s.stages, s.step_scale)
}

fn reference<'m>(
    model: &'m GearModel,
    law: Backlash,
    s: &ShootingOptions,
) -> BacklashReference<'m> {
    BacklashReference::new(model, law, s.clone(), OrbitOptions::default()).expect("reference")
}

fn shooting_branch(r: &BacklashReference<'_>) -> ShootingBranch {
    r.continuation(
        FROM,
        TO,
        &OrbitGuess::Linear,
        &ShootingContinuationOptions::default(),
        &mut |_| true,
    )
    .expect("shooting continuation")
}

fn hbm_branch(hbm: &BacklashHbm<'_>, stability: bool) -> SpeedBranch {
    let opts = SpeedBranchOptions {
        order: hbm.max_order(),
        ..Default::default()
    };
    if stability {
        let mut oracle = OrbitStability::new(hbm);
        continue_speed(hbm, FROM, TO, &opts, Some(&mut oracle), &mut |_| true)
    } else {
        continue_speed(hbm, FROM, TO, &opts, None, &mut |_| true)
    }
    .expect("harmonic balance continuation")
}

/// The same branch as [`hbm_branch`] (order `N`, with the multipliers) the way `gearhbm
/// continue --order N` computes it from N = 32 on: the order-`N/2` branch carried up
/// point by point ([`continue_speed_lifted`]).
fn hbm_branch_lifted(hbm: &BacklashHbm<'_>) -> SpeedBranch {
    let opts = SpeedBranchOptions {
        order: hbm.max_order(),
        ..Default::default()
    };
    let mut oracle = OrbitStability::new(hbm);
    continue_speed_lifted(hbm, None, FROM, TO, &opts, Some(&mut oracle), &mut |_| true)
        .expect("harmonic balance continuation")
}

/// One probe: the reference orbit and the reference orbit 50 rpm above it on the same
/// branch (where a corrected point starts).
struct Probe {
    name: &'static str,
    reference: ContactOrbit,
    neighbour: ContactOrbit,
}

/// The stable orbit at `rpm` with the smallest (`upper = false`) or largest `|δ₁|`.
fn stable_orbit(
    r: &BacklashReference<'_>,
    b: &ShootingBranch,
    rpm: f64,
    upper: bool,
) -> ContactOrbit {
    let mut stable: Vec<ContactOrbit> = b
        .orbits_at(r, rpm)
        .expect("orbits")
        .into_iter()
        .filter(|o| o.stability.stable)
        .collect();
    stable.sort_by(|a, b| a.dte.amplitude(1).total_cmp(&b.dte.amplitude(1)));
    let o = if upper {
        stable.pop()
    } else {
        stable.into_iter().next()
    };
    o.expect("a stable orbit at the probe speed")
}

fn probes(r: &BacklashReference<'_>, b: &ShootingBranch) -> Vec<Probe> {
    let at = |name, rpm, upper| {
        let reference = stable_orbit(r, b, rpm, upper);
        let neighbour = stable_orbit(r, b, rpm + NEIGHBOUR_RPM, upper);
        Probe {
            name,
            reference,
            neighbour,
        }
    };
    vec![
        at("12500_lower", HYSTERESIS_RPM, false),
        at("12500_upper", HYSTERESIS_RPM, true),
        at("17000_single", SINGLE_RPM, false),
    ]
}

fn delta_of(s: &Series, n: usize) -> DVector<f64> {
    resize(&DVector::from_vec(s.to_vec()), n)
}

/// The harmonic balance at order `n` at `rpm` from `start` (any order).
fn hbm_point(hbm: &BacklashHbm<'_>, rpm: f64, start: &DVector<f64>) -> Option<DVector<f64>> {
    let n = hbm.max_order();
    let t_c = hbm.model().mesh_period_rpm(rpm);
    hbm.solve_from(n, t_c, &resize(start, n))
        .ok()
        .map(|s| s.delta)
}

/// The order-`n` solution at the probe and its start (the order-`n` solution 50 rpm
/// above it, reached from the reference there).
fn hbm_probe(hbm: &BacklashHbm<'_>, p: &Probe) -> Option<(DVector<f64>, DVector<f64>)> {
    let n = hbm.max_order();
    let start = hbm_point(hbm, p.neighbour.speed_rpm, &delta_of(&p.neighbour.dte, n))?;
    let sol = hbm_point(hbm, p.reference.speed_rpm, &start)?;
    Some((sol, start))
}

/// `e ≤ target`, false for NaN (an error that could not be measured).
fn within(e: f64, target: f64) -> bool {
    e <= target
}

/// The first index from which every entry is within `target`.
fn first_within(errors: &[f64], target: f64) -> Option<usize> {
    let k = errors
        .iter()
        .rposition(|&e| !within(e, target))
        .map_or(0, |k| k + 1);
    (k < errors.len()).then_some(k)
}

/// Seconds of the fastest of `runs` calls.
fn best_of(runs: usize, mut f: impl FnMut()) -> f64 {
    (0..runs)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

/// The settings of one accuracy target.
struct Chosen {
    target: f64,
    order: Option<(usize, f64)>,
    shooting: Option<(ShootingOptions, f64)>,
}

fn sci(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:.1e}"))
        .collect::<Vec<_>>()
        .join(" ")
}

fn fold_list(speeds: &[f64]) -> String {
    speeds
        .iter()
        .map(|v| format!("{v:.2}"))
        .collect::<Vec<_>>()
        .join(" ")
}

fn fold_error(speeds: &[f64], reference: &[f64]) -> f64 {
    if speeds.len() != reference.len() {
        return f64::INFINITY;
    }
    speeds
        .iter()
        .zip(reference)
        .map(|(a, b)| (a - b).abs() / b)
        .fold(0.0, f64::max)
}

fn main() {
    let (model, law) = case();
    if let Some(n) = std::env::var("BENCH_PROFILE_ORDER")
        .ok()
        .and_then(|v| v.parse::<usize>().ok())
    {
        // for `perf record`: only the harmonic balance branch at order n, 20 times
        let hbm = BacklashHbm::new(&model, law, n, 1).expect("hbm");
        let t = Instant::now();
        for _ in 0..20 {
            black_box(hbm_branch(&hbm, false));
        }
        println!(
            "N = {n}: {:.1} ms per branch",
            t.elapsed().as_secs_f64() * 50.0
        );
        return;
    }
    let tight = shooting(8, 0.25);
    let t = Instant::now();
    let tight_r = reference(&model, law, &tight);
    let ref_branch = shooting_branch(&tight_r);
    let ref_folds: Vec<f64> = ref_branch.special.iter().map(|p| p.speed_rpm).collect();
    println!(
        "\n== reference: shooting s8, step scale 0.25: {} points, special points {} rpm, {:.2} s ==",
        ref_branch.points.len(),
        fold_list(&ref_folds),
        t.elapsed().as_secs_f64()
    );
    let ref_folds: Vec<f64> = ref_branch
        .points
        .iter()
        .filter(|p| p.fold)
        .map(|p| p.orbit.speed_rpm)
        .collect();
    write_peer_reference(
        &tight_r,
        &ref_branch,
        FROM,
        TO,
        "contact::shooting reference, 8 Gauss-Legendre stages, step scale 0.25; every stable period-1 orbit",
    );
    let probes = probes(&tight_r, &ref_branch);
    for p in &probes {
        println!(
            "probe {:>13}: |d1| = {:.4e} m, separated fraction {:.3}, max |mu| {:.3}",
            p.name,
            p.reference.dte.amplitude(1),
            p.reference.separated_fraction,
            p.reference.stability.max_multiplier
        );
    }

    // harmonic balance: error per order and probe
    println!("\nharmonic balance: error per probe (max over mesh orders 1..4, relative to |d1|)");
    let mut hbm_errors = Vec::new();
    for &n in &ORDERS {
        let hbm = BacklashHbm::new(&model, law, n, 1).expect("hbm");
        let e: Vec<f64> = probes
            .iter()
            .map(|p| {
                hbm_probe(&hbm, p)
                    .map_or(f64::INFINITY, |(d, _)| error(&to_series(&d), &p.reference))
            })
            .collect();
        let worst = e.iter().copied().fold(0.0, f64::max);
        println!("  N = {n:3}: {}  max {worst:.2e}", sci(&e));
        hbm_errors.push(worst);
    }

    // shooting: error per setting
    println!("\nshooting: max error over the probes per (stages, step scale)");
    let mut shoot_errors: Vec<(usize, Vec<f64>)> = Vec::new();
    for &stages in &STAGES {
        let e: Vec<f64> = SCALES
            .iter()
            .map(|&x| {
                let r = reference(&model, law, &shooting(stages, x));
                probes
                    .iter()
                    .map(|p| {
                        r.orbit(p.reference.speed_rpm, &OrbitGuess::State(p.reference.x0), 1)
                            .map_or(f64::INFINITY, |o| error(&o.dte, &p.reference))
                    })
                    .fold(0.0, f64::max)
            })
            .collect();
        println!("  s{stages}: {}", sci(&e));
        shoot_errors.push((stages, e));
    }

    // the settings per target
    let mut chosen = Vec::new();
    for &target in &TARGETS {
        let order = first_within(&hbm_errors, target).map(|k| (ORDERS[k], hbm_errors[k]));
        let mut best: Option<(ShootingOptions, f64, f64)> = None;
        for (stages, e) in &shoot_errors {
            // the coarsest scale with every finer one within the target
            let Some(k) = e
                .iter()
                .position(|&x| !within(x, target))
                .map_or(Some(e.len()), |k| if k == 0 { None } else { Some(k) })
            else {
                continue;
            };
            let s = shooting(*stages, SCALES[k - 1]);
            let r = reference(&model, law, &s);
            let secs = best_of(3, || {
                for p in &probes {
                    black_box(
                        r.orbit(p.reference.speed_rpm, &OrbitGuess::State(p.neighbour.x0), 1)
                            .ok(),
                    );
                }
            });
            if best.as_ref().is_none_or(|b| secs < b.2) {
                best = Some((s, e[k - 1], secs));
            }
        }
        chosen.push(Chosen {
            target,
            order,
            shooting: best.map(|(s, e, _)| (s, e)),
        });
    }

    // one-run summary of the branches and points at the chosen settings
    println!(
        "\nreference folds {} rpm; branch times: best of 3 (Instant), single thread",
        fold_list(&ref_folds)
    );
    for c in &chosen {
        println!("-- target {:.0e}", c.target);
        if let Some((n, e)) = c.order {
            let hbm = BacklashHbm::new(&model, law, n, 1).expect("hbm");
            let b = hbm_branch(&hbm, true);
            let folds: Vec<f64> = b.folds().iter().map(|&i| b.points[i].speed_rpm).collect();
            let with = best_of(3, || {
                black_box(hbm_branch(&hbm, true));
            });
            let without = best_of(3, || {
                black_box(hbm_branch(&hbm, false));
            });
            println!(
                "  HBM N = {n} (probe error {e:.1e}): {} points, folds {} (max rel. error {:.1e}), {:.1} ms with stability, {:.1} ms without",
                b.points.len(),
                fold_list(&folds),
                fold_error(&folds, &ref_folds),
                with * 1e3,
                without * 1e3
            );
            let l = hbm_branch_lifted(&hbm);
            let folds: Vec<f64> = l.folds().iter().map(|&i| l.points[i].speed_rpm).collect();
            let secs = best_of(3, || {
                black_box(hbm_branch_lifted(&hbm));
            });
            println!(
                "  HBM N = {n} carried up from N = {} (continue_speed_lifted): {} points, folds {} (max rel. error {:.1e}), {:.1} ms with stability",
                n / 2,
                l.points.len(),
                fold_list(&folds),
                fold_error(&folds, &ref_folds),
                secs * 1e3
            );
        } else {
            println!("  HBM: no order of {ORDERS:?} reaches the target");
        }
        if let Some((s, e)) = &c.shooting {
            let r = reference(&model, law, s);
            let b = shooting_branch(&r);
            let folds: Vec<f64> = b
                .points
                .iter()
                .filter(|p| p.fold)
                .map(|p| p.orbit.speed_rpm)
                .collect();
            let secs = best_of(3, || {
                black_box(shooting_branch(&r));
            });
            println!(
                "  {} (probe error {e:.1e}): {} points, folds {} (max rel. error {:.1e}), {:.1} ms",
                label(s),
                b.points.len(),
                fold_list(&folds),
                fold_error(&folds, &ref_folds),
                secs * 1e3
            );
        }
    }
    // what `gearhbm continue` does by default: the automatic order with stability
    let hbm1 = BacklashHbm::new(&model, law, 1, 1).expect("hbm");
    let auto_branch = || {
        let mut oracle = OrbitStability::new(&hbm1);
        continue_speed_auto(
            &model,
            law,
            1,
            None,
            FROM,
            TO,
            1e-4,
            256,
            &SpeedBranchOptions::default(),
            Some(&mut oracle as &mut dyn StabilityOracle),
            &mut |_| true,
        )
        .expect("automatic order")
    };
    {
        let t = Instant::now();
        let a = auto_branch();
        let folds: Vec<f64> = a
            .branch
            .folds()
            .iter()
            .map(|&i| a.branch.points[i].speed_rpm)
            .collect();
        println!(
            "-- automatic order (gearhbm continue's default, tolerance 1e-4): N = {}, {} points, folds {} (max rel. error {:.1e}), converged {}, {:.1} ms (one run)",
            a.branch.order,
            a.branch.points.len(),
            fold_list(&folds),
            fold_error(&folds, &ref_folds),
            a.converged,
            t.elapsed().as_secs_f64() * 1e3
        );
    }

    let (warm, meas) = if quick() { (0.2, 0.5) } else { (0.5, 2.0) };
    let mut c = Criterion::default()
        .warm_up_time(Duration::from_secs_f64(warm))
        .measurement_time(Duration::from_secs_f64(meas))
        .sample_size(10)
        .configure_from_args();
    {
        let mut g = c.benchmark_group("continuation/branch");
        g.bench_function(BenchmarkId::new("auto", "hbm_auto_1e-4"), |b| {
            b.iter(|| black_box(auto_branch()))
        });
        for ch in &chosen {
            let t = format!("{:.0e}", ch.target);
            if let Some((n, _)) = ch.order {
                let hbm = BacklashHbm::new(&model, law, n, 1).expect("hbm");
                g.bench_function(BenchmarkId::new(&t, format!("hbm_N{n}")), |b| {
                    b.iter(|| black_box(hbm_branch(&hbm, true)))
                });
                g.bench_function(BenchmarkId::new(&t, format!("hbm_N{n}_nostab")), |b| {
                    b.iter(|| black_box(hbm_branch(&hbm, false)))
                });
                g.bench_function(BenchmarkId::new(&t, format!("hbm_N{n}_lifted")), |b| {
                    b.iter(|| black_box(hbm_branch_lifted(&hbm)))
                });
            }
            if let Some((s, _)) = &ch.shooting {
                let r = reference(&model, law, s);
                g.bench_function(BenchmarkId::new(&t, label(s)), |b| {
                    b.iter(|| black_box(shooting_branch(&r)))
                });
            }
        }
        g.finish();
    }
    {
        let mut g = c.benchmark_group("continuation/point");
        for p in &probes {
            let rpm = p.reference.speed_rpm;
            for ch in &chosen {
                let id = |s: String| BenchmarkId::new(format!("{}/{:.0e}", p.name, ch.target), s);
                if let Some((n, _)) = ch.order {
                    let hbm = BacklashHbm::new(&model, law, n, 1).expect("hbm");
                    let Some((_, start)) = hbm_probe(&hbm, p) else {
                        continue;
                    };
                    let t_c = model.mesh_period_rpm(rpm);
                    g.bench_function(id(format!("hbm_N{n}")), |b| {
                        b.iter(|| black_box(hbm.solve_from(n, t_c, &start).expect("hbm")))
                    });
                    let mut oracle = OrbitStability::new(&hbm);
                    g.bench_function(id(format!("hbm_N{n}_stab")), |b| {
                        b.iter(|| {
                            let s = hbm.solve_from(n, t_c, &start).expect("hbm");
                            black_box(oracle.stability(&to_series(&s.delta), 1, rpm).ok())
                        })
                    });
                }
                if let Some((s, _)) = &ch.shooting {
                    let r = reference(&model, law, s);
                    let x0 = p.neighbour.x0;
                    g.bench_function(id(label(s)), |b| {
                        b.iter(|| {
                            black_box(
                                r.orbit(black_box(rpm), &OrbitGuess::State(x0), 1)
                                    .expect("orbit"),
                            )
                        })
                    });
                }
            }
        }
        g.finish();
    }
    c.final_summary();
}
