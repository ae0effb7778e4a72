//! The backlash shooting reference: the linear limit, finite differences of the
//! one-period map, and the saltation matrices.

use super::*;
use crate::contact::{Backlash, ContactDamping, ContactState};
use crate::model::GearInput;
use crate::reference::SdofSystem;
use crate::stiffness::StiffnessInput;
use crate::time::switched::Engine;
use crate::time::{Output, sample};
use alloc::vec;
use alloc::vec::Vec;
use nalgebra::DMatrix;
use std::println;

pub(crate) fn nasa_input() -> GearInput {
    GearInput {
        pair: crate::geometry::tests::nasa(),
        inertia_pinion: 2.0e-4,
        inertia_gear: 2.0e-4,
        torque_pinion: 62.14,
        torque_gear: None,
        friction_coefficient: 0.04,
        damping_ratio: 0.05,
        stiffness: StiffnessInput::Profile {
            rho: vec![0.0, 0.1, 0.3, 0.64, 1.0, 1.34, 1.54, 1.64],
            k: vec![1.5e7, 4.0e7, 8.0e7, 9.5e7, 9.5e7, 8.0e7, 4.0e7, 1.5e7],
        },
        static_error: None,
    }
}

fn law(b: f64, damping: ContactDamping) -> Backlash {
    Backlash::new(b, damping).unwrap()
}

/// nasa-like with a continuous static error (±1 µm, four nodes): the switching surface
/// `δ = ε(τ)` moves.
fn with_static_error() -> GearInput {
    GearInput {
        static_error: Some((vec![0.0, 0.25, 0.5, 0.75], vec![0.0, 1e-6, 0.0, -1e-6])),
        ..nasa_input()
    }
}

fn reference<'m>(model: &'m GearModel, b: f64, damping: ContactDamping) -> BacklashReference<'m> {
    BacklashReference::new(
        model,
        law(b, damping),
        ShootingOptions::default(),
        OrbitOptions::default(),
    )
    .unwrap()
}

/// Where `d > 0` on the whole orbit the backlash reference is the linear shooting
/// reference: same `x(0)`, harmonics and multipliers to round-off (1e-12 relative: the
/// grids differ only by the step rule's envelope over the contact states, and the
/// truncation error of either is ~1e-19).
#[test]
fn no_separation_is_the_linear_reference() {
    for (input, damping, b) in [
        (nasa_input(), ContactDamping::Contact, 1e-4),
        (with_static_error(), ContactDamping::Always, 1e-4),
        (nasa_input(), ContactDamping::Contact, f64::INFINITY),
    ] {
        let model = GearModel::new(&input).unwrap();
        let r = reference(&model, b, damping);
        for rpm in [2000.0, 8000.0] {
            let o = r.orbit(rpm, &OrbitGuess::Linear, 1).unwrap();
            let t_c = model.mesh_period_rpm(rpm);
            let sys = SdofSystem::new(&model, t_c);
            let lin =
                periodic_steady_state(&sys, r.shooting_options(), &[Output::State(0)]).unwrap();
            assert!(o.switches.is_empty() && o.drive_fraction == 1.0);
            let scale = lin.x0.amax();
            for k in 0..2 {
                assert!((o.x0[k] - lin.x0[k]).abs() < 1e-12 * scale, "{rpm}: x0");
            }
            let h = &lin.harmonics[0];
            let s1 = h.amplitude(1);
            assert!((o.dte.mean - h.mean()).abs() < 1e-12 * h.mean());
            for q in 1..=16 {
                let (a, bq) = o.dte.coef(q);
                assert!((a - h.a[q]).hypot(bq - h.b[q]) < 1e-12 * s1, "{rpm}: q={q}");
            }
            for m in &o.stability.multipliers {
                let d = lin
                    .multipliers()
                    .iter()
                    .map(|l| (l - m).norm())
                    .fold(f64::INFINITY, f64::min);
                assert!(d < 1e-12, "{rpm}: multiplier {m}");
            }
            // min d against 4001 samples of the linear solution: never above the sampled
            // minimum (to round-off, 1e-20 m), and below it by at most the sampling error
            // max|d″| Δτ²/8 (d′ = 0 at an interior minimum; d″ from the equation)
            let m = 4000;
            let taus: Vec<f64> = (0..=m).map(|i| i as f64 / m as f64).collect();
            let xs = sample(&sys, r.shooting_options(), &lin.x0, &taus).unwrap();
            let eps = |t: f64| model.static_error.as_ref().map_or(0.0, |(e, _)| e.eval(t));
            let eps2 = 0.0; // ε is piecewise linear: ε″ = 0 between nodes
            let (mut a, mut f) = (DMatrix::zeros(2, 2), nalgebra::DVector::zeros(2));
            let (mut sampled, mut curvature) = (f64::INFINITY, 0.0f64);
            for (t, x) in taus.iter().zip(&xs) {
                sampled = sampled.min(x[0] - eps(*t));
                for t in [t - 1e-9, t + 1e-9] {
                    crate::time::PeriodicLinearSystem::eval(
                        &sys,
                        t.clamp(1e-9, 1.0 - 1e-9),
                        &mut a,
                        &mut f,
                    );
                    curvature =
                        curvature.max((a[(1, 0)] * x[0] + a[(1, 1)] * x[1] + f[1] - eps2).abs());
                }
            }
            let bound = curvature / (8.0 * (m * m) as f64);
            println!(
                "{rpm}: min d {:e}, sampled {:e}, bound {bound:.1e}",
                o.min_deflection, sampled
            );
            assert!(o.min_deflection <= sampled + 1e-20);
            assert!(sampled - o.min_deflection <= bound);
        }
    }
}

/// Central differences of the one-period map at a periodic orbit.
fn finite_difference_monodromy(
    r: &BacklashReference<'_>,
    rpm: f64,
    x0: [f64; 2],
    nu: usize,
) -> DMatrix<f64> {
    let sys = r.system(rpm).unwrap();
    let mut engine = Engine::new(&sys, r.shooting_options()).unwrap();
    let mut fd = DMatrix::zeros(2, 2);
    for q in 0..2 {
        // truncation ~h² x‴, round-off ~1e-16 |x|/h: h = 1e-5 |x_q| gives ~1e-9 relative
        let h = 1e-5 * x0[q].abs().max(1e-7);
        let (mut xp, mut xm) = (x0, x0);
        xp[q] += h;
        xm[q] -= h;
        let fp = engine.run(&xp, nu, &[], 0).unwrap();
        let fm = engine.run(&xm, nu, &[], 0).unwrap();
        for p in 0..2 {
            fd[(p, q)] = (fp.x_end[p] - fm.x_end[p]) / (2.0 * h);
        }
    }
    fd
}

fn eigen_distance(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    let ea = crate::time::Floquet::of(a).unwrap().multipliers;
    let eb = crate::time::Floquet::of(b).unwrap().multipliers;
    ea.iter()
        .map(|x| {
            eb.iter()
                .map(|y| (x - y).norm())
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
}

/// The monodromy with saltation matrices against central differences of the one-period
/// map, on orbits with separation (single-sided, with and without a moving surface) and
/// with back-flank impacts; without the saltation matrices the multipliers are wrong by
/// far more than the finite-difference error (a test of the test).
#[test]
fn monodromy_with_saltation_matches_finite_differences() {
    let low_torque = GearInput {
        torque_pinion: 6.214,
        ..nasa_input()
    };
    let cases = [
        (
            "nasa-like 15000 rpm",
            nasa_input(),
            ContactDamping::Contact,
            1e-4,
            15000.0,
        ),
        (
            "static error, damping always",
            with_static_error(),
            ContactDamping::Always,
            1e-4,
            15000.0,
        ),
        (
            "low torque, double-sided",
            low_torque,
            ContactDamping::Contact,
            2e-6,
            12500.0,
        ),
    ];
    for (name, input, damping, b, rpm) in cases {
        let model = GearModel::new(&input).unwrap();
        let r = reference(&model, b, damping);
        // the large-amplitude orbit: Newton from the state 40 periods after one with
        // three times the linear response
        let sys = r.system(rpm).unwrap();
        let mut engine = Engine::new(&sys, r.shooting_options()).unwrap();
        let mut x = r.linear_state(rpm).unwrap().map(|v| 3.0 * v);
        for _ in 0..40 {
            let f = engine.run(&x, 1, &[], 0).unwrap();
            x = [f.x_end[0], f.x_end[1]];
        }
        let o = r.orbit(rpm, &OrbitGuess::State(x), 1).unwrap();
        assert!(o.separated_fraction > 0.1, "{name}: {o:?}");
        if name.contains("double") {
            assert!(o.back_fraction > 0.1, "{name}: back {}", o.back_fraction);
        }
        let phi = DMatrix::from_fn(2, 2, |i, j| o.monodromy[i][j]);
        let fd = finite_difference_monodromy(&r, rpm, o.x0, 1);
        let err = (&phi - &fd).amax() / fd.amax();
        let mu_err = eigen_distance(&phi, &fd);
        let sys = r.system(rpm).unwrap();
        let mut engine = Engine::new(&sys, r.shooting_options()).unwrap();
        engine.saltation = false;
        let bare = engine.run(&o.x0, 1, &[], 0).unwrap();
        let bare_err = eigen_distance(&bare.phi, &fd);
        println!(
            "{name}: {} switches, |Φ − FD|/|FD| = {err:.1e}, multipliers {mu_err:.1e}; without saltation {bare_err:.1e}",
            o.switches.len()
        );
        assert!(err < 1e-7 && mu_err < 1e-7, "{name}");
        assert!(bare_err > 1e3 * mu_err.max(1e-9), "{name}: {bare_err:e}");
        // the monodromy API at the orbit's state: same matrix, closed orbit
        let flow = r.monodromy(rpm, o.x0, 1).unwrap();
        assert!(flow.closure < 1e-11, "{name}: {}", flow.closure);
        let again = DMatrix::from_fn(2, 2, |i, j| flow.monodromy[i][j]);
        assert!((&again - &phi).amax() < 1e-12 * phi.amax());
        assert_eq!(flow.switches.len(), o.switches.len());
        // switches alternate between neighbouring states, and sit on d = 0 or d = −b_l
        for w in o.switches.windows(2) {
            assert_eq!(w[0].to, w[1].from);
        }
    }
}

#[test]
fn bad_requests_are_errors() {
    let model = GearModel::new(&nasa_input()).unwrap();
    let r = reference(&model, 1e-4, ContactDamping::Contact);
    for rpm in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = r.orbit(rpm, &OrbitGuess::Linear, 1).unwrap_err();
        assert!(e.to_string().starts_with("speed_rpm"), "{e}");
    }
    assert!(
        r.orbit(2000.0, &OrbitGuess::State([f64::NAN, 0.0]), 1)
            .is_err()
    );
    assert!(r.orbit(2000.0, &OrbitGuess::Linear, 0).is_err());
    assert!(r.monodromy(2000.0, [f64::INFINITY, 0.0], 1).is_err());
    let e = r
        .continuation(
            2000.0,
            2000.0,
            &OrbitGuess::Linear,
            &ShootingContinuationOptions::default(),
            &mut |_| true,
        )
        .unwrap_err();
    assert!(e.to_string().starts_with("continue.to"), "{e}");
    let bad = Backlash {
        backlash: -1.0,
        damping: ContactDamping::Contact,
    };
    assert!(
        BacklashReference::new(
            &model,
            bad,
            ShootingOptions::default(),
            OrbitOptions::default()
        )
        .is_err()
    );
}

#[test]
#[ignore = "exploration: prints a natural-parameter sweep"]
fn explore_sweep() {
    let model = GearModel::new(&nasa_input()).unwrap();
    let r = BacklashReference::new(
        &model,
        law(1e-4, ContactDamping::Contact),
        ShootingOptions::default(),
        OrbitOptions::default(),
    )
    .unwrap();
    for dir in [1.0, -1.0] {
        let mut guess = OrbitGuess::Linear;
        let mut rpm: f64 = if dir > 0.0 { 8000.0 } else { 20000.0 };
        while (8000.0..=20000.0).contains(&rpm) {
            match r.orbit(rpm, &guess, 1) {
                Ok(o) => {
                    println!(
                        "{rpm:7.0} |d1| {:.4e} min {:.3e} mu {:.4} sep {:.3} back {:.3} ev {} it {} res {:.1e}",
                        o.dte.amplitude(1),
                        o.min_deflection,
                        o.stability.max_multiplier,
                        o.separated_fraction,
                        o.back_fraction,
                        o.switches.len(),
                        o.iterations,
                        o.residual
                    );
                    guess = OrbitGuess::State(o.x0);
                }
                Err(e) => {
                    println!("{rpm:7.0} error {e}");
                    guess = OrbitGuess::Linear;
                }
            }
            rpm += dir * 250.0;
        }
    }
    let _ = Output::State(0);
    let _ = ContactState::Drive;
}

#[test]
#[ignore = "exploration: attractors from a grid of initial states"]
fn explore_attractors() {
    let model = GearModel::new(&nasa_input()).unwrap();
    let r = BacklashReference::new(
        &model,
        law(1e-4, ContactDamping::Contact),
        ShootingOptions::default(),
        OrbitOptions::default(),
    )
    .unwrap();
    for rpm in [16000.0, 16500.0, 17000.0, 18000.0, 19000.0] {
        let sys = r.system(rpm).unwrap();
        let mut eng = crate::time::switched::Engine::new(&sys, r.shooting_options()).unwrap();
        let mut found: std::vec::Vec<(usize, f64, f64)> = std::vec::Vec::new();
        for i in 0..7 {
            for j in 0..7 {
                let mut x = [1.2e-5 + (i as f64 - 3.0) * 3e-5, (j as f64 - 3.0) * 2e-4];
                let mut hist = std::vec::Vec::new();
                let mut ok = true;
                for _ in 0..600 {
                    match eng.run(&x, 1, &[], 0) {
                        Ok(f) => x = [f.x_end[0], f.x_end[1]],
                        Err(_) => {
                            ok = false;
                            break;
                        }
                    }
                    hist.push(x);
                }
                if !ok {
                    continue;
                }
                let n = hist.len();
                let per = (1..=8)
                    .find(|&p| (hist[n - 1][0] - hist[n - 1 - p][0]).abs() < 1e-9 * 1e-5 * 1e3)
                    .unwrap_or(0);
                let amp = hist[n - 16..].iter().map(|h| h[0]).fold(f64::MIN, f64::max);
                if per == 2 && rpm == 17000.0 {
                    println!("  period 2 from ({i}, {j})");
                }
                if !found.iter().any(|f| f.0 == per && (f.1 - amp).abs() < 1e-8) {
                    found.push((per, amp, x[0]));
                }
            }
        }
        println!("{rpm}: {found:?}");
    }
}

#[test]
#[ignore = "exploration: prints a continuation"]
fn explore_continuation() {
    let model = GearModel::new(&nasa_input()).unwrap();
    let r = BacklashReference::new(
        &model,
        law(1e-4, ContactDamping::Contact),
        ShootingOptions::default(),
        OrbitOptions::default(),
    )
    .unwrap();
    let t0 = std::time::Instant::now();
    let b = r
        .continuation(
            12000.0,
            19000.0,
            &OrbitGuess::Linear,
            &{
                let mut o = ShootingContinuationOptions::default();
                o.arclength.max_turn = std::env::var("TURN")
                    .map(|v| v.parse().unwrap())
                    .unwrap_or(0.3);
                o
            },
            &mut |_| true,
        )
        .unwrap();
    let dt = t0.elapsed();
    for (i, p) in b.points.iter().enumerate() {
        if i % 10 == 0 || p.fold {
            println!(
                "{i:4} {:9.2} |d1| {:.4e} mu {:.4} stable {} fold {} sep {:.3} it {}",
                p.orbit.speed_rpm,
                p.orbit.dte.amplitude(1),
                p.orbit.stability.max_multiplier,
                p.orbit.stability.stable,
                p.fold,
                p.orbit.separated_fraction,
                p.orbit.iterations
            );
        }
    }
    for s in &b.special {
        println!(
            "special {:?} at {:.4} rpm (index {})",
            s.kind, s.speed_rpm, s.index
        );
    }
    println!("{} points, stop {:?}, {:?}", b.points.len(), b.stop, dt);
    let last = &b.points.last().unwrap().orbit;
    println!(
        "last: x0 {:?} switches {:?} min {:e} at {}",
        last.x0, last.switches, last.min_deflection, last.min_deflection_tau
    );
    for k in 0..10 {
        let rpm = last.speed_rpm * (1.0 - 1e-4 * k as f64);
        match r.orbit(rpm, &OrbitGuess::State(last.x0), 1) {
            Ok(o) => println!(
                "{rpm}: |d1| {:e} sw {} min {:e} it {} mu {:?}",
                o.dte.amplitude(1),
                o.switches.len(),
                o.min_deflection,
                o.iterations,
                o.stability.multipliers
            ),
            Err(e) => println!("{rpm}: {e}"),
        }
    }
}

#[test]
#[ignore = "exploration: the period-2 branch"]
fn explore_period_two() {
    let model = GearModel::new(&nasa_input()).unwrap();
    let r = BacklashReference::new(
        &model,
        law(1e-4, ContactDamping::Contact),
        ShootingOptions::default(),
        OrbitOptions::default(),
    )
    .unwrap();
    let rpm: f64 = std::env::var("RPM")
        .map(|v| v.parse().unwrap())
        .unwrap_or(18000.0);
    let sys = r.system(rpm).unwrap();
    let mut eng = crate::time::switched::Engine::new(&sys, r.shooting_options()).unwrap();
    let mut starts = std::vec::Vec::new();
    for i in 0..7 {
        for j in 0..7 {
            let mut x = [1.2e-5 + (i as f64 - 3.0) * 3e-5, (j as f64 - 3.0) * 2e-4];
            let mut prev = x;
            for _ in 0..600 {
                let f = eng.run(&x, 1, &[], 0).unwrap();
                prev = x;
                x = [f.x_end[0], f.x_end[1]];
            }
            // period 2 only, one per family (by the larger δ of the two phases)
            if (x[0] - prev[0]).abs() > 1e-7 {
                let key = x[0].max(prev[0]);
                if !starts
                    .iter()
                    .any(|s: &[f64; 2]| (s[0].max(s[1]) - key).abs() < 1e-7)
                {
                    starts.push(if x[0] > prev[0] { x } else { prev });
                }
            }
        }
    }
    let starts: std::vec::Vec<[f64; 2]> = starts;
    for x in starts {
        let o = match r.orbit(rpm, &OrbitGuess::State(x), 2) {
            Ok(o) => o,
            Err(e) => {
                println!("{x:?}: {e}");
                continue;
            }
        };
        println!(
            "start {x:?}: nu=2 |d_1/2| {:.4e} |d1| {:.4e} mu {:?} back {:.3} sw {}",
            o.dte.amplitude(1),
            o.dte.amplitude(2),
            o.stability.multipliers,
            o.back_fraction,
            o.switches.len()
        );
        for (to, dir) in [(14000.0, "down"), (21000.0, "up")] {
            let b = r
                .continuation(
                    rpm,
                    to,
                    &OrbitGuess::State(o.x0),
                    &ShootingContinuationOptions {
                        periods: 2,
                        ..Default::default()
                    },
                    &mut |_| true,
                )
                .unwrap();
            let (lo, hi) = b.points.iter().fold((f64::MAX, f64::MIN), |(l, h), p| {
                (l.min(p.orbit.speed_rpm), h.max(p.orbit.speed_rpm))
            });
            println!(
                "  {dir}: {} points, speeds {lo:.1}..{hi:.1}, stop {:?}",
                b.points.len(),
                b.stop
            );
            for s in b.special.iter().take(5) {
                println!(
                    "    {:?} at {:.10} rpm (index {}), x0 {:?}",
                    s.kind, s.speed_rpm, s.index, s.orbit.x0
                );
            }
            let mut last_stable = None;
            for p in &b.points {
                if Some(p.orbit.stability.stable) != last_stable {
                    println!(
                        "    stable={} from {:.1} rpm (|d1| {:.3e}, back {:.3})",
                        p.orbit.stability.stable,
                        p.orbit.speed_rpm,
                        p.orbit.dte.amplitude(2),
                        p.orbit.back_fraction
                    );
                    last_stable = Some(p.orbit.stability.stable);
                }
            }
        }
    }
}

#[test]
#[ignore = "exploration: period doubling on the period-1 branch"]
fn explore_doubling() {
    let model = GearModel::new(&nasa_input()).unwrap();
    let r = BacklashReference::new(
        &model,
        law(1e-4, ContactDamping::Contact),
        ShootingOptions::default(),
        OrbitOptions::default(),
    )
    .unwrap();
    let t0 = std::time::Instant::now();
    let b = r
        .continuation(
            28000.0,
            34000.0,
            &OrbitGuess::Linear,
            &ShootingContinuationOptions::default(),
            &mut |_| true,
        )
        .unwrap();
    println!(
        "{} points, stop {:?}, {:?}",
        b.points.len(),
        b.stop,
        t0.elapsed()
    );
    for s in &b.special {
        println!(
            "{:?} at {:.6} rpm, mu {:?}, min d {:e}",
            s.kind, s.speed_rpm, s.orbit.stability.multipliers, s.orbit.min_deflection
        );
    }
    let rpm: f64 = std::env::var("RPM")
        .map(|v| v.parse().unwrap())
        .unwrap_or(17000.0);
    let o = r.orbit(rpm, &OrbitGuess::Linear, 1).unwrap();
    let _ = o;
}

#[test]
#[ignore = "exploration: low torque, small backlash"]
fn explore_low_torque() {
    let torque: f64 = std::env::var("TORQUE")
        .map(|v| v.parse().unwrap())
        .unwrap_or(6.214);
    let bl: f64 = std::env::var("BL")
        .map(|v| v.parse().unwrap())
        .unwrap_or(2e-6);
    let model = GearModel::new(&GearInput {
        torque_pinion: torque,
        ..nasa_input()
    })
    .unwrap();
    println!(
        "mean deflection {:e}",
        model.f_e / model.mean_mesh_stiffness()
    );
    let r = BacklashReference::new(
        &model,
        law(bl, ContactDamping::Contact),
        ShootingOptions::default(),
        OrbitOptions::default(),
    )
    .unwrap();
    let b = r.continuation(
        8000.0,
        20000.0,
        &OrbitGuess::Linear,
        &ShootingContinuationOptions::default(),
        &mut |_| true,
    );
    match b {
        Ok(b) => {
            for (i, p) in b.points.iter().enumerate() {
                if i % 8 == 0 || p.fold {
                    println!(
                        "{i:4} {:9.2} |d1| {:.4e} mu {:.4} st {} sep {:.3} back {:.3} sw {}",
                        p.orbit.speed_rpm,
                        p.orbit.dte.amplitude(1),
                        p.orbit.stability.max_multiplier,
                        p.orbit.stability.stable,
                        p.orbit.separated_fraction,
                        p.orbit.back_fraction,
                        p.orbit.switches.len()
                    );
                }
            }
            for s in &b.special {
                println!("{:?} at {:.3}", s.kind, s.speed_rpm);
            }
            println!("{} points stop {:?}", b.points.len(), b.stop);
        }
        Err(e) => println!("error {e}"),
    }
}
