//! `Case::sweep` by the whole-sweep machinery (pole–residue sums per harmonic order)
//! against the direct route (every speed solved as `Case::solve` does), and its
//! independence of the thread count.

use gearhbm_case::{Case, Outputs, SolverOverrides, SweepOptions, SweepRoute};
use gearhbm_core::response::Response;
use gearhbm_core::series::Series;
use gearhbm_core::solver::speed_grid;
use gearhbm_core::sweep::{self, CHECK_TOLERANCE, Route, SweepPlan};

fn example(name: &str) -> Case {
    Case::load(format!(
        "{}/../examples/cases/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

fn nasa() -> Case {
    example("nasa-like")
}

/// Largest difference of two series relative to the largest coefficient of `b`; also
/// fails on a different number of harmonics.
fn rel(a: &Series, b: &Series) -> f64 {
    assert_eq!(a.harmonics(), b.harmonics());
    let scale = b.max_abs();
    let diff = a
        .to_vec()
        .iter()
        .zip(b.to_vec())
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    if scale > 0.0 { diff / scale } else { diff }
}

/// Worst relative difference over every output of two responses at one speed; the
/// discrete outputs (order, contact loss, impact, stability verdict) must be equal.
fn worst(a: &Response, b: &Response) -> f64 {
    let (sa, sb) = (&a.solution, &b.solution);
    assert_eq!(sa.speed_rpm, sb.speed_rpm);
    assert_eq!(sa.order, sb.order, "order at {} rpm", sa.speed_rpm);
    assert_eq!(sa.converged, sb.converged);
    let mut e = rel(&sa.dte, &sb.dte);
    assert_eq!(sa.error_estimate.is_some(), sb.error_estimate.is_some());
    if let (Some(x), Some(y)) = (sa.error_estimate, sb.error_estimate) {
        // both are errors relative to |δ₁|, differences of two orders' solutions: their
        // round-off is that of the solutions on the scale of |δ₁|, not of the estimate
        e = e.max((x - y).abs());
    }
    assert_eq!(a.loads.len(), b.loads.len());
    for (x, y) in a.loads.iter().zip(&b.loads) {
        e = e.max(rel(x, y));
    }
    for (x, y) in a.friction.iter().zip(&b.friction) {
        e = e.max(rel(x, y));
    }
    assert_eq!(a.bearings.is_some(), b.bearings.is_some());
    if let (Some(x), Some(y)) = (&a.bearings, &b.bearings) {
        for (p, q) in [
            (&x.xp, &y.xp),
            (&x.yp, &y.yp),
            (&x.xg, &y.xg),
            (&x.yg, &y.yg),
        ] {
            e = e.max(rel(p, q));
        }
    }
    let (ca, cb) = (&a.contact, &b.contact);
    assert_eq!(ca.contact_loss, cb.contact_loss);
    assert_eq!(ca.impact, cb.impact);
    // the minimum deflection on the scale of the DTE's amplitude (it may be near zero)
    e = e.max((ca.min_deflection - cb.min_deflection).abs() / sb.dte.max_abs());
    for (x, y) in [
        (ca.drive_fraction, cb.drive_fraction),
        (ca.separated_fraction, cb.separated_fraction),
        (ca.back_fraction, cb.back_fraction),
    ] {
        e = e.max((x - y).abs());
    }
    assert_eq!(sa.stability.is_some(), sb.stability.is_some());
    if let (Some(x), Some(y)) = (&sa.stability, &sb.stability) {
        assert_eq!(x.stable, y.stable);
        e = e.max((x.max_multiplier - y.max_multiplier).abs());
    }
    e
}

fn run(case: &Case, speeds: &[f64], options: SweepOptions) -> Vec<Response> {
    case.sweep(speeds, &options).unwrap()
}

/// The default route really takes the pole–residue sums for these speeds (so that the
/// comparison below tests them): the orders most speeds use are decomposed and passed
/// their check (an order only a few speeds reach, as the low speeds' N = 32–128 in a
/// sweep from 300 rpm, is solved directly where the cost model finds a decomposition
/// dearer than those few solves).
fn assert_poles(case: &Case, speeds: &[f64]) {
    let plan = plan(case, speeds);
    plan.points(speeds).unwrap();
    let orders = plan.orders();
    let busiest = orders.iter().max_by_key(|o| o.expected_speeds);
    assert!(busiest.is_some_and(|o| o.poles), "{orders:?}");
    for o in orders.iter().filter(|o| o.poles) {
        assert!(o.check_error.is_some_and(|e| e < CHECK_TOLERANCE), "{o:?}");
    }
}

/// The plan `Case::sweep` makes for `speeds` (every harmonic of `δ`, the cheapest route
/// per order).
fn plan<'c>(case: &'c Case, speeds: &[f64]) -> SweepPlan<'c> {
    SweepPlan::new(
        case.model(),
        case.options(),
        speeds,
        &sweep::SweepOptions {
            harmonics: usize::MAX,
            loads: false,
            parallel: true,
            route: Route::Cheapest,
        },
    )
    .unwrap()
}

/// Whether the sweep of `speeds` gives the same responses, bit for bit, in a rayon pool
/// of one thread and of two.
fn same_on_one_and_two_threads(case: &Case, speeds: &[f64]) -> bool {
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| run(case, speeds, SweepOptions::default()))
    };
    on(1) == on(2)
}

/// The worst [`worst`] over a sweep by both routes.
fn route_difference(case: &Case, speeds: &[f64], options: SweepOptions) -> f64 {
    let fast = run(case, speeds, options);
    let direct = run(
        case,
        speeds,
        SweepOptions {
            route: SweepRoute::Direct,
            ..options
        },
    );
    assert_eq!(fast.len(), direct.len());
    fast.iter()
        .zip(&direct)
        .map(|(a, b)| worst(a, b))
        .fold(0.0, f64::max)
}

/// Automatic order, every output (DTE, loads, friction, bearings, contact metrics): the
/// whole-sweep route equals the direct one to [`CHECK_TOLERANCE`] relative, the orders
/// per speed are equal and so are the error estimates. Why that tolerance: a
/// decomposition is used only where its pole–residue sums agree with direct solves to
/// `CHECK_TOLERANCE` at the check speeds (measured 1e-15–1e-13 on this case,
/// docs/performance.md "Sweeps"); the rest of every output is the same function of `δ`
/// on both routes, and the Richardson extrapolation and the order choice combine the same
/// numbers, so nothing amplifies the disagreement beyond a small factor of round-off. A
/// route that solved anything differently (another order, a missing harmonic, a wrong
/// residue) differs by 1e-6 or more.
#[test]
fn fastest_route_equals_direct_route() {
    let case = nasa();
    // enough speeds that the cost model decomposes (about 300 per order and up)
    let speeds = speed_grid(2500.0, 9000.0, 500);
    assert_poles(&case, &speeds);
    let e = route_difference(&case, &speeds, SweepOptions::default());
    assert!(e < CHECK_TOLERANCE, "{e:e}");
}

/// The same on every example case of different contact ratios and gears, from 300 to
/// 20,000 rpm, where low speeds need orders up to 128–256 (the bands of speed that need
/// different orders share the decompositions).
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "direct solves at N = 128-256 take seconds unoptimised: run with --release"
)]
fn fastest_route_equals_direct_route_on_every_case_300_to_20000_rpm() {
    let speeds = speed_grid(300.0, 20000.0, 600);
    for name in ["nasa-like", "unequal", "high-contact"] {
        let case = example(name);
        assert_poles(&case, &speeds);
        let e = route_difference(&case, &speeds, SweepOptions::default());
        eprintln!("{name}: largest relative difference of the routes {e:.2e}");
        assert!(e < CHECK_TOLERANCE, "{name}: {e:e}");
    }
}

/// A given order with the stability check and the DTE alone: the same.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "the Floquet check shoots one monodromy per speed, seconds unoptimised: run with --release"
)]
fn fastest_route_equals_direct_route_given_order_with_stability() {
    let case = nasa()
        .with_solver(&SolverOverrides {
            order: Some(gearhbm_case::OrderValue::Number(24)),
            ..Default::default()
        })
        .unwrap();
    let speeds = speed_grid(700.0, 20000.0, 400);
    assert_poles(&case, &speeds);
    for outputs in [Outputs::Dte, Outputs::All] {
        let options = SweepOptions {
            stability: true,
            outputs,
            ..SweepOptions::default()
        };
        let e = route_difference(&case, &speeds, options);
        assert!(e < CHECK_TOLERANCE, "{outputs:?}: {e:e}");
    }
}

/// One thread or two: the same responses bit for bit (every speed's work is
/// deterministic and independent of which speed ran first). Over 500–3,000 rpm with
/// 1,100 speeds the plan defers its largest decomposition (N = 64, which the 350 or so
/// speeds below about 1,200 rpm need; for fewer than about 300 the cost model solves
/// them one by one instead), and with two threads the chunks of the speeds above that
/// are answered while it is built, before the ones that wait for it.
#[test]
fn thread_count_does_not_change_the_result() {
    let case = nasa();
    let speeds = speed_grid(500.0, 3000.0, 1100);
    let plan = plan(&case, &speeds);
    assert!(plan.is_deferred(), "{:?}", plan.orders());
    assert!(same_on_one_and_two_threads(&case, &speeds));
}

/// The backlash model's sweeps too: its loads are exact restricted integrals multiplied
/// by FFT, whose plans each thread makes as it meets their lengths. Over 300–20,000 rpm
/// the orders (and so the lengths) change along the sweep, and the two threads meet them
/// in other orders than one thread does; with one planner per thread this gave other bits
/// in the bearing motion (seen in the CLI's 3,000-speed sweep of this case; this test
/// failed then).
#[test]
fn thread_count_does_not_change_a_backlash_sweep() {
    let case = example("nasa-like-backlash");
    let speeds = speed_grid(300.0, 20000.0, 40);
    assert!(same_on_one_and_two_threads(&case, &speeds));
}

/// `Outputs::Truncated { harmonics: H }` (what a CSV of H harmonics needs) keeps the
/// loads and `x` to 2H and the friction and `y` to 3H harmonics, each equal to the same
/// harmonic of the whole responses to round-off: on nasa-like with its bearings, at the
/// automatic order (N = 16–64 over these speeds) and with ν = 2.
///
/// The products are exact finite sums either way, but the truncated ones may take an
/// FFT of fewer points (or the direct sums), so the two differ by the transforms'
/// round-off, `ε log₂ L` ≈ 2e-15 of the largest harmonic for `L` ≤ 1152: 1e-13 of it
/// leaves a factor 50. The bearing motion is each harmonic of the loads times the
/// bearing's receptance at that harmonic, so its round-off is that of the loads times
/// the ratio of receptances between harmonics. At these speeds that ratio is below one
/// (measured: 1.3e-15 of the largest harmonic for every output), so the bearings are
/// held to the loads' 1e-13; near a bearing resonance it can reach 1e2–1e3 (up to 5.9e-13
/// between the FFT and the direct sums over 2,000 speeds 500–6,000 rpm). With ν = 2 the
/// sums are direct, the same sums in the same order, and differ only by the coefficient
/// series: the truncated outputs' are computed to the harmonics their sums need
/// (`Responder::new_to`), the whole ones' to more, and the quadrature of the damping's
/// square-root terms takes its point count from the highest harmonic (4e-16 of the
/// largest harmonic, gearhbm-core's loads tests).
#[test]
fn truncated_outputs_are_the_first_harmonics_of_the_whole_ones() {
    let speeds = [700.0, 2500.0, 9000.0];
    for (case, h) in [
        (nasa(), 5),
        (
            nasa()
                .with_solver(&SolverOverrides {
                    order: Some(gearhbm_case::OrderValue::Number(12)),
                    subharmonic: Some(2),
                    ..SolverOverrides::default()
                })
                .unwrap(),
            4,
        ),
    ] {
        let all = run(&case, &speeds, SweepOptions::default());
        let cut = run(
            &case,
            &speeds,
            SweepOptions {
                outputs: Outputs::Truncated { harmonics: h },
                ..SweepOptions::default()
            },
        );
        for (a, c) in all.iter().zip(&cut) {
            assert_eq!(a.solution, c.solution);
            let h = h.min(a.solution.order);
            let same = |x: &Series, y: &Series, n: usize, tol: f64| {
                assert_eq!(y.harmonics(), n, "kept harmonics");
                let x = x.truncated(n);
                let err = x.add_scaled(-1.0, y).max_abs();
                assert!(err <= tol * x.max_abs(), "{err:e} of {:e}", x.max_abs());
            };
            for (x, y) in a.loads.iter().zip(&c.loads) {
                same(x, y, 2 * h, 1e-13);
            }
            for (x, y) in a.friction.iter().zip(&c.friction) {
                same(x, y, 3 * h, 1e-13);
            }
            let (x, y) = (a.bearings.as_ref().unwrap(), c.bearings.as_ref().unwrap());
            same(&x.xp, &y.xp, 2 * h, 1e-13);
            same(&x.yp, &y.yp, 3 * h, 1e-13);
            same(&x.xg, &y.xg, 2 * h, 1e-13);
            same(&x.yg, &y.yg, 3 * h, 1e-13);
        }
    }
}
