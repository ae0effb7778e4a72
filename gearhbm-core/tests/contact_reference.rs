//! The nonlinear harmonic balance of the backlash model against an independent
//! time-domain reference (event-located RK4 with its own shooting, `common::rk4`).

mod common;

use common::rk4::{Reference, eig2};
use gearhbm_core::contact::branch::{
    OrbitStability, SpeedBranchOptions, StabilityOracle, continue_speed,
};
use gearhbm_core::contact::harmonic_balance::{BacklashHbm, to_series};
use gearhbm_core::contact::{Backlash, ContactDamping};
use gearhbm_core::series::Series;

/// `(δ(0), dδ/dτ(0))` of a series over `ν` mesh cycles.
fn initial_state(dte: &Series, nu: usize) -> [f64; 2] {
    let mut v = dte.mean;
    let mut dv = 0.0;
    for n in 1..=dte.harmonics() {
        let (a, b) = dte.coef(n);
        v += a;
        dv += b * std::f64::consts::TAU * n as f64 / nu as f64;
    }
    [v, dv]
}

/// `max_{n=0..4} |δ_n − δ_n^ref| / |δ_1^ref|` in mesh orders.
fn error(dte: &Series, reference: &[(f64, f64)], nu: usize) -> f64 {
    let scale = reference[nu].0.hypot(reference[nu].1);
    (0..=4)
        .map(|n| {
            let (a, b) = dte.coef(n * nu);
            let (ra, rb) = reference[n * nu];
            (a - ra).hypot(b - rb)
        })
        .fold(0.0, f64::max)
        / scale
}

#[test]
#[ignore]
fn explore() {
    let m = common::nasa_like();
    let law = Backlash::new(1e-4, ContactDamping::Contact).unwrap();
    let hbm = BacklashHbm::new(&m, law, 64, 1).unwrap();
    let n = 16;
    let opts = SpeedBranchOptions {
        order: n,
        ..Default::default()
    };
    let mut oracle = OrbitStability::new(&hbm);
    let b = continue_speed(&hbm, 12000.0, 19000.0, &opts, None, &mut |_| true).unwrap();
    for target in [12000.0, 15500.0, 17000.0] {
        for (i, w) in b.points.windows(2).enumerate() {
            if (w[0].speed_rpm - target) * (w[1].speed_rpm - target) <= 0.0 {
                let p = &w[0];
                let rpm = p.speed_rpm;
                let r = Reference::new(&m, 1e-4, false, rpm, 2000);
                let x0 = initial_state(&p.dte, 1);
                let Some(xp) = r.periodic(x0, 1) else {
                    println!("{rpm}: reference did not converge");
                    continue;
                };
                let h = r.harmonics(xp, 1, 8);
                let mono = r.monodromy(xp, 1);
                let mu = eig2(mono);
                let st = oracle.stability(&p.dte, 1, rpm).unwrap();
                // HBM at several orders from the branch point, same speed
                let t_c = m.mesh_period_rpm(rpm);
                for nn in [8usize, 16, 32, 64] {
                    let start = gearhbm_core::contact::harmonic_balance::resize(
                        &nalgebra::DVector::from_vec(p.dte.to_vec()),
                        nn,
                    );
                    let s = hbm.solve_from(nn, t_c, &start).unwrap();
                    println!(
                        "{rpm:.1} (pt {i}) N={nn} err={:.3e}",
                        error(&to_series(&s.delta), &h, 1)
                    );
                }
                println!(
                    "   ref |d1|={:.6e} mean={:.6e}; hbm mu={:?}; ref mu={:?}",
                    h[1].0.hypot(h[1].1),
                    h[0].0,
                    st.multipliers,
                    mu
                );
            }
        }
    }
}

#[test]
#[ignore]
fn explore_period2() {
    let m = common::nasa_like();
    for rpm in [16000.0, 16500.0, 17000.0, 17500.0, 18000.0, 19000.0] {
        let r = Reference::new(&m, 1e-4, false, rpm, 1000);
        for x0 in [
            [-1e-4, 0.0],
            [-5e-5, 0.0],
            [0.0, 0.0],
            [6e-5, 0.0],
            [1e-5, 3e-4],
            [1e-5, -3e-4],
            [-8e-5, 5e-4],
        ] {
            let p = r.integrate(x0, 600);
            let s = &p.samples;
            let mm = r.steps;
            let last = |k: usize| s[s.len() - k * mm];
            let (a1, a2, a3, a4) = (last(1), last(2), last(3), last(4));
            let minv = s[s.len() - 4 * mm..]
                .iter()
                .cloned()
                .fold(f64::INFINITY, f64::min);
            let maxv = s[s.len() - 4 * mm..]
                .iter()
                .cloned()
                .fold(f64::NEG_INFINITY, f64::max);
            println!(
                "{rpm} x0={x0:?}: d(0) last cycles {a4:.4e} {a3:.4e} {a2:.4e} {a1:.4e}; min {minv:.3e} max {maxv:.3e} events/cycle {:.2}",
                p.events as f64 / 600.0
            );
        }
    }
}

#[test]
#[ignore]
fn explore_period2_branch() {
    let m = common::nasa_like();
    let law = Backlash::new(1e-4, ContactDamping::Contact).unwrap();
    let n: usize = std::env::var("N")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(32);
    let hbm = BacklashHbm::new(&m, law, n, 2).unwrap();
    let rpm = 17000.0;
    let r = Reference::new(&m, 1e-4, false, rpm, 2000);
    let p = r.integrate([-1e-4, 0.0], 400);
    let x0 = p.end;
    let xp = r.periodic(x0, 2).unwrap();
    let h = r.harmonics(xp, 2, n);
    let mut seed = Series::zeros(n);
    seed.mean = h[0].0;
    for q in 1..=n {
        seed.cos[q - 1] = h[q].0;
        seed.sin[q - 1] = h[q].1;
    }
    let mono = r.monodromy(xp, 2);
    println!("ref period-2 at {rpm}: mu = {:?}", eig2(mono));
    let mut oracle = OrbitStability::new(&hbm);
    let opts = SpeedBranchOptions {
        order: n,
        ..Default::default()
    };
    for to in [15000.0, 19000.0] {
        let b = gearhbm_core::contact::branch::continue_speed_from(
            &hbm,
            Some(&seed),
            rpm,
            to,
            &opts,
            Some(&mut oracle),
            &mut |_| true,
        )
        .unwrap();
        println!("to {to}: {} points, stop {:?}", b.points.len(), b.stop);
        for (i, p) in b.points.iter().enumerate() {
            if (p.speed_rpm > 29000.0 && (i % 3 == 0 || p.fold) && i < 700)
                || p.fold
                || i % 100 == 0
            {
                let st = p
                    .stability
                    .as_ref()
                    .map(|s| (s.max_multiplier, s.stable, s.multipliers.clone()));
                println!(
                    "{i} {:.2} |d_1/2|={:.4e} |d1|={:.4e} mean={:.4e} min={:.4e} sep={:.3} back={:.3} fold={} st={:?}",
                    p.speed_rpm,
                    p.dte.amplitude(1),
                    p.dte.amplitude(2),
                    p.dte.mean,
                    p.contact.min_deflection,
                    p.contact.separated_fraction,
                    p.contact.back_fraction,
                    p.fold,
                    st
                );
            }
        }
        for f in b.folds() {
            println!("fold at {:.3}", b.points[f].speed_rpm);
        }
        for d in &b.period_doublings {
            println!("PD at {:.3}", d.speed_rpm);
        }
        if to == 15000.0 {
            // error of the period-2 HBM at the start against the reference
            println!("err at start {:.3e}", error(&b.points[0].dte, &h, 2));
        }
    }
}
