//! The backlash shooting reference: the linear limit, finite differences of the
//! one-period map, and the saltation matrices.

use super::*;
use crate::contact::{Backlash, ContactDamping, ContactState};
use crate::model::GearInput;
use crate::model::tests::nasa_input;
use crate::reference::SdofSystem;
use crate::time::switched::Engine;
use crate::time::{Output, sample};
use alloc::string::ToString;
use alloc::vec;
use alloc::vec::Vec;
use nalgebra::DMatrix;
use std::println;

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
        // switches chain up, each between neighbouring states, crossing in the direction
        // of the state it enters
        for w in o.switches.windows(2) {
            assert_eq!(w[0].to, w[1].from);
        }
        for sw in &o.switches {
            let up = matches!(
                (sw.from, sw.to),
                (ContactState::Separated, ContactState::Drive)
                    | (ContactState::Back, ContactState::Separated)
            );
            let down = matches!(
                (sw.from, sw.to),
                (ContactState::Drive, ContactState::Separated)
                    | (ContactState::Separated, ContactState::Back)
            );
            assert!(
                (up && sw.rate > 0.0) || (down && sw.rate < 0.0),
                "{name}: {sw:?}"
            );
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
