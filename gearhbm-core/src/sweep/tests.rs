use super::*;
use crate::hbm::Variant;
use crate::model::GearInput;
use crate::model::tests::{nasa_input, unequal_input};

/// Largest difference between two series relative to the largest coefficient of `b`.
fn rel(a: &Series, b: &Series) -> f64 {
    let (va, vb) = (a.to_vec(), b.to_vec());
    let scale = vb.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    va.iter()
        .zip(&vb)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale
}

/// Every harmonic of `δ`, no loads.
fn whole_dte(parallel: bool, route: Route) -> SweepOptions {
    SweepOptions {
        harmonics: usize::MAX,
        loads: false,
        parallel,
        route,
    }
}

/// The sweep against per-speed solves: `Solver::solve` and `LoadSeries`, truncated to `H`.
fn compare(input: &GearInput, options: SolverOptions, speeds: &[f64], h: usize) -> f64 {
    compare_by(input, options, speeds, h, Route::Poles)
}

fn compare_by(
    input: &GearInput,
    options: SolverOptions,
    speeds: &[f64],
    h: usize,
    route: Route,
) -> f64 {
    let model = GearModel::new(input).unwrap();
    let s = sweep(
        &model,
        &options,
        speeds,
        &SweepOptions {
            harmonics: h,
            loads: true,
            parallel: false,
            route,
        },
    )
    .unwrap();
    let solver = Solver::new(&model, options).unwrap();
    let mut worst: f64 = 0.0;
    for (p, &rpm) in s.points.iter().zip(speeds) {
        let d = solver.solve(rpm).unwrap();
        assert_eq!(p.solution.order, d.order, "order at {rpm} rpm");
        let est = (p.solution.error_estimate, d.error_estimate);
        if let (Some(a), Some(b)) = est {
            assert!((a - b).abs() <= 1e-6 * b, "estimate at {rpm}: {a} vs {b}");
        }
        worst = worst.max(rel(&p.solution.dte, &d.dte.truncated(h)));
        let ls = LoadSeries::new(&model, d.order).unwrap();
        for (a, b) in p.loads.iter().zip(ls.mesh_loads(&d)) {
            worst = worst.max(rel(a, &b.truncated(h)));
        }
        for (a, b) in p.friction.iter().zip(ls.friction_forces(&d)) {
            worst = worst.max(rel(a, &b.truncated(h)));
        }
    }
    assert!(
        s.orders.iter().all(|o| o.poles == (route == Route::Poles)),
        "{:?}",
        s.orders
    );
    worst
}

/// The automatic order by pole–residue sums picks the same orders as the per-speed rule
/// and reproduces its `δ`, loads and friction forces to round-off (1e-13 expected for a
/// well-conditioned decomposition; 1e-9 leaves room for the conditioning of `K_h` near
/// the natural frequency, which both routes share).
#[test]
fn auto_sweep_equals_per_speed_solves() {
    let speeds = [2600.0, 7000.0, 12000.0];
    let e = compare(&nasa_input(), SolverOptions::default(), &speeds, 8);
    assert!(e < 1e-9, "{e:e}");
}

/// Solved per speed (dense LU; BiCGStab with FFT products from N = 128): the same
/// result.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "solves at N = 128 take seconds unoptimised: run with --release"
)]
fn per_speed_route_equals_per_speed_solves() {
    let speeds = [350.0, 2600.0, 7000.0];
    let e = compare_by(
        &nasa_input(),
        SolverOptions::default(),
        &speeds,
        8,
        Route::PerSpeed,
    );
    assert!(e < 1e-9, "{e:e}");
}

/// The same at low speeds, where the orders reach 64–128 (poles up to 512).
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "dense solves at N = 128 take seconds unoptimised: run with --release"
)]
fn auto_sweep_equals_per_speed_solves_at_low_speed() {
    let speeds = [300.0, 450.0, 700.0, 1000.0, 1700.0];
    let e = compare(&nasa_input(), SolverOptions::default(), &speeds, 8);
    assert!(e < 1e-9, "{e:e}");
    let e = compare(&unequal_input(), SolverOptions::default(), &speeds, 8);
    assert!(e < 1e-9, "{e:e}");
}

/// A given order, a pair with `b ≠ 0` and a static transmission error (the forcing and
/// the loads' `ε` terms are affine in `w`).
#[test]
fn given_order_with_static_error_equals_per_speed_solves() {
    let mut input = unequal_input();
    input.static_error = Some((
        alloc::vec![0.0, 0.3, 0.7],
        alloc::vec![0.0, 2.0e-6, -1.0e-6],
    ));
    let options = SolverOptions::given(Method::Galerkin, 24, Variant::Exact);
    let e = compare(&input, options, &[800.0, 3000.0, 9000.0], 6);
    assert!(e < 1e-9, "{e:e}");
    let options = SolverOptions::given(Method::Galerkin, 12, Variant::Truncated);
    let e = compare(&input, options, &[800.0, 3000.0, 9000.0], 6);
    assert!(e < 1e-9, "{e:e}");
}

/// Speeds in parallel give the serial result bit for bit.
#[test]
fn parallel_is_bit_identical() {
    let model = GearModel::new(&nasa_input()).unwrap();
    let speeds = crate::solver::speed_grid(3000.0, 9000.0, 12);
    let run = |parallel| {
        sweep(
            &model,
            &SolverOptions::default(),
            &speeds,
            &SweepOptions {
                parallel,
                route: Route::Poles,
                ..SweepOptions::default()
            },
        )
        .unwrap()
    };
    let (a, b) = (run(true), run(false));
    for (x, y) in a.points.iter().zip(&b.points) {
        assert!(x == y, "{} rpm differs", x.solution.speed_rpm);
    }
    assert_eq!(a.orders, b.orders);
}

/// Every harmonic of `δ` (`harmonics = usize::MAX`, no loads) is what `Solver::solve`
/// returns, to the round-off of a well-conditioned decomposition (1e-9 as above), and a
/// plan evaluated in chunks gives the whole sweep's points bit for bit.
#[test]
fn full_dte_in_chunks_equals_solver() {
    let model = GearModel::new(&nasa_input()).unwrap();
    let speeds = crate::solver::speed_grid(2500.0, 9000.0, 9);
    let options = whole_dte(false, Route::Poles);
    let plan = SweepPlan::new(&model, &SolverOptions::default(), &speeds, &options).unwrap();
    let whole = plan.points(&speeds).unwrap();
    let solver = Solver::new(&model, SolverOptions::default()).unwrap();
    for (p, &rpm) in whole.iter().zip(&speeds) {
        let d = solver.solve(rpm).unwrap();
        assert_eq!(p.solution.dte.harmonics(), d.dte.harmonics(), "{rpm} rpm");
        assert_eq!(p.solution.order, d.order);
        let e = rel(&p.solution.dte, &d.dte);
        assert!(e < 1e-9, "{rpm} rpm: {e:e}");
        assert!(p.loads.is_empty() && p.friction.is_empty());
    }
    assert!(plan.orders().iter().all(|o| o.poles), "{:?}", plan.orders());
    let chunked: Vec<SweepPoint> = speeds
        .chunks(4)
        .flat_map(|c| plan.points(c).unwrap())
        .collect();
    assert!(chunked == whole);
}

/// Loads of more harmonics than any order has are refused, naming the option.
#[test]
fn too_many_load_harmonics_are_refused() {
    let model = GearModel::new(&nasa_input()).unwrap();
    let options = SweepOptions {
        harmonics: usize::MAX,
        ..SweepOptions::default()
    };
    let e = SweepPlan::new(&model, &SolverOptions::default(), &[1000.0], &options)
        .err()
        .unwrap();
    assert!(e.to_string().contains("harmonics"), "{e}");
}

/// A sweep whose speeds mostly need a fourth order (nasa-like, 400 speeds over 2,000–6,000
/// rpm with a tolerance of 1e-5: the sequence starts at N = 8, and most speeds meet the
/// tolerance at N = 64, none below 32; at 64 BiCGStab per speed would cost less than a
/// decomposition for fewer than about 300 speeds) decomposes that order rather than
/// solving it at every speed: the samples of the plan found where the speeds stop, and
/// expected at least the speeds that did stop there. Without the samples (fewer speeds than `SAMPLE_FROM`), the plan
/// expects the first three orders only.
#[test]
fn the_plan_decomposes_the_order_the_speeds_stop_at() {
    let model = GearModel::new(&nasa_input()).unwrap();
    let options = whole_dte(false, Route::Cheapest);
    let solver = SolverOptions {
        order: Order::Auto {
            tolerance: 1e-5,
            max_order: crate::hbm::options::DEFAULT_MAX_ORDER,
        },
        ..SolverOptions::default()
    };
    let speeds = crate::solver::speed_grid(2000.0, 6000.0, 400);
    let plan = SweepPlan::new(&model, &solver, &speeds, &options).unwrap();
    let points = plan.points(&speeds).unwrap();
    let at_64 = points.iter().filter(|p| p.solution.order == 64).count();
    assert!(
        at_64 > speeds.len() / 2 && points.iter().all(|p| p.solution.order >= 32),
        "{at_64} of {} speeds at N = 64",
        speeds.len()
    );
    let orders = plan.orders();
    let at = |n: usize| orders.iter().find(|o| o.order == n).unwrap();
    assert!(at(64).poles, "{orders:?}");
    assert!(at(64).expected_speeds >= at_64, "{orders:?}");
    let few = &speeds[..expected::SAMPLE_FROM - 1];
    let plan = SweepPlan::new(&model, &solver, few, &options).unwrap();
    plan.points(few).unwrap();
    let orders = plan.orders();
    let at = |n: usize| orders.iter().find(|o| o.order == n).unwrap();
    assert_eq!(at(64).expected_speeds, 0, "{orders:?}");
}

/// With the automatic order the plan leaves its largest decomposition (nasa-like, 72
/// speeds over 500–6,000 rpm, every order by poles: N = 64, which 500 rpm needs and
/// 6,000 rpm does not reach) to `build_deferred`: before it is built, `try_point`
/// answers the speeds that stop below it and postpones the others; once it is built
/// every speed gets, bit for bit, what another plan of the same speeds gives.
#[test]
fn deferred_decomposition_postpones_only_the_speeds_that_need_it() {
    let model = GearModel::new(&nasa_input()).unwrap();
    let options = whole_dte(false, Route::Poles);
    let speeds = crate::solver::speed_grid(500.0, 6000.0, expected::SAMPLE_FROM);
    let plan = SweepPlan::new(&model, &SolverOptions::default(), &speeds, &options).unwrap();
    assert!(plan.is_deferred());
    let (low, high) = (speeds[0], speeds[speeds.len() - 1]);
    assert!(
        plan.try_point(low).unwrap().is_none(),
        "{low} rpm needs the deferred order"
    );
    let early = plan
        .try_point(high)
        .unwrap()
        .expect("6,000 rpm stops below it");
    assert!(plan.is_deferred());
    plan.build_deferred().unwrap();
    assert!(!plan.is_deferred());
    let late = plan.try_point(low).unwrap().expect("built");
    let reference = SweepPlan::new(&model, &SolverOptions::default(), &speeds, &options).unwrap();
    assert!(early == reference.point(high).unwrap());
    assert!(late == reference.point(low).unwrap());
    assert_eq!(plan.orders(), reference.orders());
}

/// A parallel sweep returns the error of the first failing speed in the order given,
/// as a serial run does, whichever thread failed first (here with the deferred
/// decomposition being built beside the speeds).
#[test]
fn parallel_errors_come_in_the_order_of_the_speeds() {
    let model = GearModel::new(&nasa_input()).unwrap();
    let options = whole_dte(true, Route::Poles);
    let speeds = crate::solver::speed_grid(500.0, 6000.0, 24);
    let plan = SweepPlan::new(&model, &SolverOptions::default(), &speeds, &options).unwrap();
    assert!(plan.is_deferred());
    let mut bad = speeds.clone();
    bad[14] = -14.0;
    bad[5] = -5.0;
    bad[22] = -22.0;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let err = pool.install(|| plan.points(&bad)).unwrap_err().to_string();
    assert!(err.contains("-5"), "{err}");
}

/// A parallel plan with a deferred decomposition leaves the others to `build_others`
/// (built beside the deferred one): before it, no order is built; after it and
/// `build_deferred`, the plan reports the orders of a serial plan, which builds them in
/// `SweepPlan::new`, and answers every speed bit for bit as that plan does.
#[test]
fn a_parallel_plan_builds_the_other_decompositions_beside_the_deferred_one() {
    let model = GearModel::new(&nasa_input()).unwrap();
    let speeds = crate::solver::speed_grid(500.0, 6000.0, expected::SAMPLE_FROM);
    let opts = SolverOptions::default();
    let parallel = SweepPlan::new(&model, &opts, &speeds, &whole_dte(true, Route::Poles)).unwrap();
    assert!(parallel.is_deferred());
    assert!(parallel.orders().is_empty(), "{:?}", parallel.orders());
    let serial = SweepPlan::new(&model, &opts, &speeds, &whole_dte(false, Route::Poles)).unwrap();
    let built_by_new = serial.orders();
    assert!(built_by_new.len() >= 2, "{built_by_new:?}");
    parallel.build_others().unwrap();
    assert_eq!(parallel.orders(), built_by_new);
    parallel.build_deferred().unwrap();
    serial.build_deferred().unwrap();
    assert_eq!(parallel.orders(), serial.orders());
    for &rpm in &speeds {
        assert!(
            parallel.point(rpm).unwrap() == serial.point(rpm).unwrap(),
            "{rpm} rpm"
        );
    }
}

/// Without damping BiCGStab does not apply, so an order from `ITERATIVE_FROM` on that a
/// sweep solves per speed falls back to a dense LU; such an order keeps no operator, and
/// `K_h` is assembled from the exact series for it. nasa-like undamped at 600–900 rpm
/// (N = 64 at the top, too few speeds for a decomposition): the same orders, and the same
/// solutions as per-speed solves, to 1e-9 as the other comparisons here (both are dense
/// solves of one `K_h`, assembled by two routes).
#[test]
fn undamped_orders_without_a_kept_operator_equal_per_speed_solves() {
    let mut input = nasa_input();
    input.damping_ratio = 0.0;
    let model = GearModel::new(&input).unwrap();
    let speeds = crate::solver::speed_grid(600.0, 900.0, 5);
    let options = whole_dte(false, Route::Cheapest);
    let plan = SweepPlan::new(&model, &SolverOptions::default(), &speeds, &options).unwrap();
    let points = plan.points(&speeds).unwrap();
    assert!(
        plan.orders().iter().all(|o| !o.poles),
        "{:?}",
        plan.orders()
    );
    assert!(
        points.iter().any(|p| p.solution.order >= ITERATIVE_FROM),
        "{:?}",
        points.iter().map(|p| p.solution.order).collect::<Vec<_>>()
    );
    let solver = Solver::new(&model, SolverOptions::default()).unwrap();
    for (p, &rpm) in points.iter().zip(&speeds) {
        let d = solver.solve(rpm).unwrap();
        assert_eq!(p.solution.order, d.order, "{rpm} rpm");
        let e = rel(&p.solution.dte, &d.dte);
        assert!(e < 1e-9, "{rpm} rpm: {e:e}");
    }
}
