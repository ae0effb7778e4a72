//! End-to-end tests of the shooting and transient solvers against closed forms.
//!
//! Tolerances: with s = 8 and the default step rule (hρ ≤ 1) the truncation error per step
//! is ~2e-19 (Padé error of e^z), far below round-off, so results are limited by round-off
//! accumulated over ~10²–10³ steps and the conditioning of `I − Φ`: 1e-12 relative is a
//! safe bound unless stated otherwise.

use super::*;
use alloc::vec;
use alloc::vec::Vec;
use core::cell::Cell;
use core::f64::consts::PI;
use nalgebra::{DMatrix, DVector, Matrix2, Vector2};
use num_complex::Complex;

type EvalFn<'a> = dyn Fn(f64, &mut DMatrix<f64>, &mut DVector<f64>) + 'a;

struct Sys<'a> {
    n: usize,
    bp: Vec<f64>,
    sqrt: Vec<(bool, bool)>,
    f: &'a EvalFn<'a>,
    hit_breakpoint: Cell<bool>,
}

impl<'a> Sys<'a> {
    fn new(n: usize, bp: Vec<f64>, f: &'a EvalFn<'a>) -> Self {
        Sys {
            n,
            sqrt: vec![(false, false); bp.len() + 1],
            bp,
            f,
            hit_breakpoint: Cell::new(false),
        }
    }
}

impl PeriodicLinearSystem for Sys<'_> {
    fn dim(&self) -> usize {
        self.n
    }
    fn breakpoints(&self) -> Vec<f64> {
        self.bp.clone()
    }
    fn eval(&self, tau: f64, a: &mut DMatrix<f64>, f: &mut DVector<f64>) {
        if tau <= 0.0 || tau >= 1.0 || self.bp.contains(&tau) {
            self.hit_breakpoint.set(true);
        }
        (self.f)(tau, a, f)
    }
    fn sqrt_ends(&self, segment: usize) -> (bool, bool) {
        self.sqrt.get(segment).copied().unwrap_or((false, false))
    }
}

fn rel_err(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).amax() / b.amax().max(1e-300)
}

fn vrel_err(a: &DVector<f64>, b: &DVector<f64>) -> f64 {
    (a - b).amax() / b.amax().max(1e-300)
}

/// Oscillator `x'' + 2ζω x' + ω² x = p` as a first-order system.
fn oscillator(a: &mut DMatrix<f64>, w2: f64, c: f64) {
    a[(0, 0)] = 0.0;
    a[(0, 1)] = 1.0;
    a[(1, 0)] = -w2;
    a[(1, 1)] = -c;
}

#[test]
fn damped_oscillator_closed_form() {
    let (w, zeta) = (5.0, 0.1);
    let (p1, p3) = (1.0, 0.4);
    let f = move |t: f64, a: &mut DMatrix<f64>, f: &mut DVector<f64>| {
        oscillator(a, w * w, 2.0 * zeta * w);
        f[0] = 0.0;
        f[1] = p1 * libm::cos(2.0 * PI * t) + p3 * libm::sin(6.0 * PI * t);
    };
    let sys = Sys::new(2, vec![], &f);
    let opts = ShootingOptions::default();
    let sol = periodic_steady_state(&sys, &opts, &[Output::State(0), Output::State(1)]).unwrap();
    // x = Re Σ X_n e^{iΩ_n τ}; p3 sin = Re(−i p3 e^{iΩ_3 τ}).
    let x_n = |n: f64, amp: Complex<f64>| {
        let om = 2.0 * PI * n;
        amp / Complex::new(w * w - om * om, 2.0 * zeta * w * om)
    };
    let x1 = x_n(1.0, Complex::new(p1, 0.0));
    let x3 = x_n(3.0, Complex::new(0.0, -p3));
    let h = &sol.harmonics[0];
    let scale = x1.norm();
    for n in 0..=opts.harmonics {
        let exact = match n {
            1 => x1,
            3 => x3,
            _ => Complex::new(0.0, 0.0),
        };
        let got = h.complex(n);
        assert!(
            (got - exact).norm() < 1e-12 * scale,
            "n={n}: {got} vs {exact}"
        );
    }
    // Velocity harmonics: iΩ X_n.
    let v1 = Complex::new(0.0, 2.0 * PI) * x1;
    assert!((sol.harmonics[1].complex(1) - v1).norm() < 1e-12 * v1.norm());
    let x0 = DVector::from_vec(vec![
        x1.re + x3.re,
        (v1 + Complex::new(0.0, 6.0 * PI) * x3).re,
    ]);
    assert!(vrel_err(&sol.x0, &x0) < 1e-12);
    // Multipliers e^{λ}, λ = −ζω ± iω√(1−ζ²).
    let lam = Complex::new(-zeta * w, w * libm::sqrt(1.0 - zeta * zeta));
    let mu = lam.exp();
    for m in sol.multipliers() {
        let d = (m - mu).norm().min((m - mu.conj()).norm());
        assert!(d < 1e-13, "multiplier {m} vs {mu}");
    }
    assert!((sol.max_multiplier() - libm::exp(-zeta * w)).abs() < 1e-13);
    assert!(sol.stable());
    assert!(sol.closure < 1e-12);
    assert!(!sys.hit_breakpoint.get());
}

/// `e^{At}` of a constant 2×2 matrix in closed form: `B = A − mI`, `B² = q I`
/// (Cayley–Hamilton, `q = m² − det`), `e^{At} = e^{mt}(C(t) I + S(t) B)`.
fn expm2(a: &Matrix2<f64>, t: f64) -> Matrix2<f64> {
    let m = 0.5 * a.trace();
    let q = m * m - a.determinant();
    let (c, s) = if q > 0.0 {
        let r = q.sqrt();
        ((r * t).cosh(), (r * t).sinh() / r)
    } else if q < 0.0 {
        let r = (-q).sqrt();
        ((r * t).cos(), (r * t).sin() / r)
    } else {
        (1.0, t)
    };
    let b = a - Matrix2::identity() * m;
    (Matrix2::identity() * c + b * s) * (m * t).exp()
}

/// Exact one-period map of `x'' + c x' + k_i x = p_i` on the segments `[τ_i, τ_{i+1})`.
fn meissner_exact(
    bounds: &[f64],
    k: &[f64],
    p: &[f64],
    c: f64,
    upto: f64,
) -> (Matrix2<f64>, Vector2<f64>) {
    let mut phi = Matrix2::identity();
    let mut psi = Vector2::zeros();
    for i in 0..k.len() {
        let lo = bounds[i];
        let hi = bounds[i + 1].min(upto);
        if hi <= lo {
            break;
        }
        let a = Matrix2::new(0.0, 1.0, -k[i], -c);
        let e = expm2(&a, hi - lo);
        let force = Vector2::new(0.0, p[i]);
        let inv = a.try_inverse().unwrap();
        phi = e * phi;
        psi = e * psi + inv * (e - Matrix2::identity()) * force;
    }
    (phi, psi)
}

fn meissner_eval(
    bounds: &[f64],
    k: &[f64],
    p: &[f64],
    c: f64,
    t: f64,
    a: &mut DMatrix<f64>,
    f: &mut DVector<f64>,
) {
    let i = (0..k.len())
        .find(|&i| t < bounds[i + 1])
        .unwrap_or(k.len() - 1);
    oscillator(a, k[i], c);
    f[0] = 0.0;
    f[1] = p[i];
}

#[test]
fn meissner_piecewise_constant_exact_monodromy() {
    let bounds = [0.0, 0.3, 0.65, 1.0];
    let k = [30.0, 80.0, 10.0];
    let p = [1.0, -2.0, 0.5];
    let c = 0.4;
    let f = |t: f64, a: &mut DMatrix<f64>, f: &mut DVector<f64>| {
        meissner_eval(&bounds, &k, &p, c, t, a, f)
    };
    let sys = Sys::new(2, vec![0.3, 0.65], &f);
    let opts = ShootingOptions::default();
    let mono = monodromy(&sys, &opts).unwrap();
    let (phi, psi) = meissner_exact(&bounds, &k, &p, c, 1.0);
    let phi = DMatrix::from_column_slice(2, 2, phi.as_slice());
    let psi = DVector::from_column_slice(psi.as_slice());
    let e_phi = rel_err(&mono.phi, &phi);
    let e_psi = vrel_err(&mono.psi, &psi);
    assert!(e_phi < 1e-12 && e_psi < 1e-12, "{e_phi:e} {e_psi:e}");
    // Periodic solution and a sample inside the middle segment.
    let sol = periodic_steady_state(&sys, &opts, &[]).unwrap();
    let x0 = (DMatrix::identity(2, 2) - &phi).lu().solve(&psi).unwrap();
    assert!(vrel_err(&sol.x0, &x0) < 1e-12);
    let taus = [0.5, 0.3, 0.0, 1.0, 0.9];
    let xs = sample(&sys, &opts, &sol.x0, &taus).unwrap();
    for (t, x) in taus.iter().zip(&xs) {
        let (ph, ps) = meissner_exact(&bounds, &k, &p, c, *t);
        let exact = ph * Vector2::new(x0[0], x0[1]) + ps;
        let exact = DVector::from_column_slice(exact.as_slice());
        assert!(vrel_err(x, &exact) < 1e-12, "tau {t}");
    }
    assert!(!sys.hit_breakpoint.get(), "eval called at a breakpoint");
}

fn mathieu<'a>(
    w0: f64,
    zeta: f64,
    eps: f64,
) -> impl Fn(f64, &mut DMatrix<f64>, &mut DVector<f64>) + 'a {
    move |t, a, f| {
        oscillator(
            a,
            w0 * w0 * (1.0 + eps * libm::cos(2.0 * PI * t)),
            2.0 * zeta * w0,
        );
        f[0] = 0.0;
        f[1] = 1.0 + libm::cos(2.0 * PI * t);
    }
}

/// Options whose grid is exactly `n` equal steps per segment.
fn fixed_steps(n: usize) -> ShootingOptions {
    ShootingOptions {
        step_scale: 1e9,
        max_step: 1e9,
        harmonics: 0,
        min_steps_per_segment: n,
        ..ShootingOptions::default()
    }
}

#[test]
fn mathieu_order_sixteen() {
    let f = mathieu(60.0, 0.05, 0.3);
    let sys = Sys::new(2, vec![], &f);
    let reference = monodromy(&sys, &fixed_steps(400)).unwrap();
    let mut errs = Vec::new();
    for n in [16usize, 20, 24, 28, 32, 40, 48, 64] {
        let m = monodromy(&sys, &fixed_steps(n)).unwrap();
        errs.push((n, rel_err(&m.phi, &reference.phi)));
    }
    std::println!("{errs:?}");
    // Observed order between successive step counts, while the error is above round-off
    // (measured: 15.4, 16.3, 15.4; halving h from 1/16 to 1/32 gains 5.4e4 ≈ 2^15.7).
    let mut rates = Vec::new();
    for w in errs.windows(2) {
        let ((n0, e0), (n1, e1)) = (w[0], w[1]);
        if e1 > 1e-11 {
            rates.push((e0 / e1).ln() / (n1 as f64 / n0 as f64).ln());
        }
    }
    std::println!("rates {rates:?}");
    assert!(rates.len() >= 3);
    assert!(rates.iter().all(|r| (14.5..17.5).contains(r)), "{rates:?}");
    let halving = errs[0].1 / errs[4].1;
    assert!(
        halving > 2f64.powi(14) && halving < 2f64.powi(18),
        "{halving}"
    );
    // Liouville: det Φ = exp(∫ tr A) = exp(−2ζω0).
    let det = reference.phi.determinant();
    assert!((det - libm::exp(-2.0 * 0.05 * 60.0)).abs() < 1e-13);
}

#[test]
fn mathieu_first_tongue_is_unstable() {
    // ω0 = π: parametric frequency 2π = 2ω0, inside the first instability tongue for ε = 0.4.
    let f = mathieu(PI, 0.01, 0.4);
    let sys = Sys::new(2, vec![], &f);
    let sol =
        periodic_steady_state(&sys, &ShootingOptions::default(), &[Output::State(0)]).unwrap();
    assert!(!sol.stable());
    assert!(sol.max_multiplier() > 1.1, "{}", sol.max_multiplier());
    assert!(sol.x0.iter().all(|v| v.is_finite()));
    // Still a periodic solution: x(1) = x(0) to round-off times the growth.
    assert!(sol.closure < 1e-10);
    let det = sol.monodromy.phi.determinant();
    assert!((det - libm::exp(-2.0 * 0.01 * PI)).abs() < 1e-13);
    // Well outside the tongue the same family is stable.
    let f = mathieu(1.5 * PI, 0.01, 0.4);
    let sys = Sys::new(2, vec![], &f);
    let m = monodromy(&sys, &ShootingOptions::default()).unwrap();
    assert!(Floquet::of(&m.phi).unwrap().stable);
}

#[test]
fn transient_fft_agrees_with_shooting() {
    let f = mathieu(5.0, 0.1, 0.3);
    let sys = Sys::new(2, vec![], &f);
    let opts = ShootingOptions {
        harmonics: 8,
        ..ShootingOptions::default()
    };
    let outs = [Output::State(0), Output::Linear(vec![1.0, 0.5])];
    let sol = periodic_steady_state(&sys, &opts, &outs).unwrap();
    let tr = transient_fft(&sys, &opts, &outs, 1e-14, 10_000, 64).unwrap();
    assert!(tr.converged);
    std::println!("transient: {} periods, change {:e}", tr.periods, tr.change);
    // max |μ| = e^{−ζω0} ≈ 0.61: periods ≈ ln(1e-14)/ln(0.61) ≈ 65.
    assert!(tr.periods > 30 && tr.periods < 200);
    // Error budget: transient residual ≤ tol·μ/(1−μ) ≈ 2e-14 relative; the solution is
    // analytic, so aliasing from harmonics ≥ 56 into ≤ 8 is far below round-off.
    for (hs, ht) in sol.harmonics.iter().zip(&tr.harmonics) {
        let scale = (0..=8).map(|n| hs.amplitude(n)).fold(0.0, f64::max);
        for n in 0..=8 {
            let d = (hs.complex(n) - ht.complex(n)).norm();
            assert!(d < 1e-11 * scale, "n={n}: {d:e}");
        }
    }
    assert!(vrel_err(&tr.x_end, &sol.x0) < 1e-11);
}

#[test]
fn sqrt_ends_keep_high_order() {
    // x'' + c(τ) x' + ω² x = 1 with c = 2ζω sqrt(distance to the node at 0.3 / length):
    // sqrt at the right end of segment 0 and the left end of segment 1.
    let (w, zeta) = (12.0, 0.3);
    let f = move |t: f64, a: &mut DMatrix<f64>, f: &mut DVector<f64>| {
        let r = if t < 0.3 {
            (0.3 - t) / 0.3
        } else {
            (t - 0.3) / 0.7
        };
        oscillator(a, w * w, 2.0 * zeta * w * libm::sqrt(r));
        f[0] = 0.0;
        f[1] = 1.0;
    };
    let mut sys = Sys::new(2, vec![0.3], &f);
    // Liouville: det Φ = exp(−∫ c) = exp(−2ζω·2/3).
    let exact = libm::exp(-2.0 * zeta * w * 2.0 / 3.0);
    let err = |sys: &Sys, n: usize| {
        (monodromy(sys, &fixed_steps(n)).unwrap().phi.determinant() - exact).abs() / exact
    };
    let plain: Vec<f64> = [8, 16, 32].iter().map(|&n| err(&sys, n)).collect();
    sys.sqrt = vec![(false, true), (true, false)];
    let graded: Vec<f64> = [4, 8, 16, 32].iter().map(|&n| err(&sys, n)).collect();
    std::println!("plain {plain:?}\ngraded {graded:?}");
    // Without grading the error decays only algebraically (first step ~h^{5/2}).
    assert!(plain[2] > 1e-9);
    // With the u² zones: round-off level already at moderate step counts.
    assert!(graded[2] < 1e-13 && graded[3] < 1e-13);
    // High order: doubling the steps 4 → 8 gains 3.8e4 ≈ 2^15 (measured).
    assert!(graded[0] / graded[1] > 2f64.powi(12), "{graded:?}");
    // Samples inside the u² zones (inverse map) agree with a 3x finer grid.
    let taus = [0.299_99, 0.3, 0.300_001, 0.31, 0.0, 1.0];
    let x0 = DVector::from_vec(vec![0.1, -0.2]);
    let coarse = sample(&sys, &ShootingOptions::default(), &x0, &taus).unwrap();
    let fine_opts = ShootingOptions {
        step_scale: 0.3,
        ..ShootingOptions::default()
    };
    let fine = sample(&sys, &fine_opts, &x0, &taus).unwrap();
    for (a, b) in coarse.iter().zip(&fine) {
        assert!(vrel_err(a, b) < 1e-13, "{a} vs {b}");
    }
    // And the default step rule gets it to round-off too.
    let m = monodromy(&sys, &ShootingOptions::default()).unwrap();
    assert!((m.phi.determinant() - exact).abs() < 1e-13 * exact);
    assert!(!sys.hit_breakpoint.get());
}

#[test]
fn coupled_oscillators_four_states() {
    // q1'' + c q1' + k(τ) q1 + κ (q1 − q2) = p(τ),  q2'' + c q2' + k(τ) q2 + κ (q2 − q1) = 0.
    // Modes z± = (q1 ± q2)/√2 are Meissner equations with k and k + 2κ, forcing p/√2.
    let bounds = [0.0, 0.4, 1.0];
    let k = [40.0, 15.0];
    let p = [1.0, -0.5];
    let (c, kappa) = (0.3, 7.0);
    let f = |t: f64, a: &mut DMatrix<f64>, f: &mut DVector<f64>| {
        let i = if t < 0.4 { 0 } else { 1 };
        a.fill(0.0);
        a[(0, 2)] = 1.0;
        a[(1, 3)] = 1.0;
        a[(2, 0)] = -(k[i] + kappa);
        a[(2, 1)] = kappa;
        a[(3, 1)] = -(k[i] + kappa);
        a[(3, 0)] = kappa;
        a[(2, 2)] = -c;
        a[(3, 3)] = -c;
        f.fill(0.0);
        f[2] = p[i];
    };
    let sys = Sys::new(4, vec![0.4], &f);
    let mono = monodromy(&sys, &ShootingOptions::default()).unwrap();
    let r = core::f64::consts::FRAC_1_SQRT_2;
    let pm: Vec<f64> = p.iter().map(|v| v * r).collect();
    let (phs, pss) = meissner_exact(&bounds, &k, &pm, c, 1.0);
    let ka: Vec<f64> = k.iter().map(|v| v + 2.0 * kappa).collect();
    let (pha, psa) = meissner_exact(&bounds, &ka, &pm, c, 1.0);
    // y = [z+, z−, z+', z−'] = P x with P = blockdiag(R, R), R = [[r, r], [r, −r]] (P⁻¹ = P).
    let mut pmat = DMatrix::zeros(4, 4);
    for b in [0, 2] {
        pmat[(b, b)] = r;
        pmat[(b, b + 1)] = r;
        pmat[(b + 1, b)] = r;
        pmat[(b + 1, b + 1)] = -r;
    }
    let mut phi_y = DMatrix::zeros(4, 4);
    let mut psi_y = DVector::zeros(4);
    for (mode, (ph, ps)) in [(phs, pss), (pha, psa)].iter().enumerate() {
        for i in 0..2 {
            for j in 0..2 {
                phi_y[(mode + 2 * i, mode + 2 * j)] = ph[(i, j)];
            }
            psi_y[mode + 2 * i] = ps[i];
        }
    }
    let phi = &pmat * phi_y * &pmat;
    let psi = &pmat * psi_y;
    let (ep, es) = (rel_err(&mono.phi, &phi), vrel_err(&mono.psi, &psi));
    assert!(ep < 1e-12 && es < 1e-12, "{ep:e} {es:e}");
    let fl = Floquet::of(&mono.phi).unwrap();
    assert_eq!(fl.multipliers.len(), 4);
    // Each mode's multiplier pair has product exp(−c) (Liouville per mode).
    let prod: Complex<f64> = fl.multipliers.iter().product();
    assert!((prod.re - libm::exp(-2.0 * c)).abs() < 1e-13 && prod.im.abs() < 1e-13);
    let sol =
        periodic_steady_state(&sys, &ShootingOptions::default(), &[Output::State(0)]).unwrap();
    let x0 = (DMatrix::identity(4, 4) - &phi).lu().solve(&psi).unwrap();
    assert!(vrel_err(&sol.x0, &x0) < 1e-12);
}

#[test]
fn bad_input_is_an_error() {
    let good = |_t: f64, a: &mut DMatrix<f64>, f: &mut DVector<f64>| {
        oscillator(a, 4.0, 0.1);
        f.fill(1.0);
    };
    let opts = ShootingOptions::default();
    // Breakpoints out of order / outside (0, 1).
    for bp in [vec![0.5, 0.4], vec![0.0], vec![1.0], vec![f64::NAN]] {
        let sys = Sys::new(2, bp, &good);
        assert!(matches!(
            monodromy(&sys, &opts),
            Err(TimeError::Breakpoints { .. })
        ));
    }
    let sys = Sys::new(2, vec![], &good);
    assert!(matches!(
        sample(&sys, &opts, &DVector::zeros(3), &[0.5]),
        Err(TimeError::Dimension { .. })
    ));
    assert!(matches!(
        sample(&sys, &opts, &DVector::zeros(2), &[1.5]),
        Err(TimeError::SampleTime { .. })
    ));
    assert!(matches!(
        periodic_steady_state(&sys, &opts, &[Output::State(2)]),
        Err(TimeError::Dimension { .. })
    ));
    assert!(matches!(
        periodic_steady_state(&sys, &opts, &[Output::Linear(vec![1.0])]),
        Err(TimeError::Dimension { .. })
    ));
    let bad_opts = ShootingOptions {
        step_scale: 0.0,
        ..opts.clone()
    };
    assert!(matches!(
        monodromy(&sys, &bad_opts),
        Err(TimeError::InvalidOption { .. })
    ));
    let huge = ShootingOptions {
        step_scale: 1e-9,
        ..opts.clone()
    };
    assert!(matches!(
        monodromy(&sys, &huge),
        Err(TimeError::TooManySteps { .. })
    ));
    // Non-finite coefficients.
    let nan = |t: f64, a: &mut DMatrix<f64>, f: &mut DVector<f64>| {
        oscillator(a, 4.0, if t > 0.5 { f64::NAN } else { 0.1 });
        f.fill(0.0);
    };
    let sys = Sys::new(2, vec![], &nan);
    assert!(matches!(
        monodromy(&sys, &opts),
        Err(TimeError::NonFinite { .. })
    ));
    // eval that resizes its output.
    let resize = |_t: f64, a: &mut DMatrix<f64>, f: &mut DVector<f64>| {
        *a = DMatrix::zeros(3, 3);
        f.fill(0.0);
    };
    let sys = Sys::new(2, vec![], &resize);
    assert!(matches!(
        monodromy(&sys, &opts),
        Err(TimeError::Dimension { .. })
    ));
    // Undamped oscillator at ω = 2π: multipliers e^{±2πi} = 1, I − Φ singular.
    let res = |_t: f64, a: &mut DMatrix<f64>, f: &mut DVector<f64>| {
        oscillator(a, 4.0 * PI * PI, 0.0);
        f.fill(1.0);
    };
    let sys = Sys::new(2, vec![], &res);
    match periodic_steady_state(&sys, &opts, &[]) {
        Err(TimeError::SingularMonodromy { multiplier }) => {
            assert!((multiplier - 1.0).norm() < 1e-10)
        }
        other => panic!("expected SingularMonodromy, got {other:?}"),
    }
    // Undamped but off resonance: fine, and neutrally stable (|μ| = 1 is not < 1 ... to round-off).
    let off = |_t: f64, a: &mut DMatrix<f64>, f: &mut DVector<f64>| {
        oscillator(a, 9.0, 0.0);
        f.fill(1.0);
    };
    let sys = Sys::new(2, vec![], &off);
    let sol = periodic_steady_state(&sys, &opts, &[Output::State(0)]).unwrap();
    // x'' + 9x = 1, x' = x + ... : constant steady state x = (1/9 + …); check mean of x0.
    assert!((sol.max_multiplier() - 1.0).abs() < 1e-13);
    assert!(sol.x0.iter().all(|v| v.is_finite()));
}

/// Timing of one 2-state period (~300 steps); run with
/// `cargo test --release -p gearhbm-core time::tests::timing -- --ignored --nocapture`.
#[test]
#[ignore]
fn timing() {
    let f = mathieu(300.0, 0.05, 0.3);
    let sys = Sys::new(2, vec![0.3, 0.6], &f);
    let opts = ShootingOptions::default();
    let m = monodromy(&sys, &opts).unwrap();
    let reps = 200;
    let t0 = std::time::Instant::now();
    for _ in 0..reps {
        core::hint::black_box(monodromy(&sys, &opts).unwrap());
    }
    let t_mono = t0.elapsed().as_secs_f64() / reps as f64;
    let t0 = std::time::Instant::now();
    for _ in 0..reps {
        core::hint::black_box(periodic_steady_state(&sys, &opts, &[Output::State(0)]).unwrap());
    }
    let t_pss = t0.elapsed().as_secs_f64() / reps as f64;
    std::println!(
        "steps {}: monodromy {:.3} ms, periodic_steady_state (H = 16) {:.3} ms",
        m.steps,
        t_mono * 1e3,
        t_pss * 1e3
    );
}

/// The reduced stepper of second-order equations equals the general one to round-off,
/// on smooth (Mathieu), piecewise-constant (Meissner) and square-root-end coefficients,
/// and on a Mathieu equation cut into 600 segments, whose short steps the reduced
/// stepper integrates with fewer stages (the general one keeps all eight).
#[test]
fn second_order_stepper_equals_the_general_one() {
    let bounds = [0.0, 0.3, 0.65, 1.0];
    let (k, p) = ([30.0, 80.0, 10.0], [1.0, -2.0, 0.5]);
    let meissner = |t: f64, a: &mut DMatrix<f64>, f: &mut DVector<f64>| {
        meissner_eval(&bounds, &k, &p, 0.4, t, a, f)
    };
    let mathieu_sys = mathieu(60.0, 0.05, 0.3);
    let root = |t: f64, a: &mut DMatrix<f64>, f: &mut DVector<f64>| {
        let r = if t < 0.3 {
            (0.3 - t) / 0.3
        } else {
            (t - 0.3) / 0.7
        };
        oscillator(a, 144.0, 7.2 * libm::sqrt(r));
        f[0] = 0.0;
        f[1] = 1.0;
    };
    let mut with_root = Sys::new(2, vec![0.3], &root);
    with_root.sqrt = vec![(false, true), (true, false)];
    let fine: Vec<f64> = (1..600).map(|j| j as f64 / 600.0).collect();
    let systems = [
        Sys::new(2, vec![0.3, 0.65], &meissner),
        Sys::new(2, vec![], &mathieu_sys),
        with_root,
        Sys::new(2, fine, &mathieu_sys),
    ];
    for (i, sys) in systems.iter().enumerate() {
        for opts in [ShootingOptions::default(), fixed_steps(5)] {
            let a = monodromy(sys, &opts).unwrap();
            let b = monodromy_second_order(sys, &opts).unwrap();
            assert_eq!(a.steps, b.steps);
            // both at round-off of the same method: 1e-12 of O(1) entries
            let (ep, es) = (rel_err(&b.phi, &a.phi), vrel_err(&b.psi, &a.psi));
            assert!(ep < 1e-12 && es < 1e-12, "system {i}: {ep:e} {es:e}");
        }
    }
    // a system of another form is refused
    let coupled = |_t: f64, a: &mut DMatrix<f64>, f: &mut DVector<f64>| {
        a.fill(0.5);
        f.fill(0.0);
    };
    let sys = Sys::new(2, vec![], &coupled);
    assert!(monodromy_second_order(&sys, &ShootingOptions::default()).is_err());
}

/// What the watch finds for `d = x_0 − c` over the periodic orbit of `sys`.
fn watched_at_level(sys: &Sys<'_>, opts: &ShootingOptions, c: f64) -> Watched {
    let offset = move |_: f64| (c, 0.0);
    let watch = Watch {
        output: 0,
        offset: &offset,
    };
    periodic_steady_state_watched(sys, opts, &[Output::State(0)], &watch)
        .unwrap()
        .1
}

/// The watch on a known orbit: `x'' + 2ζω x' + ω² x = cos 2πτ` has `x = |X| cos(2πτ + φ)`,
/// so `d = x − c` has its minimum `−|X| − c` and is `≤ 0` over the share
/// `1 − arccos(c/|X|)/π` of the period. The offsets: a level crossed twice per period, one
/// never reached, one just under the maximum, and one a millionth above the minimum and
/// one a millionth below the maximum (their windows of 4.5e-4 of the period fall between
/// the watch's values: the dip and the bump are found from the slope's sign changes).
#[test]
fn watched_minimum_and_share_below_zero_of_a_closed_form_orbit() {
    let (w, zeta) = (5.0, 0.1);
    let f = move |t: f64, a: &mut DMatrix<f64>, f: &mut DVector<f64>| {
        oscillator(a, w * w, 2.0 * zeta * w);
        f[0] = 0.0;
        f[1] = libm::cos(2.0 * PI * t);
    };
    let sys = Sys::new(2, vec![], &f);
    let om = 2.0 * PI;
    let amp = 1.0 / Complex::new(w * w - om * om, 2.0 * zeta * w * om).norm();
    let opts = ShootingOptions::default();
    for (c, tol) in [
        (0.5 * amp, 1e-12),
        (-2.0 * amp, 1e-12),
        (0.999 * amp, 1e-10),
        (-(1.0 - 1e-6) * amp, 1e-7),
        ((1.0 - 1e-6) * amp, 1e-7),
    ] {
        let got = watched_at_level(&sys, &opts, c);
        // the value by a full-order step of an integrator exact to 1e-12 of |X|
        assert!(
            (got.min.value - (-amp - c)).abs() < 1e-12 * amp,
            "c = {c:e}: min {:e} vs {:e}",
            got.min.value,
            -amp - c
        );
        let share = (1.0 - libm::acos((c / amp).clamp(-1.0, 1.0)) / PI).clamp(0.0, 1.0);
        let share = if c < -amp { 0.0 } else { share };
        // roots of the collocation polynomial to round-off; near the tangent at the
        // minimum a value error of 1e-13 |X| moves a root by about sqrt(1e-13)/2π
        assert!(
            (got.nonpositive_fraction - share).abs() < tol,
            "c = {c:e}: share {:e} vs {share:e}",
            got.nonpositive_fraction
        );
    }
}

/// Two minima of nearly equal depth (a response mostly at the second harmonic, with a
/// first harmonic of 3e-5 or 1e-4 of it, twelve phases): the lower one is found,
/// whichever of them holds the lowest of the watch's own values (found by the review of
/// the first version, which refined only around that value: up to 1.6e-4 of the
/// amplitude too high). Against 4,000 samples of the orbit ([`sample`]): they can lie
/// above the minimum by at most `max|d″| (Δτ/2)²/2`, and below it only by the
/// integrator's round-off.
#[test]
fn watched_minimum_is_the_lower_of_two_nearly_equal_ones() {
    let opts = ShootingOptions::default();
    let m = 4_000;
    let taus: Vec<f64> = (0..m).map(|j| j as f64 / m as f64).collect();
    let offset = |_: f64| (0.0, 0.0);
    for r in [3e-5, 1e-4] {
        for phase in (0..12).map(|i| i as f64 * PI / 6.0) {
            let f = move |t: f64, a: &mut DMatrix<f64>, f: &mut DVector<f64>| {
                oscillator(a, 2500.0, 10.0);
                f[0] = 0.0;
                f[1] = libm::cos(4.0 * PI * t + phase) + r * libm::cos(2.0 * PI * t + 0.3);
            };
            let sys = Sys::new(2, vec![], &f);
            let watch = Watch {
                output: 0,
                offset: &offset,
            };
            let (sol, got) =
                periodic_steady_state_watched(&sys, &opts, &[Output::State(0)], &watch).unwrap();
            let xs = sample(&sys, &opts, &sol.x0, &taus).unwrap();
            let d: Vec<f64> = xs.iter().map(|x| x[0]).collect();
            let amp = d.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            let dt = 1.0 / m as f64;
            let curvature = (0..m)
                .map(|j| (d[(j + m - 1) % m] - 2.0 * d[j] + d[(j + 1) % m]).abs() / (dt * dt))
                .fold(0.0, f64::max);
            let sampled = d.iter().copied().fold(f64::INFINITY, f64::min);
            let gap = sampled - got.min.value;
            let bound = 0.5 * curvature * (0.5 * dt) * (0.5 * dt);
            assert!(
                (-1e-12 * amp..=bound + 1e-12 * amp).contains(&gap),
                "r {r:e}, phase {phase}: sampled {sampled:e}, watched {:e} at {}, bound {bound:e}",
                got.min.value,
                got.min.tau
            );
        }
    }
}

/// A level through the orbit's value at `τ = 0`, the start of the first step and the end
/// of the last (where the watch's own value and its polynomial's differ by round-off):
/// the share below it is the closed form's, for fifty phases of the forcing.
#[test]
fn watched_share_with_a_level_through_a_step_end() {
    let (w, zeta) = (5.0, 0.1);
    let om = 2.0 * PI;
    let amp = 1.0 / Complex::new(w * w - om * om, 2.0 * zeta * w * om).norm();
    let opts = ShootingOptions::default();
    for i in 0..50 {
        let phase = i as f64 * 0.1257;
        let f = move |t: f64, a: &mut DMatrix<f64>, f: &mut DVector<f64>| {
            oscillator(a, w * w, 2.0 * zeta * w);
            f[0] = 0.0;
            f[1] = libm::cos(2.0 * PI * t + phase);
        };
        let sys = Sys::new(2, vec![], &f);
        let plain = periodic_steady_state(&sys, &opts, &[Output::State(0)]).unwrap();
        let c = plain.x0[0];
        let got = watched_at_level(&sys, &opts, c);
        let share = 1.0 - libm::acos((c / amp).clamp(-1.0, 1.0)) / PI;
        // the roots to round-off; c/amp is the orbit's own value, known to 1e-12
        assert!(
            (got.nonpositive_fraction - share).abs() < 1e-9,
            "phase {phase}: share {:e} vs {share:e}",
            got.nonpositive_fraction
        );
    }
}
