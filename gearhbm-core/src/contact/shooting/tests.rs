//! The backlash shooting reference: the linear limit, finite differences of the
//! one-period map, and the saltation matrices.

use super::*;
use crate::contact::{Backlash, ContactDamping, ContactState};
use crate::model::GearInput;
use crate::stiffness::StiffnessInput;
use crate::time::Output;
use alloc::vec;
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
