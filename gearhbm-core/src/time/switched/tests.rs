//! The switched integrator against closed forms, the linear shooting solver and finite
//! differences of the one-period map.

use super::super::{Output, PeriodicLinearSystem, ShootingOptions, periodic_steady_state};
use super::*;
use alloc::boxed::Box;
use alloc::vec;
use alloc::vec::Vec;
use core::f64::consts::PI;
use nalgebra::{DMatrix, DVector};

type EvalFn = dyn Fn(f64, &mut DMatrix<f64>, &mut DVector<f64>);

struct Mode {
    n: usize,
    bp: Vec<f64>,
    f: Box<EvalFn>,
}

impl PeriodicLinearSystem for Mode {
    fn dim(&self) -> usize {
        self.n
    }
    fn breakpoints(&self) -> Vec<f64> {
        self.bp.clone()
    }
    fn eval(&self, tau: f64, a: &mut DMatrix<f64>, f: &mut DVector<f64>) {
        (self.f)(tau, a, f)
    }
}

struct Sys {
    modes: Vec<Mode>,
    thr: Vec<f64>,
    w: Vec<f64>,
    /// `e(τ) = e0 + e1 τ`.
    e: (f64, f64),
}

impl SwitchedSystem for Sys {
    fn dim(&self) -> usize {
        self.modes[0].n
    }
    fn thresholds(&self) -> &[f64] {
        &self.thr
    }
    fn mode(&self, j: usize) -> &dyn PeriodicLinearSystem {
        &self.modes[j]
    }
    fn switching_weights(&self) -> &[f64] {
        &self.w
    }
    fn switching_offset(&self, tau: f64) -> (f64, f64) {
        (self.e.0 + self.e.1 * tau, self.e.1)
    }
    fn breakpoints(&self) -> Vec<f64> {
        self.modes[0].bp.clone()
    }
}

/// `x″ + c x′ + k (1 + ε cos 2πτ) x = 1 + cos 2πτ` (τ-units).
fn mathieu(k: f64, c: f64, eps: f64) -> Mode {
    Mode {
        n: 2,
        bp: vec![],
        f: Box::new(move |t, a, f| {
            a[(0, 0)] = 0.0;
            a[(0, 1)] = 1.0;
            a[(1, 0)] = -k * (1.0 + eps * libm::cos(2.0 * PI * t));
            a[(1, 1)] = -c;
            f[0] = 0.0;
            f[1] = 1.0 + libm::cos(2.0 * PI * t);
        }),
    }
}

/// Two identical modes switched at `x = mean`: the events must not change the answer.
#[test]
fn identical_modes_reproduce_linear_shooting() {
    let (k, c, eps) = (30.0, 0.8, 0.3);
    let lin = mathieu(k, c, eps);
    let opts = ShootingOptions::default();
    let reference = periodic_steady_state(&lin, &opts, &[Output::State(0)]).unwrap();
    let mean = reference.harmonics[0].mean();
    let sys = Sys {
        modes: vec![mathieu(k, c, eps), mathieu(k, c, eps)],
        thr: vec![mean],
        w: vec![1.0, 0.0],
        e: (0.0, 0.0),
    };
    let guess = DVector::from_vec(vec![0.0, 0.0]);
    let orbit = switched_periodic_orbit(
        &sys,
        &opts,
        &OrbitOptions::default(),
        &guess,
        1,
        &[Output::State(0)],
    )
    .unwrap();
    assert!(orbit.flow.events.len() >= 2, "{:?}", orbit.flow.events);
    // round-off of ~1e3 steps and of I − Φ (|μ| ≈ e^{−c/2} = 0.67): 1e-12 relative
    let scale = reference.x0.amax();
    assert!((&orbit.x0 - &reference.x0).amax() < 1e-12 * scale);
    assert!((&orbit.flow.phi - &reference.monodromy.phi).amax() < 1e-12);
    let (h, hr) = (&orbit.flow.harmonics[0], &reference.harmonics[0]);
    let s1 = hr.amplitude(1);
    for q in 0..=opts.harmonics {
        assert!((h.complex(q) - hr.complex(q)).norm() < 1e-12 * s1, "q={q}");
    }
    // Every event is on the threshold, to round-off of the state (1e-15 relative).
    for ev in &orbit.flow.events {
        let x = super::super::sample(&lin, &opts, &reference.x0, &[ev.tau]).unwrap();
        assert!((x[0][0] - mean).abs() < 1e-13 * scale, "{ev:?}");
    }
    let total: f64 = orbit.flow.mode_time.iter().sum();
    assert!((total - 1.0).abs() < 1e-14);
    assert!(orbit.floquet.stable);
}

/// `x′ = 1` for `v = x − τ/2 ≤ 0.1`, `x′ = 2` above: from `x(0) = ε` the switch is at
/// `τ* = 0.2 − 2ε`, `x(1) = 1.8 + 3ε`, so `Φ = 3`, the saltation `1 + (2 − 1)/(1 − 1/2)`.
#[test]
fn moving_surface_closed_form() {
    let constant = |v: f64| Mode {
        n: 1,
        bp: vec![],
        f: Box::new(move |_, a, f| {
            a[(0, 0)] = 0.0;
            f[0] = v;
        }),
    };
    let sys = Sys {
        modes: vec![constant(1.0), constant(2.0)],
        thr: vec![0.1],
        w: vec![1.0],
        e: (0.0, 0.5),
    };
    let opts = ShootingOptions::default();
    let x0 = DVector::from_vec(vec![0.0]);
    let flow = switched_flow(&sys, &opts, &x0, 1, &[]).unwrap();
    assert_eq!(flow.events.len(), 1);
    let ev = flow.events[0];
    assert!((ev.tau - 0.2).abs() < 1e-15, "{}", ev.tau);
    assert!((ev.rate - 0.5).abs() < 1e-14);
    assert_eq!((ev.from, ev.to), (0, 1));
    assert!((flow.x_end[0] - 1.8).abs() < 1e-14);
    assert!((flow.phi[(0, 0)] - 3.0).abs() < 1e-13);
    assert!((flow.mode_time[0] - 0.2).abs() < 1e-15);
    // The minimum of v = x − τ/2 is at τ = 0 (0), below the end value 1.3.
    assert!(flow.min_switching.value.abs() < 1e-15 && flow.min_switching.tau < 1e-12);
    // Without the saltation matrix Φ would be 1: the test sees it.
    let mut engine = Engine::new(&sys, &opts).unwrap();
    engine.saltation = false;
    let bare = engine.run(&[0.0], 1, &[], 0).unwrap();
    assert!((bare.phi[(0, 0)] - 1.0).abs() < 1e-13);
}

/// A forced oscillator whose stiffness and damping both change across `x = 0`
/// (bilinear spring, one-sided damper, continuous force), with a jump of the forcing at
/// the breakpoint `τ = 0.5` too.
fn bilinear_oscillator() -> Sys {
    let osc = |k: f64, c: f64| Mode {
        n: 2,
        bp: vec![0.5],
        f: Box::new(move |t, a, f| {
            a[(0, 0)] = 0.0;
            a[(0, 1)] = 1.0;
            a[(1, 0)] = -k;
            a[(1, 1)] = -c;
            f[0] = 0.0;
            f[1] = if t < 0.5 { 8.0 } else { -4.0 } * libm::cos(2.0 * PI * t);
        }),
    };
    Sys {
        modes: vec![osc(20.0, 0.0), osc(60.0, 1.5)],
        thr: vec![0.0],
        w: vec![1.0, 0.0],
        e: (0.0, 0.0),
    }
}

/// A forced oscillator whose stiffness and damping both change across `x = 0`
/// (bilinear spring, one-sided damper, continuous force): the monodromy with saltation
/// against central differences of the one-period map, and without saltation wrong.
#[test]
fn monodromy_matches_finite_differences() {
    let sys = bilinear_oscillator();
    let opts = ShootingOptions::default();
    let orbit = switched_periodic_orbit(
        &sys,
        &opts,
        &OrbitOptions::default(),
        &DVector::from_vec(vec![0.1, 0.0]),
        1,
        &[],
    )
    .unwrap();
    assert!(orbit.flow.events.len() >= 2);
    assert!(orbit.residual < 1e-12);
    let mut engine = Engine::new(&sys, &opts).unwrap();
    let x0 = orbit.x0.as_slice().to_vec();
    let scale = orbit.x0.amax();
    let mut fd = DMatrix::zeros(2, 2);
    // central differences: truncation ~h² |x‴| and round-off ~1e-16/h; h = 1e-5 of the
    // state gives ~1e-9 relative
    let h = 1e-5 * scale;
    for q in 0..2 {
        let mut xp = x0.clone();
        let mut xm = x0.clone();
        xp[q] += h;
        xm[q] -= h;
        let fp = engine.run(&xp, 1, &[], 0).unwrap();
        let fm = engine.run(&xm, 1, &[], 0).unwrap();
        for p in 0..2 {
            fd[(p, q)] = (fp.x_end[p] - fm.x_end[p]) / (2.0 * h);
        }
    }
    let err = (&orbit.flow.phi - &fd).amax() / fd.amax();
    std::println!(
        "events {}, |Φ − FD|/|FD| = {err:e}",
        orbit.flow.events.len()
    );
    assert!(err < 1e-7, "saltation monodromy vs FD: {err:e}");
    engine.saltation = false;
    let bare = engine.run(&x0, 1, &[], 0).unwrap();
    let err_bare = (&bare.phi - &fd).amax() / fd.amax();
    std::println!("without saltation {err_bare:e}");
    assert!(err_bare > 1e-2, "without saltation: {err_bare:e}");
}

#[test]
fn bad_input_is_an_error() {
    let sys = Sys {
        modes: vec![mathieu(30.0, 0.8, 0.3), mathieu(30.0, 0.8, 0.3)],
        thr: vec![0.0],
        w: vec![1.0, 0.0],
        e: (0.0, 0.0),
    };
    let opts = ShootingOptions::default();
    let x = DVector::from_vec(vec![0.0]);
    assert!(switched_flow(&sys, &opts, &x, 1, &[]).is_err());
    let x = DVector::from_vec(vec![f64::NAN, 0.0]);
    assert!(switched_flow(&sys, &opts, &x, 1, &[]).is_err());
    let x = DVector::from_vec(vec![0.0, 0.0]);
    assert!(switched_flow(&sys, &opts, &x, 0, &[]).is_err());
    let bad = Sys {
        thr: vec![f64::NAN],
        ..sys
    };
    assert!(switched_flow(&bad, &opts, &x, 1, &[]).is_err());
}

/// The engine keeps the solved stage systems of whole grid steps between periods and
/// flows: a flow over several periods, whose contact switches split different steps in
/// each period, is the same to the bit on an engine that has run before (every whole step
/// kept, every split one solved) as on a fresh one, and [`Engine::advance`] ends where
/// [`Engine::run`] does.
#[test]
fn kept_steps_give_the_same_flow() {
    let sys = bilinear_oscillator();
    let opts = ShootingOptions::default();
    let outputs = vec![vec![1.0, 0.0]];
    let mut used = Engine::new(&sys, &opts).unwrap();
    let warm = used.run(&[0.3, -0.2], 6, &outputs, 4).unwrap();
    assert!(warm.events.len() >= 6, "{} switches", warm.events.len());
    for x0 in [[0.1, 0.0], [-0.05, 0.4], [0.3, -0.2]] {
        let again = used.run(&x0, 5, &outputs, 4).unwrap();
        let fresh = Engine::new(&sys, &opts)
            .unwrap()
            .run(&x0, 5, &outputs, 4)
            .unwrap();
        assert_eq!(again.x_end, fresh.x_end);
        assert_eq!(again.phi, fresh.phi);
        assert_eq!(again.events, fresh.events);
        assert_eq!(again.harmonics, fresh.harmonics);
        assert_eq!(again.min_switching, fresh.min_switching);
        assert_eq!(used.advance(&x0, 5).unwrap(), fresh.x_end.as_slice());
    }
}
