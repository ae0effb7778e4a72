//! The backlash shooting reference (`contact::shooting`) against an independent
//! transient integrator (Dormand–Prince with event bisection, `dopri.rs`) from several
//! initial states, its multipliers against finite differences along a continued branch,
//! and its period doublings against the linear model's Floquet boundary. Release only:
//! each transient integrates hundreds of mesh periods.

#[path = "../common/mod.rs"]
mod common;
mod dopri;

use common::nasa_input;

use gearhbm_core::contact::shooting::{
    BacklashReference, ContactOrbit, OrbitGuess, ShootingBranch, ShootingContinuationOptions,
    SpecialPointKind,
};
use gearhbm_core::contact::{Backlash, ContactDamping};
use gearhbm_core::continuation::StopReason;
use gearhbm_core::model::{GearInput, GearModel};
use gearhbm_core::reference::SdofSystem;
use gearhbm_core::time::switched::OrbitOptions;
use gearhbm_core::time::{ShootingOptions, monodromy};
use nalgebra::DMatrix;
use num_complex::Complex64;
use std::f64::consts::TAU;

/// The case of my own: a tenth of the torque (mean deflection 1.2 µm) and 2 µm of
/// backlash, so the resonant orbits strike the back flank.
fn low_torque_input() -> GearInput {
    GearInput {
        torque_pinion: 6.214,
        ..nasa_input()
    }
}

fn reference(model: &GearModel, b: f64) -> BacklashReference<'_> {
    BacklashReference::new(
        model,
        Backlash::new(b, ContactDamping::Contact).unwrap(),
        ShootingOptions::default(),
        OrbitOptions::default(),
    )
    .unwrap()
}

/// `(x_s, 2π x_s)`, `x_s = F_e/k_m`: the scale of `δ` and `δ′`.
fn scales(model: &GearModel) -> [f64; 2] {
    let xs = model.f_e / model.mean_mesh_stiffness();
    [xs, TAU * xs]
}

fn scaled_distance(a: [f64; 2], b: [f64; 2], s: [f64; 2]) -> f64 {
    ((a[0] - b[0]) / s[0])
        .abs()
        .max(((a[1] - b[1]) / s[1]).abs())
}

/// Where a transient settles.
struct Attractor {
    periods: usize,
    /// Period (1 or 2) of the settled motion.
    nu: usize,
    /// State at the start of the last `ν` periods.
    x0: [f64; 2],
    /// Harmonics `q = 0..=4ν` of `δ` over the last `ν` periods (fundamental `1/ν`):
    /// `A_q − iB_q`.
    dte: Vec<Complex64>,
    /// Contraction per `ν` periods of the last decades of the transient.
    rate: f64,
}

const SAMPLES: usize = 2048;

/// From `y0`, period after period, until `x(p) − x(p − ν)` is below `tol` (scaled) for
/// `ν = 1` or `2`; then `ν` more periods sampled at `SAMPLES` per period, DFT.
fn settle(model: &GearModel, b: f64, rpm: f64, y0: [f64; 2]) -> Option<Attractor> {
    let law = Backlash::new(b, ContactDamping::Contact).unwrap();
    let pair = dopri::Pair::new(model, law, rpm);
    let s = scales(model);
    // rtol 1e-12: the settled state then agrees with the exact orbit to ~1e-9 (below)
    let mut int = dopri::Integrator::new(&pair, 1e-12, s);
    let tol = 1e-11;
    let mut hist = vec![y0];
    let mut diffs: Vec<(usize, f64)> = Vec::new();
    let mut y = y0;
    for p in 1..=4000 {
        y = int.period(y, 1, None);
        if !(y[0].is_finite() && y[1].is_finite()) {
            return None;
        }
        hist.push(y);
        let d1 = scaled_distance(y, hist[p - 1], s);
        let d2 = if p >= 2 {
            scaled_distance(y, hist[p - 2], s)
        } else {
            f64::INFINITY
        };
        let nu = if d1 <= tol {
            1
        } else if d2 <= tol && d1 > 1e3 * tol {
            2
        } else {
            diffs.push((p, d1.min(d2)));
            continue;
        };
        // contraction: least-squares slope of ln‖x(p) − x(p − 1)‖ over the last 80 periods
        // of the transient well above the tolerance (a complex pair of multipliers
        // modulates the decay, so a short window is noisy)
        let usable: Vec<&(usize, f64)> = diffs.iter().filter(|d| d.1 > 1e3 * tol).collect();
        let window = &usable[usable.len().saturating_sub(80)..];
        let rate = if window.len() >= 20 {
            let n = window.len() as f64;
            let mx = window.iter().map(|d| d.0 as f64).sum::<f64>() / n;
            let my = window.iter().map(|d| d.1.ln()).sum::<f64>() / n;
            let sxy: f64 = window
                .iter()
                .map(|d| (d.0 as f64 - mx) * (d.1.ln() - my))
                .sum();
            let sxx: f64 = window.iter().map(|d| (d.0 as f64 - mx).powi(2)).sum();
            (sxy / sxx * nu as f64).exp()
        } else {
            f64::NAN
        };
        let x0 = y;
        let mut samples = Vec::with_capacity(nu * SAMPLES);
        for _ in 0..nu {
            y = int.period(y, SAMPLES, Some(&mut samples));
        }
        let m = samples.len() as f64;
        let dte = (0..=4 * nu)
            .map(|q| {
                let mut z = Complex64::new(0.0, 0.0);
                for (k, v) in samples.iter().enumerate() {
                    let ang = -TAU * (q * k) as f64 / m;
                    z += Complex64::new(v * ang.cos(), v * ang.sin());
                }
                if q == 0 { z / m } else { 2.0 * z / m }
            })
            .collect();
        return Some(Attractor {
            periods: p,
            nu,
            x0,
            dte,
            rate,
        });
    }
    None
}

fn dte_complex(o: &ContactOrbit, q: usize) -> Complex64 {
    let (a, b) = o.dte.coef(q);
    Complex64::new(a, -b)
}

/// How far the attractor is from a shooting orbit of the same period: the scaled state
/// at `τ = 0` and `max_q |δ_q − δ_q^ref| / max_q |δ_q^ref|` over the harmonics `1..=4ν`
/// of the fundamental. A period-2 transient may sit on either phase of the orbit
/// (`shifted` is the orbit's state one mesh period on): then `δ(τ + 1)` has the
/// harmonics `(−1)^q δ_q`.
fn compare(a: &Attractor, o: &ContactOrbit, shifted: [f64; 2], s: [f64; 2]) -> (f64, f64) {
    let direct = scaled_distance(a.x0, o.x0, s);
    let other = scaled_distance(a.x0, shifted, s);
    let (state, sign) = if o.subharmonic == 2 && other < direct {
        (other, -1.0)
    } else {
        (direct, 1.0)
    };
    let scale = (1..=4 * a.nu)
        .map(|q| dte_complex(o, q).norm())
        .fold(0.0, f64::max);
    let h = (1..=4 * a.nu)
        .map(|q| {
            let f = if q % 2 == 1 { sign } else { 1.0 };
            (a.dte[q] - dte_complex(o, q) * f).norm()
        })
        .fold(0.0, f64::max)
        / scale;
    (state, h)
}

/// The nasa-like branch from 12,000 to 19,000 rpm (backlash 0.1 mm).
fn nasa_branch(r: &BacklashReference<'_>) -> ShootingBranch {
    r.continuation(
        12000.0,
        19000.0,
        &OrbitGuess::Linear,
        &ShootingContinuationOptions::default(),
        &mut |_| true,
    )
    .unwrap()
}

/// Runs `settle` from each initial state and matches every attractor to one of `orbits`;
/// returns which orbits were reached.
fn check_attractors(
    r: &BacklashReference<'_>,
    rpm: f64,
    orbits: &[ContactOrbit],
    starts: &[[f64; 2]],
) -> Vec<bool> {
    let model = r.model();
    let b = r.law().backlash;
    let s = scales(model);
    let shifted: Vec<[f64; 2]> = orbits
        .iter()
        .map(|o| r.monodromy(rpm, o.x0, 1).unwrap().x_end)
        .collect();
    let mut reached = vec![false; orbits.len()];
    for &y0 in starts {
        let a = settle(model, b, rpm, y0).expect("the transient settles");
        let (k, (ds, dh)) = orbits
            .iter()
            .enumerate()
            .filter(|(_, o)| o.subharmonic == a.nu)
            .map(|(k, o)| (k, compare(&a, o, shifted[k], s)))
            .min_by(|x, y| x.1.0.min(x.1.1).total_cmp(&y.1.0.min(y.1.1)))
            .unwrap_or_else(|| panic!("{rpm} rpm: no orbit of period {} to compare", a.nu));
        let o = &orbits[k];
        println!(
            "{rpm:6.0} rpm from ({:+.2e}, {:+.2e}): period {} after {:4} periods -> orbit {k} \
             (|d1| {:.4e}, stable {}, max|mu| {:.4}); state {ds:.1e}, harmonics {dh:.1e}, \
             contraction {:.4}",
            y0[0],
            y0[1],
            a.nu,
            a.periods,
            o.dte.amplitude(o.subharmonic),
            o.stability.stable,
            o.stability.max_multiplier,
            a.rate
        );
        // DP at rtol 1e-12 over ~1e3 steps per period and the settling tolerance 1e-11
        // leave ~1e-10 in the scaled state; the DFT of 2048 samples of a C¹ function
        // (δ″ jumps at the switches and stiffness jumps) aliases ~1e-9 of |δ_1|.
        assert!(ds < 1e-8, "{rpm}: state {ds:e}");
        assert!(dh < 1e-7, "{rpm}: harmonics {dh:e}");
        assert!(o.stability.stable, "{rpm}: reached an unstable orbit");
        // the contraction of the transient is the largest multiplier (over ν periods); a
        // fit over a finite window of a decay modulated by complex multipliers: observed
        // within 6 %
        if a.rate.is_finite() {
            assert!(
                (a.rate / o.stability.max_multiplier - 1.0).abs() < 0.1,
                "{rpm}: rate {} vs {}",
                a.rate,
                o.stability.max_multiplier
            );
        }
        reached[k] = true;
    }
    reached
}

/// At `rpm`: every period-1 orbit on `branch` (and the one Newton reaches from the
/// linear solution), `expect` of them stable; the transients from the linear solution's
/// state and from `starts` each settle on one of them, and every stable one is reached.
fn check_speed(
    r: &BacklashReference<'_>,
    branch: &ShootingBranch,
    rpm: f64,
    expect: usize,
    starts: &[[f64; 2]],
) -> Vec<ContactOrbit> {
    let s = scales(r.model());
    let mut orbits = branch.orbits_at(r, rpm).unwrap();
    let lin = r.orbit(rpm, &OrbitGuess::Linear, 1).unwrap();
    if !orbits
        .iter()
        .any(|o| scaled_distance(o.x0, lin.x0, s) < 1e-8)
    {
        orbits.push(lin);
    }
    let stable = orbits.iter().filter(|o| o.stability.stable).count();
    assert_eq!(stable, expect, "{rpm}: stable orbits");
    let mut all = vec![r.linear_state(rpm).unwrap()];
    all.extend_from_slice(starts);
    let reached = check_attractors(r, rpm, &orbits, &all);
    for (o, hit) in orbits.iter().zip(&reached) {
        assert_eq!(
            o.stability.stable, *hit,
            "{rpm}: every stable orbit is reached"
        );
    }
    orbits
}

/// Speeds of the special points of one kind.
fn speeds_of(branch: &ShootingBranch, kind: SpecialPointKind) -> Vec<f64> {
    branch
        .special
        .iter()
        .filter(|p| p.kind == kind)
        .map(|p| p.speed_rpm)
        .collect()
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "hundreds of mesh periods per transient: release only"
)]
fn transients_settle_on_the_shooting_orbits() {
    let model = GearModel::new(&nasa_input()).unwrap();
    let b = 1e-4;
    let r = reference(&model, b);
    let branch = nasa_branch(&r);
    let s = scales(&model);
    let big = |x: f64, v: f64| [x * s[0], v * s[1]];
    for (rpm, expect) in [(8000.0, 1), (11000.0, 2), (13000.0, 2), (15500.0, 1)] {
        let starts = [[0.0, 0.0], big(4.0, 3.0), big(-6.0, 0.0), big(1.0, -4.0)];
        check_speed(&r, &branch, rpm, expect, &starts);
    }
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "hundreds of mesh periods per transient: release only"
)]
fn period_two_orbits_coexist_above_the_fold() {
    let model = GearModel::new(&nasa_input()).unwrap();
    let b = 1e-4;
    let r = reference(&model, b);
    let s = scales(&model);
    let rpm = 17000.0;
    let p1 = r.orbit(rpm, &OrbitGuess::Linear, 1).unwrap();
    // a period-2 attractor from a large initial state (found by iterating the map from a
    // grid of states), then Newton with ν = 2 from it
    let a = settle(&model, b, rpm, [7.2e-5, 0.0]).unwrap();
    assert_eq!(a.nu, 2, "a period-2 attractor at 17,000 rpm");
    let p2 = r.orbit(rpm, &OrbitGuess::State(a.x0), 2).unwrap();
    assert!(p2.stability.stable && p2.back_fraction > 0.0);
    // a true period-2 orbit: the half-order harmonic is of the order of |δ_1|
    assert!(p2.dte.amplitude(1) > p2.dte.amplitude(2));
    let orbits = [p1, p2];
    let starts = [
        [0.0, 0.0],
        [7.2e-5, 0.0],
        [1.2e-5, 4e-4],
        [4.0 * s[0], 3.0 * s[1]],
    ];
    let reached = check_attractors(&r, rpm, &orbits, &starts);
    assert!(
        reached.iter().all(|&x| x),
        "both attractors reached: {reached:?}"
    );
    // the period-2 branch down to its fold, then up along the unstable side to where it
    // meets the period-1 branch (its period doubling, see below)
    let branch = r
        .continuation(
            rpm,
            15000.0,
            &OrbitGuess::State(orbits[1].x0),
            &ShootingContinuationOptions {
                periods: 2,
                ..Default::default()
            },
            &mut |_| true,
        )
        .unwrap();
    let folds = speeds_of(&branch, SpecialPointKind::Fold);
    let ends = speeds_of(&branch, SpecialPointKind::BranchPoint);
    println!(
        "period-2 branch: {} points, folds {folds:?}, branch point {ends:?}",
        branch.points.len()
    );
    assert_eq!(folds.len(), 1);
    assert!(folds[0] < rpm && folds[0] > 15000.0);
    assert_eq!(ends.len(), 1);
    let pd = linear_doublings(&model, 28000.0, 34000.0);
    println!("linear Floquet multiplier -1 at {pd:?} rpm");
    assert!(
        pd.iter().any(|p| (p - ends[0]).abs() < 1e-8 * p),
        "the period-2 branch ends on a period doubling of the period-1 orbit"
    );
    // below the fold the period-2 attractor is gone: the same start settles on period 1
    let below = folds[0] - 50.0;
    let a = settle(&model, b, below, orbits[1].x0).unwrap();
    assert_eq!(a.nu, 1, "{below} rpm");
}

/// Speeds in `[lo, hi]` where the linear model's Floquet multiplier passes −1
/// (`det(Φ + I) = 0`), by bisection on the linear monodromy.
fn linear_doublings(model: &GearModel, lo: f64, hi: f64) -> Vec<f64> {
    let g = |rpm: f64| {
        let sys = SdofSystem::new(model, model.mesh_period_rpm(rpm));
        let m = monodromy(&sys, &ShootingOptions::default()).unwrap().phi;
        (m[(0, 0)] + 1.0) * (m[(1, 1)] + 1.0) - m[(0, 1)] * m[(1, 0)]
    };
    let n = 60;
    let mut out = Vec::new();
    for k in 0..n {
        let (mut a, mut b) = (
            lo + (hi - lo) * k as f64 / n as f64,
            lo + (hi - lo) * (k + 1) as f64 / n as f64,
        );
        let (mut ga, gb) = (g(a), g(b));
        if ga * gb > 0.0 {
            continue;
        }
        for _ in 0..60 {
            let m = 0.5 * (a + b);
            let gm = g(m);
            if gm * ga > 0.0 {
                a = m;
                ga = gm;
            } else {
                b = m;
            }
        }
        out.push(0.5 * (a + b));
    }
    out
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "a continuation of ~240 orbits: release only"
)]
fn continuation_through_both_folds() {
    let model = GearModel::new(&nasa_input()).unwrap();
    let r = reference(&model, 1e-4);
    let branch = nasa_branch(&r);
    let folds: Vec<(usize, f64)> = branch
        .special
        .iter()
        .filter(|p| p.kind == SpecialPointKind::Fold)
        .map(|p| (p.index, p.speed_rpm))
        .collect();
    println!(
        "{} points, folds {folds:?}, stop {:?}",
        branch.points.len(),
        branch.stop
    );
    assert_eq!(
        branch.stop,
        StopReason::Bound {
            lambda: 19000.0 / 12000.0
        }
    );
    assert!(branch.points.len() >= 200);
    assert_eq!(folds.len(), 2);
    let (f1, f2) = (folds[0], folds[1]);
    // the independent implementation: coexisting orbits over roughly 9,400–13,800 rpm
    assert!((f1.1 - 13800.0).abs() < 200.0 && (f2.1 - 9400.0).abs() < 200.0);
    for (i, p) in branch.points.iter().enumerate() {
        let o = &p.orbit;
        assert!(o.residual < 1e-9, "point {i}: residual {}", o.residual);
        if p.fold {
            // a multiplier through +1
            let near = o
                .stability
                .multipliers
                .iter()
                .map(|m| (m - Complex64::new(1.0, 0.0)).norm())
                .fold(f64::INFINITY, f64::min);
            assert!(near < 1e-6, "fold {i}: {near:e}");
            continue;
        }
        // stable below the first fold and beyond the second, a saddle in between
        let expect = i < f1.0 || i > f2.0;
        assert_eq!(
            o.stability.stable, expect,
            "point {i} at {} rpm",
            o.speed_rpm
        );
        // the speed turns back between the folds
        assert_eq!(p.dspeed_ds < 0.0, i > f1.0 && i < f2.0, "point {i}");
    }
    // multipliers against finite differences of the one-period map at every 20th point
    let s = scales(&model);
    let mut worst: f64 = 0.0;
    for p in branch.points.iter().step_by(20) {
        let o = &p.orbit;
        let mut fd = DMatrix::zeros(2, 2);
        for q in 0..2 {
            // central differences, h = 1e-5 of the scale: ~1e-9 relative
            let h = 1e-5 * s[q];
            let (mut xp, mut xm) = (o.x0, o.x0);
            xp[q] += h;
            xm[q] -= h;
            let fp = r.monodromy(o.speed_rpm, xp, 1).unwrap().x_end;
            let fm = r.monodromy(o.speed_rpm, xm, 1).unwrap().x_end;
            for k in 0..2 {
                fd[(k, q)] = (fp[k] - fm[k]) / (2.0 * h);
            }
        }
        let phi = DMatrix::from_fn(2, 2, |i, j| o.monodromy[i][j]);
        let err = (&phi - &fd).amax() / fd.amax();
        worst = worst.max(err);
        assert!(err < 1e-6, "{} rpm: {err:e}", o.speed_rpm);
    }
    println!("monodromy vs finite differences along the branch: worst {worst:.1e}");
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "two continuations and a linear bisection: release only"
)]
fn period_doubling_is_the_linear_floquet_boundary() {
    let model = GearModel::new(&nasa_input()).unwrap();
    let r = reference(&model, 1e-4);
    let branch = r
        .continuation(
            28000.0,
            34000.0,
            &OrbitGuess::Linear,
            &ShootingContinuationOptions::default(),
            &mut |_| true,
        )
        .unwrap();
    let pd: Vec<&gearhbm_core::contact::shooting::SpecialPoint> = branch
        .special
        .iter()
        .filter(|p| p.kind == SpecialPointKind::PeriodDoubling)
        .collect();
    let linear = linear_doublings(&model, 28000.0, 34000.0);
    println!(
        "period doublings {:?}, linear {linear:?}",
        pd.iter().map(|p| p.speed_rpm).collect::<Vec<_>>()
    );
    assert_eq!(pd.len(), 2);
    assert_eq!(linear.len(), 2);
    for (p, l) in pd.iter().zip(&linear) {
        // the orbit keeps contact there, so the linear boundary is the exact answer;
        // both are located to ~1e-12 relative
        assert!(p.orbit.min_deflection > 0.0);
        assert!((p.speed_rpm - l).abs() < 1e-8 * l, "{} vs {l}", p.speed_rpm);
        let m = p
            .orbit
            .stability
            .multipliers
            .iter()
            .map(|m| (m + Complex64::new(1.0, 0.0)).norm())
            .fold(f64::INFINITY, f64::min);
        assert!(m < 1e-8, "multiplier −1: {m:e}");
    }
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "hundreds of mesh periods per transient: release only"
)]
fn low_torque_double_sided_impacts() {
    let model = GearModel::new(&low_torque_input()).unwrap();
    let b = 2e-6;
    let r = reference(&model, b);
    let branch = r
        .continuation(
            8000.0,
            20000.0,
            &OrbitGuess::Linear,
            &ShootingContinuationOptions::default(),
            &mut |_| true,
        )
        .unwrap();
    let folds = speeds_of(&branch, SpecialPointKind::Fold);
    println!(
        "low torque: {} points, folds {folds:?}",
        branch.points.len()
    );
    assert!(folds.len() >= 2);
    let s = scales(&model);
    let starts = [[0.0, 0.0], [4.0 * s[0], 3.0 * s[1]], [-3.0 * s[0], 0.0]];
    for (rpm, expect) in [(10000.0, 1), (12500.0, 2), (15000.0, 1)] {
        let orbits = check_speed(&r, &branch, rpm, expect, &starts);
        if rpm == 12500.0 {
            assert!(
                orbits
                    .iter()
                    .any(|o| o.stability.stable && o.back_fraction > 0.1),
                "double-sided impacts"
            );
        }
    }
}
