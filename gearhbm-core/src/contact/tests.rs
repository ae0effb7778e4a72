use super::harmonic_balance::{BacklashHbm, ForceHarmonics};
use super::*;
use crate::model::GearModel;
use crate::model::tests::nasa_input;
use alloc::vec::Vec;
use nalgebra::DVector;

pub(crate) fn nasa() -> GearModel {
    GearModel::new(&nasa_input()).unwrap()
}

/// The harmonic balances of orders 8 and 16 of `m` with 0.1 mm backlash (contact
/// damping) and branch options at order 8: the small branches of the continuation tests.
pub(crate) fn orders_8_and_16(
    m: &GearModel,
) -> (BacklashHbm<'_>, BacklashHbm<'_>, branch::SpeedBranchOptions) {
    let law = Backlash::new(1e-4, ContactDamping::Contact).unwrap();
    let opts = branch::SpeedBranchOptions {
        order: 8,
        ..branch::SpeedBranchOptions::default()
    };
    (
        BacklashHbm::new(m, law, 8, 1).unwrap(),
        BacklashHbm::new(m, law, 16, 1).unwrap(),
        opts,
    )
}

#[test]
fn jacobian_matches_finite_differences() {
    let mut input = nasa_input();
    input.static_error = Some((alloc::vec![0.0, 0.4], alloc::vec![1.0e-6, -0.5e-6]));
    for (model, damping) in [
        (nasa(), ContactDamping::Contact),
        (GearModel::new(&input).unwrap(), ContactDamping::Always),
    ] {
        let law = Backlash::new(5e-6, damping).unwrap();
        let n = 6;
        let hbm = BacklashHbm::new(&model, law, n, 1).unwrap();
        let t_c = model.mesh_period_rpm(15500.0);
        let x = hbm.linear_solution(n, t_c).unwrap();
        let lin = hbm.linearize(n, t_c, &x).unwrap();
        let corr = hbm.correction(n, &x);
        assert!(corr.jumps.len() >= 4, "{:?}", corr.jumps);
        let scale = x.amax();
        // central differences: truncation h² R‴ ~ h²/|x|² relative, round-off ε|R|/h;
        // h = 1e-5 |x| balances them near 1e-10 relative to the Jacobian's scale
        let h = 1e-5 * scale;
        let jmax = lin.jacobian.amax();
        for j in 0..x.len() {
            let mut xp = x.clone();
            let mut xm = x.clone();
            xp[j] += h;
            xm[j] -= h;
            let rp = hbm.linearize(n, t_c, &xp).unwrap().residual;
            let rm = hbm.linearize(n, t_c, &xm).unwrap().residual;
            let fd = (rp - rm) / (2.0 * h);
            for i in 0..x.len() {
                let err = (fd[i] - lin.jacobian[(i, j)]).abs();
                assert!(
                    err < 1e-7 * jmax,
                    "({i},{j}) fd {} vs {} ({damping:?})",
                    fd[i],
                    lin.jacobian[(i, j)]
                );
            }
        }
        let f = 1.0 / t_c;
        let hf = 1e-6 * f;
        let rp = hbm.linearize(n, 1.0 / (f + hf), &x).unwrap().residual;
        let rm = hbm.linearize(n, 1.0 / (f - hf), &x).unwrap().residual;
        let fd = (rp - rm) / (2.0 * hf);
        let dmax = lin.d_frequency.amax();
        for i in 0..x.len() {
            assert!(
                (fd[i] - lin.d_frequency[i]).abs() < 1e-7 * dmax,
                "df {i}: {} vs {}",
                fd[i],
                lin.d_frequency[i]
            );
        }
    }
}

/// Where `d > 0` throughout, Newton returns the linear solution to round-off (the
/// correction is exactly zero and the first step is the round-off of the linear solve).
#[test]
fn no_separation_is_the_linear_solution() {
    let m = nasa();
    let law = Backlash::new(1e-4, ContactDamping::Contact).unwrap();
    let hbm = BacklashHbm::new(&m, law, 16, 1).unwrap();
    for rpm in [2000.0, 12000.0, 19000.0] {
        let t_c = m.mesh_period_rpm(rpm);
        let lin = hbm.linear_solution(16, t_c).unwrap();
        let s = hbm.solve(16, t_c).unwrap();
        let diff = (&s.delta - &lin).amax();
        assert!(diff <= 1e-14 * lin.amax(), "{rpm}: {diff:e}");
        let sum = ContactSummary::of(
            &m,
            &ContactModel::Backlash(law),
            &super::harmonic_balance::to_series(&s.delta),
            1,
        )
        .unwrap();
        assert_eq!(sum.impact, Impact::None);
        assert_eq!(sum.drive_fraction, 1.0);
    }
    let _ = DVector::<f64>::zeros(1);
    let _ = ForceHarmonics::Exact;
}

/// `min_deflection` and the fractions of linear solutions against a dense evaluation of
/// `d(τ)` (20,000 points), at speeds below, inside and above the contact-loss range of
/// nasa-like (≈ 14,000–17,500 rpm).
#[test]
fn linear_contact_summary_against_dense_sampling() {
    use crate::hbm::SolverOptions;
    use crate::solver::Solver;
    let m = nasa();
    let solver = Solver::new(&m, SolverOptions::default()).unwrap();
    for (rpm, loss) in [(13000.0, false), (15500.0, true), (18500.0, false)] {
        let dte = solver.solve(rpm).unwrap().dte;
        let s = ContactSummary::of(&m, &ContactModel::Linear, &dte, 1).unwrap();
        assert_eq!(s.contact_loss, loss, "{rpm}");
        let samples = 20_000;
        let h = 1.0 / samples as f64;
        let (mut dense_min, mut sep) = (f64::INFINITY, 0usize);
        for j in 0..samples {
            let v = dte.eval(j as f64 * h);
            dense_min = dense_min.min(v);
            sep += usize::from(v <= 0.0);
        }
        // between samples d dips below the sampled minimum by at most max|d″| h²/8,
        // max|d″| ≤ Σ (2πn)² |δ_n|
        let d2: f64 = (1..=dte.harmonics())
            .map(|n| (core::f64::consts::TAU * n as f64).powi(2) * dte.amplitude(n))
            .sum();
        let bound = d2 * h * h / 8.0;
        assert!(s.min_deflection <= dense_min + 1e-18, "{rpm}");
        assert!(
            dense_min - s.min_deflection <= bound + 1e-18,
            "{rpm}: {} vs {dense_min}",
            s.min_deflection
        );
        // the requirement: right to 1e-3 of the mean deflection
        assert!((dense_min - s.min_deflection).abs() < 1e-3 * dte.mean);
        // each switching instant moves the sampled count by at most one sample
        let dense_sep = sep as f64 * h;
        assert!(
            (s.separated_fraction - dense_sep).abs() <= 2.0 * h + 1e-12,
            "{rpm}: {} vs {dense_sep}",
            s.separated_fraction
        );
        assert!((s.drive_fraction + s.separated_fraction - 1.0).abs() < 1e-12);
        assert_eq!(s.back_fraction, 0.0);
        let expect = if loss {
            Impact::SingleSided
        } else {
            Impact::None
        };
        assert_eq!(s.impact, expect);
    }
}

/// Without separation the orbit's multipliers are those of the linear shooting
/// reference (the same variational equation, integrated piecewise instead of at once).
#[test]
fn stability_without_separation_is_the_linear_monodromy() {
    use crate::hbm::{Method, SolverOptions, Variant};
    use crate::solver::Solver;
    let m = nasa();
    let law = Backlash::new(1e-4, ContactDamping::Contact).unwrap();
    let mut s = BacklashSolver::new(
        &m,
        law,
        &SolverOptions::given(Method::Galerkin, 16, Variant::Exact),
    )
    .unwrap();
    let linear = Solver::new(&m, SolverOptions::default()).unwrap();
    // order 16 on both sides: a few ulps per piece; the default (order 8 at half the
    // step): its truncation error, ≈ 3e-10 here
    let order16 = crate::time::ShootingOptions {
        stages: 8,
        step_scale: 1.0,
        ..super::stability::orbit_shooting_options()
    };
    for (opts, tol) in [
        (order16, 1e-10),
        (super::stability::orbit_shooting_options(), 2e-9),
    ] {
        s.shooting = opts;
        for rpm in [5000.0, 12000.0] {
            let a = s
                .solve_with_stability(rpm)
                .unwrap()
                .solution
                .stability
                .unwrap();
            let b = linear.stability(rpm).unwrap();
            let mut x: alloc::vec::Vec<_> = a.multipliers.clone();
            let mut y: alloc::vec::Vec<_> = b.multipliers.clone();
            x.sort_by(|p, q| p.im.total_cmp(&q.im));
            y.sort_by(|p, q| p.im.total_cmp(&q.im));
            for (p, q) in x.iter().zip(&y) {
                assert!((p - q).norm() < tol, "{rpm}: {p} vs {q}");
            }
            assert_eq!(a.stable, b.stable);
        }
    }
}

/// Above the lower fold (≈13,760 rpm) the linear solution is no start for Newton; the
/// homotopy from the linear model reaches the only periodic solution, and it solves the
/// residual.
#[test]
fn homotopy_reaches_the_resonant_branch() {
    let m = nasa();
    let law = Backlash::new(1e-4, ContactDamping::Contact).unwrap();
    let n = 12;
    let hbm = BacklashHbm::new(&m, law, n, 1).unwrap();
    let t_c = m.mesh_period_rpm(14000.0);
    assert!(hbm.solve(n, t_c).is_err());
    let s = super::solve::homotopy(&hbm, n, t_c).unwrap();
    let r = hbm.linearize(n, t_c, &s.delta).unwrap();
    assert!(r.residual.amax() < 1e-9 * m.f_e);
    let d = super::harmonic_balance::to_series(&s.delta);
    let sum = ContactSummary::of(&m, &ContactModel::Backlash(law), &d, 1).unwrap();
    assert_eq!(sum.impact, Impact::SingleSided);
    // the resonant branch: far above the linear |δ₁| of 1.53e-5 m at this speed
    assert!(d.amplitude(1) > 2.2e-5, "{}", d.amplitude(1));
    let _ = DVector::<f64>::zeros(1);
}

/// The last start of the single-speed solver, Newton from the orbit the motion from the
/// linear state settles on: at 14,000 rpm (nasa-like, 0.1 mm, where Newton from the
/// linear solution fails) it reaches an orbit of the harmonic balance (residual at
/// round-off), the one the transient ends on: stable, with the teeth separating.
#[test]
fn transient_start_reaches_the_settled_orbit() {
    use super::BacklashSolver;
    use crate::hbm::SolverOptions;
    let m = nasa();
    let law = Backlash::new(1e-4, ContactDamping::Contact).unwrap();
    let solver = BacklashSolver::new(&m, law, &SolverOptions::default()).unwrap();
    let (n, rpm) = (16, 14000.0);
    let t_c = m.mesh_period_rpm(rpm);
    let s = solver.newton_after_transient(n, rpm, t_c).unwrap();
    let hbm = BacklashHbm::new(&m, law, n, 1).unwrap();
    let r = hbm.linearize(n, t_c, &s.delta).unwrap();
    assert!(r.residual.amax() < 1e-9 * m.f_e);
    let d = super::harmonic_balance::to_series(&s.delta);
    let sum = ContactSummary::of(&m, &ContactModel::Backlash(law), &d, 1).unwrap();
    assert_ne!(sum.impact, Impact::None);
    let st = solver.stability(&crate::solution::Solution {
        dte: d,
        ..solver.solve(rpm).unwrap().solution
    });
    assert!(st.unwrap().stable);
}

/// The linear regime loses stability by period doubling at the start and regains it at
/// the end of the parametric instability region (≈ 30,500–33,000 rpm): the branch
/// reports both, and at each the linear shooting reference (independent of the harmonic
/// balance) has its multiplier on either side of −1.
#[test]
fn period_doubling_of_the_parametric_instability() {
    use super::branch::*;
    use crate::hbm::SolverOptions;
    use crate::solver::Solver;
    let m = nasa();
    let law = Backlash::new(1e-4, ContactDamping::Contact).unwrap();
    let hbm = BacklashHbm::new(&m, law, 16, 1).unwrap();
    let mut oracle = OrbitStability::new(&hbm);
    let b = continue_speed(
        &hbm,
        29000.0,
        33500.0,
        &SpeedBranchOptions::default(),
        Some(&mut oracle),
        &mut |_| true,
    )
    .unwrap();
    assert_eq!(b.period_doublings.len(), 2, "{:?}", b.period_doublings);
    let linear = Solver::new(&m, SolverOptions::default()).unwrap();
    let min_re = |rpm: f64| {
        linear
            .stability(rpm)
            .unwrap()
            .multipliers
            .iter()
            .map(|z| z.re)
            .fold(f64::INFINITY, f64::min)
    };
    for pd in &b.period_doublings {
        // the crossing is located to 1e-10 of the speed; 1e-5 either side the multiplier
        // has moved by about 3e-4 (its slope is 0.05 per 1,000 rpm here)
        let (lo, hi) = (
            min_re(pd.speed_rpm * (1.0 - 1e-5)),
            min_re(pd.speed_rpm * (1.0 + 1e-5)),
        );
        assert!((lo + 1.0) * (hi + 1.0) < 0.0, "{}: {lo} {hi}", pd.speed_rpm);
    }
    assert!(b.period_doublings[0].speed_rpm > 30000.0 && b.period_doublings[1].speed_rpm < 33000.0);
}

/// A branch carried to twice its order point by point: each corrected point solves the
/// order-16 harmonic balance (Newton at its fixed speed from it moves it by 1e-9 at
/// most), the estimates from a loose correction are those of a tight one to far inside
/// their factor 2, the points are on their hyperplanes, and the start and end (on the
/// speed bound) keep their speeds.
#[test]
fn lifted_points_are_the_higher_orders_solutions() {
    use super::branch::*;
    use super::lift::{ESTIMATE_TOLERANCE, POINT_TOLERANCE};
    let m = nasa();
    let (hbm, fine, opts) = orders_8_and_16(&m);
    let b = continue_speed(&hbm, 17000.0, 18000.0, &opts, None, &mut |_| true).unwrap();
    assert!(b.points.len() > 8, "{}", b.points.len());
    let loose = b.lift(&fine, 16, None, ESTIMATE_TOLERANCE).unwrap();
    let tight = b.lift(&fine, 16, None, POINT_TOLERANCE).unwrap();
    let lifted = b.with_lifted(&fine, 16, &tight).unwrap().unwrap();
    assert_eq!(lifted.order, 16);
    let (el, et) = (
        b.estimates_against(&loose).unwrap(),
        b.estimates_against(&tight).unwrap(),
    );
    for (i, p) in lifted.points.iter().enumerate() {
        let (l, t) = (el[i].unwrap(), et[i].unwrap());
        assert!(
            t.change > 0.0 && (l.change - t.change).abs() < 1e-3 * t.change,
            "{i}: {l:?} {t:?}"
        );
        // the continuation converges its points to 1e-10 relative; so does the lift
        let s = fine
            .solve_from(16, p.mesh_period, &DVector::from_vec(p.dte.to_vec()))
            .unwrap();
        let moved = (&s.delta - DVector::from_vec(p.dte.to_vec())).amax() / s.delta.amax();
        assert!(moved < 1e-9, "{i}: moved by {moved:e}");
        let q = &b.points[i];
        if let super::lift::Plane::FixedSpeed = b.plane(i) {
            // the start, and the end on the speed bound, keep their speeds
            assert_eq!(p.speed_rpm, q.speed_rpm, "{i}");
            assert!(i == 0 || i + 1 == b.points.len(), "{i}");
            continue;
        }
        let mut x = DVector::from_vec(p.dte.to_vec()) / b.delta_scale;
        let x0 =
            super::harmonic_balance::resize(&DVector::from_vec(q.dte.to_vec()), 16) / b.delta_scale;
        x -= x0;
        let k = q.tangent.len() - 1;
        let along = q.tangent.rows(0, k).dot(&x.rows(0, k))
            + q.tangent[k] * (p.speed_rpm - q.speed_rpm) / b.rpm_scale;
        assert!(along.abs() < 1e-12, "{i}: off the hyperplane by {along:e}");
    }
    // an order the harmonic balance lacks is refused
    assert!(b.lift(&fine, 32, None, POINT_TOLERANCE).is_err());
}

/// A correction from order 8 onto 16 whose Newton systems are solved by GMRES with the
/// order-8 block as preconditioner is the one by the dense LU: each step agrees to the
/// GMRES residual (1e-12), so the points agree to far below the Newton tolerance's
/// leftover (about 1e-10 of the deflection). GMRES does converge on each point's system
/// at its fixed speed (so the LU fallback is not what is compared).
#[test]
fn preconditioned_corrections_are_the_lus() {
    use super::branch::*;
    use super::lift::{POINT_TOLERANCE, lift_point};
    use crate::continuation::ContinuationProblem;
    use crate::continuation::leading_block::LeadingBlock;
    let m = nasa();
    let (hbm, fine, opts) = orders_8_and_16(&m);
    let b = continue_speed(&hbm, 17000.0, 18000.0, &opts, None, &mut |_| true).unwrap();
    let mut problem = SpeedProblem::new(&fine, 16, b.delta_scale, b.rpm_scale);
    for (i, p) in b.points.iter().enumerate() {
        let u =
            super::harmonic_balance::resize(&DVector::from_vec(p.dte.to_vec()), 16) / b.delta_scale;
        let lambda = p.speed_rpm / b.rpm_scale;
        let plane = b.plane(i);
        let lift = |problem: &mut SpeedProblem<'_, '_>, leading| {
            lift_point(problem, &u, lambda, plane, POINT_TOLERANCE, leading).unwrap()
        };
        let lin = problem.linearize(&u, lambda).unwrap();
        let mut a = nalgebra::DMatrix::zeros(34, 34);
        a.view_mut((0, 0), (33, 33)).copy_from(&lin.du);
        a.view_mut((0, 33), (33, 1)).copy_from(&lin.dlambda);
        a[(33, 33)] = 1.0;
        let f = DVector::from_fn(34, |r, _| if r < 33 { -lin.residual[r] } else { 0.0 });
        let solved = LeadingBlock::new(&a, 17).and_then(|p| p.solve(&a, &f));
        assert!(solved.is_some(), "{i}: GMRES did not converge");
        let (gmres, lu) = (lift(&mut problem, 17), lift(&mut problem, 33));
        let du = (&gmres.u - &lu.u).amax() / lu.u.amax();
        assert!(
            du < 1e-11 && (gmres.lambda - lu.lambda).abs() < 1e-11 * lu.lambda,
            "{i}: {du:e}"
        );
    }
}

/// The estimate at a point's own speed is the change to order 16 at that speed: away from
/// the fold it matches Newton at the fixed speed from the point to within the slide's
/// first-order error; the points within 0.1 % of the fold are flagged, the others not;
/// and raising some points to order 16 replaces just those.
#[test]
fn fixed_speed_estimates_and_points_raised_alone() {
    use super::branch::*;
    use super::lift::POINT_TOLERANCE;
    let m = nasa();
    let (hbm, fine, opts) = orders_8_and_16(&m);
    let b = continue_speed(&hbm, 13300.0, 14200.0, &opts, None, &mut |_| true).unwrap();
    let fold_at = b.folds();
    // the branch turns at the upper fold, runs down to the lower one and back up
    assert_eq!(fold_at.len(), 2, "{fold_at:?}");
    let lifted = b.lift(&fine, 16, None, POINT_TOLERANCE).unwrap();
    let est = b.estimates_against(&lifted).unwrap();
    let mut compared = 0;
    for (i, p) in b.points.iter().enumerate() {
        let e = est[i].unwrap();
        // the speed is monotone between folds, so the folds that bound a point's arc are
        // the ones it can be near (the last arc passes the upper fold's speed far from it)
        let dfold = fold_at
            .iter()
            .enumerate()
            .filter(|&(k, _)| {
                let before = if k == 0 { 0 } else { fold_at[k - 1] };
                let after = fold_at.get(k + 1).copied().unwrap_or(b.points.len());
                (before..=after).contains(&i)
            })
            .map(|(_, &f)| (p.speed_rpm - b.points[f].speed_rpm).abs() / b.points[f].speed_rpm)
            .fold(f64::INFINITY, f64::min);
        assert_eq!(e.near_fold, dfold <= FOLD_BAND, "{i}: {dfold:e}");
        // none at the fold and within ten fold-speed errors of it
        let edge = dfold <= 10.0 * e.speed_shift;
        assert_eq!(
            e.fixed_speed.is_none(),
            p.fold || edge,
            "{i}: {dfold:e} {e:?}"
        );
        if dfold < 1e-2 {
            continue;
        }
        let start = super::harmonic_balance::resize(&DVector::from_vec(p.dte.to_vec()), 16);
        let at = fine.solve_from(16, p.mesh_period, &start).unwrap();
        let change = 2.0
            * crate::hbm::auto::change_estimate(
                &p.dte,
                &super::harmonic_balance::to_series(&at.delta),
                1,
            );
        let fixed = e.fixed_speed.unwrap();
        assert!(
            (fixed - change).abs() < 0.05 * change,
            "{i}: {fixed:e} against {change:e}"
        );
        compared += 1;
    }
    assert!(compared > 4, "{compared}");
    // two points raised: those two change, the others and their estimates stay
    let mut raised = b.clone();
    let picks = [1, b.points.len() / 2];
    let two: Vec<_> = picks.iter().map(|&i| lifted[i].clone()).collect();
    assert!(raised.raise_at(&fine, 16, &picks, &two).unwrap());
    assert_eq!(raised.order, 16);
    for (i, (p, q)) in raised.points.iter().zip(&b.points).enumerate() {
        let order = if picks.contains(&i) { 16 } else { 8 };
        assert_eq!(p.dte.harmonics(), order, "{i}");
        assert_eq!(picks.contains(&i), p != q, "{i}");
    }
    // a missing correction leaves the branch as it was
    let mut same = b.clone();
    assert!(
        !same
            .raise_at(&fine, 16, &picks, &[two[0].clone(), None])
            .unwrap()
    );
    assert_eq!(same, b);
}

/// At 14,000 rpm (nasa-like, 0.1 mm: inside the range the resonance leans over) Newton
/// from the linear solution does not converge; the branch starts from the orbit the
/// homotopy from the linear model reaches instead of failing.
#[test]
fn branch_starts_from_the_homotopy_where_newton_fails() {
    use super::branch::*;
    let m = nasa();
    let law = Backlash::new(1e-4, ContactDamping::Contact).unwrap();
    let hbm = BacklashHbm::new(&m, law, 16, 1).unwrap();
    let t_c = m.mesh_period_rpm(14000.0);
    assert!(matches!(
        hbm.solve(16, t_c),
        Err(crate::error::Error::Convergence { .. })
    ));
    let h = super::solve::homotopy(&hbm, 16, t_c).unwrap();
    let opts = SpeedBranchOptions::default();
    let b = continue_speed(&hbm, 14000.0, 14200.0, &opts, None, &mut |_| true).unwrap();
    assert_eq!(b.points[0].speed_rpm, 14000.0);
    // the continuation re-converges its start at the same speed (to a last relative
    // step of 1e-10, so to round-off): the homotopy's orbit
    let d = DVector::from_vec(b.points[0].dte.to_vec());
    let off = (&d - &h.delta).amax() / h.delta.amax();
    assert!(off < 1e-12, "start {off:e} from the homotopy's orbit");
    assert!(b.points.last().unwrap().speed_rpm >= 14200.0 * (1.0 - 1e-9));
}

/// A stiffness sampled finely (2,001 points, as from a contact analysis) has tables too
/// large for the budget at the highest order: they are built at the highest halved order
/// that fits, and the correction from them is the one integrated afresh (what the orders
/// above the tables get) to round-off.
#[test]
fn tables_fit_their_budget_and_give_the_direct_integrals() {
    use super::correction::CorrectionFunctions;
    use super::harmonic_balance::{TABLE_BUDGET, TABULATED_ORDER};
    use crate::stiffness::StiffnessInput;
    let mut input = nasa_input();
    let rho: Vec<f64> = (0..=2000).map(|i| 1.64 * i as f64 / 2000.0).collect();
    let k = rho
        .iter()
        .map(|r| 1.5e7 + 8.0e7 * libm::sin(core::f64::consts::PI * r / 1.64))
        .collect();
    input.stiffness = StiffnessInput::Profile { rho, k };
    let model = GearModel::new(&input).unwrap();
    let law = Backlash::new(1e-4, ContactDamping::Contact).unwrap();
    let mut fns = CorrectionFunctions::new(&model, &law).unwrap();
    let full = fns.table_bytes(1, 2 * TABULATED_ORDER);
    assert!(
        full > TABLE_BUDGET,
        "{full} bytes: the case does not test the budget"
    );
    let h = fns.tabulate_within(1, TABULATED_ORDER, TABLE_BUDGET);
    assert!(h > 0 && h < 2 * TABULATED_ORDER, "h {h}");
    assert!(fns.table_bytes(1, h) <= TABLE_BUDGET);
    assert_eq!(fns.tabulated_harmonics(), Some(h));
    // contact intervals of a separated orbit: separation over two spans of the cycle
    let intervals = [
        (0.0, 0.31, ContactState::Drive),
        (0.31, 0.52, ContactState::Separated),
        (0.52, 0.58, ContactState::Back),
        (0.58, 0.77, ContactState::Separated),
        (0.77, 1.0, ContactState::Drive),
    ]
    .map(|(start, end, state)| deflection::ContactInterval { start, end, state });
    let direct = CorrectionFunctions::new(&model, &law).unwrap();
    for n in [h / 4, h / 2] {
        let (a, b) = (fns.exact(&intervals, 1, n), direct.exact(&intervals, 1, n));
        let scale = b.stiffness.max_abs();
        for q in 0..=2 * n as i64 {
            let d = (a.stiffness.complex(q) - b.stiffness.complex(q)).norm();
            // round-off of the tables' cumulative sums: a few ε of the coefficients' scale
            assert!(d < 1e-13 * scale, "N {n} q {q}: {d:e} of {scale:e}");
            let (ca, cb) = (a.damping.complex(q), b.damping.complex(q));
            assert!(
                (ca - cb).norm() < 1e-13 * b.damping.max_abs(),
                "N {n} q {q}"
            );
        }
    }
}
