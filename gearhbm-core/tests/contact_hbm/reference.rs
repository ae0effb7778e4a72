//! The nonlinear harmonic balance of the backlash model (docs/model.md §11) against an
//! independent time-domain reference: `crate::rk4`, an event-located fixed-step RK4 with
//! its own shooting, finite-difference monodromy and shooting continuation, written from
//! the equation of motion and sharing only the model's coefficient functions.
//!
//! Cases: nasa-like with `b_l = 0.1 mm` (single-sided impacts on the resonant branch,
//! coexisting orbits between its folds, period-2 orbits with back-flank impacts) and a
//! low-torque unequal pair with a static error and `b_l = 3 µm` (double-sided impacts,
//! four folds). Every test is heavy and runs in `--release` only.

use crate::rk4::{Reference, ShootingProblem, eig2};
use gearhbm_core::contact::branch::{
    AutoBranch, OrbitStability, SpeedBranch, SpeedBranchOptions, StabilityOracle, continue_speed,
    continue_speed_auto, continue_speed_from, continue_speed_lifted,
};
use gearhbm_core::contact::harmonic_balance::{BacklashHbm, resize, to_series};
use gearhbm_core::contact::shooting::{BacklashReference, OrbitGuess};
use gearhbm_core::contact::{Backlash, BacklashSolver, ContactDamping, Impact};
use gearhbm_core::continuation::{ContinuationOptions, continue_branch};
use gearhbm_core::hbm::SolverOptions;
use gearhbm_core::model::GearModel;
use gearhbm_core::series::Series;
use gearhbm_core::time::ShootingOptions;
use gearhbm_core::time::switched::OrbitOptions;
use nalgebra::DVector;

/// Uniform RK4 steps per mesh cycle of the orbit comparisons: the RK4 error is
/// `O((2π h f_n/f_mesh)⁴)` ≈ 1e-11 and the trapezoid rule on the samples, `O(h²)` because
/// `δ″` jumps, leaves ≈ 1e-7 of `|δ₁|` (measured: the error of the harmonic balance against
/// it stops falling at 1.3e-7).
const STEPS: usize = 4000;
/// The same for the fold comparisons, which need no Fourier coefficients.
const FOLD_STEPS: usize = 1000;
/// The accuracy requirement on mesh orders 0..4, relative to `|δ₁|`.
const ORDERS_TOLERANCE: f64 = 1e-4;
/// Fold speeds of the two methods, relative.
const FOLD_TOLERANCE: f64 = 1e-3;
/// Harmonic balance order of the branches (the automatic order picks 16–32 here).
const ORDER: usize = 32;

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

/// `max_{n=0..4} |δ_n − δ_n^ref| / |δ_1^ref|` over mesh orders (harmonic `n ν`).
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

fn series_of(h: &[(f64, f64)]) -> Series {
    let mut s = Series::zeros(h.len() - 1);
    s.mean = h[0].0;
    for (q, &(a, b)) in h.iter().enumerate().skip(1) {
        s.cos[q - 1] = a;
        s.sin[q - 1] = b;
    }
    s
}

/// Every orbit of `branch` at `rpm` (one per stretch of the branch that crosses it),
/// solved at that speed by Newton from the interpolated neighbours.
fn orbits_at(hbm: &BacklashHbm<'_>, branch: &SpeedBranch, rpm: f64) -> Vec<Series> {
    let t_c = hbm.model().mesh_period_rpm(rpm);
    let mut out = Vec::new();
    for w in branch.points.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if (a.speed_rpm - rpm) * (b.speed_rpm - rpm) > 0.0 || a.speed_rpm == b.speed_rpm {
            continue;
        }
        let f = (rpm - a.speed_rpm) / (b.speed_rpm - a.speed_rpm);
        let (da, db) = (
            DVector::from_vec(a.dte.to_vec()),
            DVector::from_vec(b.dte.to_vec()),
        );
        let guess = resize(&(&da + (&db - &da) * f), branch.order);
        let s = hbm.solve_from(branch.order, t_c, &guess).unwrap();
        out.push(to_series(&s.delta));
    }
    out
}

/// Compares one harmonic balance orbit with the reference orbit through its state:
/// mesh orders 0..4 within [`ORDERS_TOLERANCE`], the stability flag, the multipliers.
fn compare_orbit(
    model: &GearModel,
    law: &Backlash,
    hbm: &BacklashHbm<'_>,
    dte: &Series,
    nu: usize,
    rpm: f64,
) -> (f64, bool) {
    let r = Reference::new(
        model,
        law.backlash,
        law.damping == ContactDamping::Always,
        rpm,
        STEPS,
    );
    let x = r.periodic(initial_state(dte, nu), nu).unwrap_or_else(|| {
        panic!("{rpm}: the reference found no orbit near the harmonic balance one")
    });
    let h = r.harmonics(x, nu, 4 * nu);
    let err = error(dte, &h, nu);
    let mu = eig2(r.monodromy(x, nu));
    let st = OrbitStability::new(hbm).stability(dte, nu, rpm).unwrap();
    let ref_max = mu.iter().map(|(a, b)| a.hypot(*b)).fold(0.0, f64::max);
    println!(
        "{rpm:9.2} rpm ν={nu}: |δ₁| {:.5e}, error {err:.2e}, max|μ| {:.6} (reference {ref_max:.6})",
        h[nu].0.hypot(h[nu].1),
        st.max_multiplier
    );
    assert!(err < ORDERS_TOLERANCE, "{rpm}: error {err:.3e}");
    assert_eq!(
        st.stable,
        ref_max < 1.0,
        "{rpm}: stability {} vs reference {ref_max}",
        st.max_multiplier
    );
    // the multipliers follow the orbit's switching instants, which carry the harmonic
    // balance error (≈ 1e-5 here); the finite differences add ≈ 1e-6
    assert!(
        (st.max_multiplier - ref_max).abs() < 2e-3,
        "{rpm}: {} vs {ref_max}",
        st.max_multiplier
    );
    (err, st.stable)
}

/// The automatic order's branch at the CLI's default tolerance (1e-4) and maximum order
/// (256), without multipliers.
fn auto_branch(model: &GearModel, law: Backlash, from: f64, to: f64) -> AutoBranch {
    continue_speed_auto(
        model,
        law,
        1,
        None,
        from,
        to,
        1e-4,
        256,
        &SpeedBranchOptions::default(),
        None,
        &mut |_| true,
    )
    .unwrap()
}

/// The fold speeds of the reference's shooting continuation over the same speeds.
fn reference_folds(
    model: &GearModel,
    law: &Backlash,
    start: &Series,
    nu: usize,
    from: f64,
    to: f64,
) -> Vec<f64> {
    let scale = start.mean.abs().max(start.amplitude(nu));
    let mut p = ShootingProblem {
        model,
        backlash: law.backlash,
        damping_always: law.damping == ContactDamping::Always,
        steps: FOLD_STEPS,
        nu,
        scale,
        rpm_1: from,
    };
    let u0 = p.unknowns(initial_state(start, nu));
    let opts = ContinuationOptions {
        lambda_min: to.min(from) / from / 4.0,
        lambda_max: to.max(from) / from,
        direction: if to > from { 1.0 } else { -1.0 },
        step: 0.01,
        max_step: 0.05,
        max_turn: 0.2,
        tolerance: 1e-9,
        max_points: 2000,
        ..Default::default()
    };
    let b = continue_branch(&mut p, &u0, 1.0, &opts, &mut |_| true).unwrap();
    b.folds()
        .iter()
        .map(|&i| b.points[i].lambda * from)
        .collect()
}

fn compare_folds(hbm_folds: &[f64], reference: &[f64]) {
    println!("folds: harmonic balance {hbm_folds:.3?}, reference {reference:.3?}");
    assert_eq!(hbm_folds.len(), reference.len());
    for (a, b) in hbm_folds.iter().zip(reference) {
        assert!((a - b).abs() < FOLD_TOLERANCE * b, "fold {a} vs {b}");
    }
}

fn branch(hbm: &BacklashHbm<'_>, start: Option<&Series>, from: f64, to: f64) -> SpeedBranch {
    let mut oracle = OrbitStability::new(hbm);
    let opts = SpeedBranchOptions {
        order: ORDER,
        ..Default::default()
    };
    continue_speed_from(hbm, start, from, to, &opts, Some(&mut oracle), &mut |_| {
        true
    })
    .unwrap()
}

/// nasa-like, `b_l = 0.1 mm`: the resonant branch leans down to a fold near 9,400 rpm and
/// the non-resonant one ends at a fold near 13,800 rpm. At 12,000 rpm three orbits
/// coexist (stable, unstable, stable), at 15,500 and 17,000 rpm one period-1 orbit.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "release only: hundreds of reference periods"
)]
fn nasa_like_orbits_folds_and_stability() {
    let model = crate::fixtures::nasa_like();
    let law = Backlash::new(1e-4, ContactDamping::Contact).unwrap();
    let hbm = BacklashHbm::new(&model, law, ORDER, 1).unwrap();
    let b = branch(&hbm, None, 12000.0, 19000.0);
    let folds: Vec<f64> = b.folds().iter().map(|&i| b.points[i].speed_rpm).collect();
    assert_eq!(folds.len(), 2);
    let at = orbits_at(&hbm, &b, 12000.0);
    assert_eq!(at.len(), 3);
    let flags: Vec<bool> = at
        .iter()
        .map(|d| compare_orbit(&model, &law, &hbm, d, 1, 12000.0).1)
        .collect();
    assert_eq!(flags, [true, false, true]);
    for rpm in [15500.0, 17000.0] {
        let at = orbits_at(&hbm, &b, rpm);
        assert_eq!(at.len(), 1);
        compare_orbit(&model, &law, &hbm, &at[0], 1, rpm);
    }
    let reference = reference_folds(&model, &law, &b.points[0].dte, 1, 12000.0, 19000.0);
    compare_folds(&folds, &reference);
    // the same order carried up from the order-16 branch: its folds are the continued
    // ones to second order in the change between the orders (measured 7e-9), its
    // stability changes at them, and it starts and ends at the speeds asked for
    let mut oracle = OrbitStability::new(&hbm);
    let opts = SpeedBranchOptions {
        order: ORDER,
        ..Default::default()
    };
    let l = continue_speed_lifted(
        &hbm,
        None,
        12000.0,
        19000.0,
        &opts,
        Some(&mut oracle),
        &mut |_| true,
    )
    .unwrap();
    assert_eq!(l.order, ORDER);
    let lf: Vec<f64> = l.folds().iter().map(|&i| l.points[i].speed_rpm).collect();
    assert_eq!(lf.len(), folds.len());
    for (a, c) in lf.iter().zip(&folds) {
        assert!((a - c).abs() <= 1e-7 * c, "lifted fold {a} against {c}");
    }
    assert_eq!(l.points[0].speed_rpm, 12000.0);
    assert!((l.points.last().unwrap().speed_rpm - 19000.0).abs() <= 1e-9 * 19000.0);
    let flips = l
        .points
        .windows(2)
        .filter(|w| {
            w[0].stability.as_ref().map(|s| s.stable) != w[1].stability.as_ref().map(|s| s.stable)
        })
        .count();
    assert_eq!(flips, 2, "stability changes once at each fold");
    // the automatic order of the branch: its fold-speed estimates are not below the
    // true fold-speed errors (the reference's own error is ≈ (2π/1000)⁴ ≈ 2e-9)
    let auto = auto_branch(&model, law, 12000.0, 19000.0);
    assert!(auto.converged);
    let af = auto.branch.folds();
    assert_eq!(af.len(), reference.len());
    for (&i, r) in af.iter().zip(&reference) {
        let err = (auto.branch.points[i].speed_rpm - r).abs() / r;
        let est = auto.estimates[i].unwrap().speed_shift;
        println!(
            "auto order {}: fold {:.3} rpm, error {err:.2e}, estimate {est:.2e}",
            auto.branch.order, auto.branch.points[i].speed_rpm
        );
        assert!(
            est >= err - 1e-8,
            "fold {r}: estimate {est:.2e} below the error {err:.2e}"
        );
    }
}

/// The automatic order's solution (Newton or the homotopy from the linear one) is within
/// the tolerance of the reference, and its error estimate is not below its true error.
#[test]
#[cfg_attr(debug_assertions, ignore = "release only: reference periods")]
fn automatic_order_is_honest() {
    let model = crate::fixtures::nasa_like();
    let law = Backlash::new(1e-4, ContactDamping::Contact).unwrap();
    let solver = BacklashSolver::new(&model, law, &SolverOptions::default()).unwrap();
    for rpm in [12000.0, 14000.0, 15500.0, 17000.0, 18000.0] {
        let s = solver.solve(rpm).unwrap();
        let r = Reference::new(&model, law.backlash, false, rpm, STEPS);
        let x = r.periodic(initial_state(&s.solution.dte, 1), 1).unwrap();
        let err = error(&s.solution.dte, &r.harmonics(x, 1, 4), 1);
        let est = s.solution.error_estimate.unwrap();
        println!(
            "{rpm}: order {}, estimate {est:.2e}, error {err:.2e}, {:?}",
            s.solution.order, s.start
        );
        assert_eq!(s.solution.converged, Some(true));
        assert!(err < ORDERS_TOLERANCE, "{rpm}: {err}");
        // the reference's own floor is ≈ 1.3e-7 (see STEPS)
        assert!(
            est >= err - 2e-7,
            "{rpm}: estimate {est:.2e} below the error {err:.2e}"
        );
    }
}

/// The automatic order's per-point estimates at the points' own speeds are not below
/// the true error there, against the event shooting at the same speed (the RK4
/// reference's floor, about 1e-5 of `|δ₁|` with double-sided impacts and damping
/// "always", is above the errors compared here), on the stretches next
/// to the folds where the branch is steep and the change across the branch (its normal
/// distance) falls far below the error at fixed speed.
#[test]
#[cfg_attr(debug_assertions, ignore = "release only: reference periods")]
fn branch_estimates_at_fixed_speed_are_honest() {
    for (model, law, from, to) in [
        (
            crate::fixtures::nasa_like(),
            Backlash::new(1e-4, ContactDamping::Contact).unwrap(),
            12000.0,
            19000.0,
        ),
        (
            crate::fixtures::low_torque(),
            Backlash::new(3e-6, ContactDamping::Always).unwrap(),
            10000.0,
            22000.0,
        ),
    ] {
        let auto = auto_branch(&model, law, from, to);
        assert!(auto.converged);
        let b = &auto.branch;
        let shooting = BacklashReference::new(
            &model,
            law,
            ShootingOptions::default(),
            OrbitOptions::default(),
        )
        .unwrap();
        let folds: Vec<f64> = b.folds().iter().map(|&i| b.points[i].speed_rpm).collect();
        let orders: Vec<usize> = b.points.iter().map(|p| p.dte.harmonics()).collect();
        println!("{from}-{to}: orders {orders:?}");
        assert_eq!(b.order, *orders.iter().max().unwrap());
        let mut across_below = 0;
        for (i, p) in b.points.iter().enumerate() {
            let e = auto.estimates[i].unwrap();
            let dfold = folds
                .iter()
                .map(|f| (p.speed_rpm - f).abs() / f)
                .fold(f64::INFINITY, f64::min);
            // the steep stretches within 2 % of a fold, and every tenth point elsewhere
            let Some(fixed) = e.fixed_speed.filter(|_| dfold < 2e-2 || i % 10 == 0) else {
                continue;
            };
            let orbit = shooting
                .orbit(p.speed_rpm, &OrbitGuess::Series(p.dte.clone()), 1)
                .unwrap_or_else(|e| {
                    panic!("{}: no reference orbit near the point: {e}", p.speed_rpm)
                });
            let h: Vec<(f64, f64)> = (0..=4).map(|n| orbit.dte.coef(n)).collect();
            let err = error(&p.dte, &h, 1);
            println!(
                "{:9.2} rpm N={}: {dfold:.1e} from a fold, error {err:.2e}, at fixed speed {fixed:.2e}, across {:.2e}",
                p.speed_rpm, orders[i], e.change
            );
            // the event shooting is exact to far below 1e-9 of |δ₁| (Gauss–Legendre of
            // order 16, switching instants located as events)
            assert!(
                fixed >= err - 1e-9,
                "{}: estimate {fixed:.2e} below the error {err:.2e}",
                p.speed_rpm
            );
            assert!(
                err < ORDERS_TOLERANCE || e.near_fold,
                "{}: {err:.2e}",
                p.speed_rpm
            );
            across_below += usize::from(e.change < err);
        }
        // the case has teeth: the change across the branch alone would understate
        assert!(across_below > 0);
    }
}

/// The low-torque pair with `b_l = 3 µm`: the resonance strikes both flanks; four folds.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "release only: hundreds of reference periods"
)]
fn low_torque_double_sided_impacts() {
    let model = crate::fixtures::low_torque();
    let law = Backlash::new(3e-6, ContactDamping::Contact).unwrap();
    let hbm = BacklashHbm::new(&model, law, ORDER, 1).unwrap();
    let (from, to) = (10000.0, 22000.0);
    let b = branch(&hbm, None, from, to);
    let folds: Vec<f64> = b.folds().iter().map(|&i| b.points[i].speed_rpm).collect();
    assert_eq!(folds.len(), 4, "{folds:?}");
    assert!(
        b.points
            .iter()
            .any(|p| p.contact.impact == Impact::DoubleSided
                && p.stability.as_ref().is_some_and(|s| s.stable))
    );
    for rpm in [13000.0, 15500.0, 19000.0] {
        for d in orbits_at(&hbm, &b, rpm) {
            compare_orbit(&model, &law, &hbm, &d, 1, rpm);
        }
    }
    compare_folds(
        &folds,
        &reference_folds(&model, &law, &b.points[0].dte, 1, from, to),
    );
}

/// Long transients from several initial states end on the stable harmonic balance
/// orbits: at 12,000 rpm on either stable period-1 orbit, at 17,000 rpm on the period-1
/// orbit or on the period-2 orbit (ν = 2) — both attractors are reached.
#[test]
#[cfg_attr(debug_assertions, ignore = "release only: long transients")]
fn transients_end_on_the_stable_orbits() {
    let model = crate::fixtures::nasa_like();
    let law = Backlash::new(1e-4, ContactDamping::Contact).unwrap();
    let hbm1 = BacklashHbm::new(&model, law, ORDER, 1).unwrap();
    let hbm2 = BacklashHbm::new(&model, law, ORDER, 2).unwrap();
    let b = branch(&hbm1, None, 12000.0, 19000.0);
    let starts = [
        [-1e-4, 0.0],
        [-5e-5, 0.0],
        [0.0, 0.0],
        [6e-5, 0.0],
        [1e-5, 3e-4],
        [1e-5, -3e-4],
        [-8e-5, 5e-4],
    ];
    for rpm in [12000.0, 17000.0] {
        let mut stable: Vec<(Series, usize)> = orbits_at(&hbm1, &b, rpm)
            .into_iter()
            .filter(|d| {
                OrbitStability::new(&hbm1)
                    .stability(d, 1, rpm)
                    .unwrap()
                    .stable
            })
            .map(|d| (d, 1))
            .collect();
        let r = Reference::new(&model, law.backlash, false, rpm, 2000);
        let mut hits = vec![0; stable.len() + 1];
        for x0 in starts {
            let end = r.integrate(x0, 600).end;
            // period 1 or 2: the state after one more cycle tells
            let one = r.integrate(end, 1).end;
            let nu = if (one[0] - end[0]).abs() < 1e-9 * end[0].abs().max(1e-6) {
                1
            } else {
                2
            };
            let x = r.periodic(end, nu).unwrap();
            let h = r.harmonics(x, nu, 4 * nu);
            if nu == 2 && stable.iter().all(|(_, n)| *n == 1) {
                // the period-2 orbit by harmonic balance, seeded by this transient
                let t_c = model.mesh_period_rpm(rpm);
                let seed = resize(
                    &DVector::from_vec(series_of(&r.harmonics(x, 2, ORDER)).to_vec()),
                    ORDER,
                );
                let s = hbm2.solve_from(ORDER, t_c, &seed).unwrap();
                stable.push((to_series(&s.delta), 2));
                hits.push(0);
            }
            let k = stable
                .iter()
                .position(|(d, n)| *n == nu && error(d, &h, nu) < ORDERS_TOLERANCE)
                .unwrap_or_else(|| {
                    panic!("{rpm}: transient from {x0:?} (period {nu}) ends on no stable orbit")
                });
            hits[k] += 1;
        }
        println!(
            "{rpm}: attractors {:?} reached {hits:?} times",
            stable.iter().map(|s| s.1).collect::<Vec<_>>()
        );
        assert!(
            stable.len() >= 2 && hits[..stable.len()].iter().all(|&c| c > 0),
            "{rpm}: {hits:?}"
        );
    }
}

/// The period-2 orbits of nasa-like above ≈16,400 rpm: the harmonic balance at ν = 2,
/// seeded by a transient at 17,000 rpm, matches the reference orbit, and its branch turns
/// at a fold where the reference's shooting continuation of the period-2 orbit turns.
#[test]
#[cfg_attr(debug_assertions, ignore = "release only: reference periods")]
fn period_two_orbits_and_their_fold() {
    let model = crate::fixtures::nasa_like();
    let law = Backlash::new(1e-4, ContactDamping::Contact).unwrap();
    let hbm = BacklashHbm::new(&model, law, ORDER, 2).unwrap();
    let rpm = 17000.0;
    let r = Reference::new(&model, law.backlash, false, rpm, STEPS);
    let x = r.periodic(r.integrate([-1e-4, 0.0], 400).end, 2).unwrap();
    let seed = series_of(&r.harmonics(x, 2, ORDER));
    let mut oracle = OrbitStability::new(&hbm);
    let opts = SpeedBranchOptions {
        order: ORDER,
        ..Default::default()
    };
    // downwards to the fold and a little past it
    let mut after_fold = 0;
    let b = continue_speed_from(
        &hbm,
        Some(&seed),
        rpm,
        15000.0,
        &opts,
        Some(&mut oracle),
        &mut |p| {
            if after_fold > 0 || p.fold {
                after_fold += 1;
            }
            after_fold < 5
        },
    )
    .unwrap();
    let start = &b.points[0];
    assert_eq!(start.contact.impact, Impact::DoubleSided);
    compare_orbit(&model, &law, &hbm, &start.dte, 2, rpm);
    let folds: Vec<f64> = b.folds().iter().map(|&i| b.points[i].speed_rpm).collect();
    assert_eq!(folds.len(), 1);
    // the reference continuation from the same orbit, to the same fold
    let scale = start.dte.mean.abs().max(start.dte.amplitude(2));
    let mut p = ShootingProblem {
        model: &model,
        backlash: law.backlash,
        damping_always: false,
        steps: FOLD_STEPS,
        nu: 2,
        scale,
        rpm_1: rpm,
    };
    let u0 = p.unknowns(x);
    let mut seen = 0;
    let copts = ContinuationOptions {
        lambda_min: 15000.0 / rpm,
        lambda_max: 1.0,
        direction: -1.0,
        step: 0.01,
        max_step: 0.05,
        max_turn: 0.2,
        tolerance: 1e-9,
        ..Default::default()
    };
    let rb = continue_branch(&mut p, &u0, 1.0, &copts, &mut |q| {
        if seen > 0 || q.fold {
            seen += 1;
        }
        seen < 3
    })
    .unwrap();
    let rf: Vec<f64> = rb
        .folds()
        .iter()
        .map(|&i| rb.points[i].lambda * rpm)
        .collect();
    compare_folds(&folds, &rf);
    // past the fold the unstable period-2 orbits grow out of the period doubling of the
    // period-1 orbit where it still keeps contact (≈ 30,589 rpm, the start of the
    // parametric instability): the continuation reports that branch point and stops
    let whole =
        continue_speed_from(&hbm, Some(&seed), rpm, 15000.0, &opts, None, &mut |_| true).unwrap();
    let bp = whole.branch_point.expect("branch point");
    println!("period-2 branch meets the period-1 orbit at {bp:.3} rpm");
    let linear = gearhbm_core::solver::Solver::new(&model, SolverOptions::default()).unwrap();
    let min_re = |r: f64| {
        linear
            .stability(r)
            .unwrap()
            .multipliers
            .iter()
            .map(|z| z.re)
            .fold(f64::INFINITY, f64::min)
    };
    // there the linear model's multiplier passes −1 (to the continuation's fold tolerance)
    assert!((min_re(bp * (1.0 - 1e-5)) + 1.0) * (min_re(bp * (1.0 + 1e-5)) + 1.0) < 0.0);
    let _ = continue_speed;
}

/// The reference itself, where it can be checked exactly: without separation (nasa-like
/// at 5,000 rpm, `d > 0` throughout) its orbit is the linear model's, whose shooting
/// reference (Gauss–Legendre, order 16) is independent of it.
#[test]
fn reference_is_the_linear_shooting_without_separation() {
    use gearhbm_core::hbm::{Method, Variant};
    use gearhbm_core::solver::Solver;
    let model = crate::fixtures::nasa_like();
    let rpm = 5000.0;
    let linear = Solver::new(
        &model,
        SolverOptions::given(Method::Time, 4, Variant::Exact),
    )
    .unwrap()
    .solve(rpm)
    .unwrap()
    .dte;
    let r = Reference::new(&model, 1e-4, false, rpm, 1000);
    let x = r.periodic(initial_state(&linear, 1), 1).unwrap();
    let h = r.harmonics(x, 1, 4);
    // RK4 at 1000 steps: (2π f_n/(f_mesh 1000))⁴ ≈ 1e-9; the trapezoid rule on a function
    // whose δ″ jumps at the stiffness knots: ≈ (2π/1000)²/12 ≈ 3e-6 of the jumps' share
    let err = error(&linear, &h, 1);
    assert!(err < 1e-5, "{err:e}");
    let mono = eig2(r.monodromy(x, 1));
    let st = Solver::new(&model, SolverOptions::default())
        .unwrap()
        .stability(rpm)
        .unwrap();
    let ref_max = mono.iter().map(|(a, b)| a.hypot(*b)).fold(0.0, f64::max);
    assert!(
        (st.max_multiplier - ref_max).abs() < 1e-6,
        "{} vs {ref_max}",
        st.max_multiplier
    );
}
