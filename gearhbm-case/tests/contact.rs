//! The contact-loss model through the case API: the linear model's contact flag, the
//! backlash model by harmonic balance and by shooting, continuation through the folds.

use gearhbm_case::{Case, OrderValue, SolverOverrides};
use gearhbm_core::contact::shooting::{BacklashReference, OrbitGuess};
use gearhbm_core::contact::{Backlash, BacklashSolver, ContactModel, Impact, Start};
use gearhbm_core::hbm::Method;

fn nasa() -> Case {
    Case::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/cases/nasa-like.toml"
    ))
    .unwrap()
}

fn backlash(c: &Case, b: f64) -> Case {
    c.with_all([
        ("contact.model", toml::Value::String("backlash".into())),
        ("contact.backlash", toml::Value::Float(b)),
    ])
    .unwrap()
}

fn with_order(c: &Case, method: Method, n: i64) -> Case {
    c.with_solver(&SolverOverrides {
        method: Some(method),
        order: Some(OrderValue::Number(n)),
        ..Default::default()
    })
    .unwrap()
}

/// Mesh orders 1–4 of `a` within 1e-4 of `|δ₁|` of the reference `b` (the automatic
/// order's tolerance; shooting resolves its orbit to ~1e-15).
fn assert_orders_agree(a: &gearhbm_core::series::Series, b: &gearhbm_core::series::Series) {
    let d1 = b.amplitude(1);
    for n in 1..=4 {
        let (x, y) = (a.coef(n), b.coef(n));
        let e = (x.0 - y.0).hypot(x.1 - y.1) / d1;
        assert!(e < 1e-4, "order {n}: {e:e}");
    }
}

/// The contact law of a backlash case.
fn law_of(c: &Case) -> Backlash {
    let ContactModel::Backlash(law) = c.contact() else {
        panic!("a backlash case")
    };
    *law
}

/// The linear model says where it does not hold: nasa-like loses contact over about
/// 13,700–17,600 rpm at its design torque (min d < 0 there), on both sides it keeps it.
#[test]
fn linear_model_flags_contact_loss() {
    let c = with_order(&nasa(), Method::Galerkin, 32);
    for (rpm, lost) in [
        (12_500.0, false),
        (14_500.0, true),
        (15_500.0, true),
        (17_000.0, true),
        (18_500.0, false),
    ] {
        let r = c.solve(rpm).unwrap();
        let k = &r.contact;
        assert_eq!(k.contact_loss, lost, "{rpm} rpm: {k:?}");
        assert_eq!(k.min_deflection < 0.0, lost);
        assert_eq!(k.impact == Impact::None, !lost);
        // the deflection's extremes bound its mean
        assert!(k.min_deflection < r.solution.dte.mean);
        let total = k.drive_fraction + k.separated_fraction + k.back_fraction;
        assert!((total - 1.0).abs() < 1e-12);
    }
}

/// Where the linear solution keeps contact the backlash model returns it (to the
/// round-off of Newton's first residual, which is zero), with the same loads.
#[test]
fn backlash_without_separation_is_linear() {
    let lin = with_order(&nasa(), Method::Galerkin, 24);
    let nl = backlash(&lin, 1.0e-4);
    for rpm in [2000.0, 9000.0] {
        let (a, b) = (lin.solve(rpm).unwrap(), nl.solve(rpm).unwrap());
        let scale = a.solution.dte.max_abs();
        assert!(
            a.solution.dte.add_scaled(-1.0, &b.solution.dte).max_abs() <= 1e-12 * scale,
            "{rpm} rpm"
        );
        for (x, y) in a.loads.iter().zip(&b.loads) {
            assert!(x.add_scaled(-1.0, y).max_abs() <= 1e-9 * x.max_abs());
        }
        assert_eq!(b.contact.impact, Impact::None);
        assert_eq!(b.contact.model.name(), "backlash");
    }
}

/// At 15,500 rpm the teeth separate: harmonic balance and the event-located shooting
/// reference agree on mesh orders 1–4 to 1e-4 of |δ₁| and on the contact fractions.
#[test]
fn backlash_harmonic_balance_against_shooting() {
    let c = backlash(&nasa(), 1.0e-4);
    let hbm = c.solve(15_500.0).unwrap();
    let time = with_order(&c, Method::Time, 16).solve(15_500.0).unwrap();
    assert_eq!(time.solution.method, Method::Time);
    assert_orders_agree(&hbm.solution.dte, &time.solution.dte);
    assert!(hbm.contact.separated_fraction > 0.05);
    assert!((hbm.contact.separated_fraction - time.contact.separated_fraction).abs() < 1e-3);
    assert_eq!(
        hbm.solution.stability.as_ref().map(|s| s.stable),
        time.solution.stability.as_ref().map(|s| s.stable)
    );
    // loads vanish while separated: the pair loads' means fall below the linear ones
    let lin = with_order(&nasa(), Method::Galerkin, 32)
        .solve(15_500.0)
        .unwrap();
    let mean = |r: &gearhbm_case::Response| r.loads.iter().map(|l| l.mean).sum::<f64>();
    assert!(mean(&hbm) > 0.0 && (mean(&hbm) - mean(&lin)).abs() > 1e-3 * mean(&lin));
}

/// Just above the fold where nasa-like's resonance leans over (0.1 mm backlash, 14,000
/// rpm), Newton from the linear state does not converge; the shooting reference then
/// reports the stable orbit the motion from that state settles on, and it is the one the
/// harmonic balance reaches: harmonics 1–4 within 1e-4 of `|δ₁|` (both resolve the orbit
/// to better than 1e-4 of `|δ₁|`: the automatic order's estimate, and shooting's ~1e-15),
/// separated fraction within 1e-3, both stable.
#[test]
fn shooting_settles_where_newton_from_the_linear_state_fails() {
    let rpm = 14_000.0;
    let c = backlash(&nasa(), 1.0e-4);
    let law = law_of(&c);
    let reference =
        BacklashReference::new(c.model(), law, Default::default(), Default::default()).unwrap();
    assert!(reference.orbit(rpm, &OrbitGuess::Linear, 1).is_err());
    let time = with_order(&c, Method::Time, 8).solve(rpm).unwrap();
    let hbm = c.solve(rpm).unwrap();
    assert_orders_agree(&hbm.solution.dte, &time.solution.dte);
    assert!(time.contact.separated_fraction > 0.3);
    assert!((hbm.contact.separated_fraction - time.contact.separated_fraction).abs() < 1e-3);
    assert!(time.solution.stability.as_ref().is_some_and(|s| s.stable));
}

/// A 39/72 pair (rectangular stiffness, static error, 0.1 mm backlash) drawn at random by
/// an outside check of the backlash model, at 3,727.5 rpm: Newton from the linear
/// solution fails, and the homotopy from the linear model meets a corner of its path at
/// θ ≈ 0.74 (a kink of the piecewise-smooth residual, where a switch appears). It used to
/// stop there, and the solver fell back to the orbit the motion settles on; the
/// continuation now steps over the corner, and the homotopy's answer is the shooting
/// reference's: harmonics 1–4 within 1e-4 of `|δ₁|` (the automatic order's tolerance),
/// both stable. (The transient start is tested in the core,
/// `transient_start_reaches_the_settled_orbit`.)
#[test]
fn homotopy_steps_over_a_kink_to_the_shooting_orbit() {
    let rpm = 3_727.524;
    let c = Case::parse(RANDOM_PAIR, "random pair", std::path::Path::new(".")).unwrap();
    let law = law_of(&c);
    let solver = BacklashSolver::new(c.model(), law, c.options()).unwrap();
    let hbm = solver.solve_with_stability(rpm).unwrap();
    assert_eq!(hbm.start, Start::Homotopy);
    let time = with_order(&c, Method::Time, 8).solve(rpm).unwrap();
    assert_orders_agree(&hbm.solution.dte, &time.solution.dte);
    assert!((hbm.contact.separated_fraction - time.contact.separated_fraction).abs() < 1e-3);
    assert!(hbm.solution.stability.as_ref().is_some_and(|s| s.stable));
    assert!(time.solution.stability.as_ref().is_some_and(|s| s.stable));
}

const RANDOM_PAIR: &str = r#"[pair]
pinion_teeth = 39
gear_teeth = 72
base_radius_pinion = 0.06050726913771925
base_radius_gear = 0.1117057276388663
outside_radius_pinion = 0.07014311663421383
outside_radius_gear = 0.12663436522929694
center_distance = 0.19001601800164325
pressure_angle_deg = 25.0
inertia_pinion = 0.004292038698209779
inertia_gear = 0.04985803827377358
mass_pinion = 1.925883191372649
mass_gear = 6.563956912607371
[load]
torque_pinion = 350.5979621943707
[mesh]
friction_coefficient = 0.0643408751564831
damping_ratio = 0.056817462259884266
[mesh.stiffness]
kind = "rectangular"
k = 215791906.3441188
[mesh.static_error]
tau = [0.0, 0.25, 0.5, 0.75]
e = [-2.990004718542647e-06, 7.453972911225014e-07, 2.8682426708961184e-06, -7.940678374945828e-07]
[contact]
model = "backlash"
backlash = 0.0001
damping = "contact"
"#;

/// The automatic order's corrections of a branch onto higher orders run on all cores,
/// the first ones while the continuation goes on; the branch and its estimate are the
/// same bit for bit with one thread and with two. Over 17,000–18,000 rpm at a tolerance
/// of 1e-6 the order-16 branch fails it (its estimate is 3.5e-6), so the branch reported
/// is the corrected order-32 one.
#[test]
fn auto_order_branch_does_not_depend_on_the_thread_count() {
    let c = backlash(&nasa(), 1.0e-4)
        .with_all([("solver.tolerance", toml::Value::Float(1e-6))])
        .unwrap();
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| c.continue_branch(17_000.0, 18_000.0, &mut |_| true))
            .unwrap()
    };
    let (one, two) = (run(1), run(2));
    assert_eq!((one.order, two.order), (32, 32));
    // the corrected branch still starts and ends at the speeds asked for
    assert!(one.complete);
    assert_eq!(one.points[0].speed_rpm, 17_000.0);
    let end = one.points.last().unwrap().speed_rpm;
    assert!((end - 18_000.0).abs() <= 1e-9 * 18_000.0, "{end}");
    assert!(one.error_estimate.is_some_and(|e| e > 0.0));
    assert_eq!(one.error_estimate, two.error_estimate);
    assert_eq!(one.points.len(), two.points.len());
    for (a, b) in one.points.iter().zip(&two.points) {
        assert_eq!(a.speed_rpm, b.speed_rpm);
        assert_eq!(a.dte, b.dte);
    }
}

/// Continuation by harmonic balance at a fixed order turns at two folds on nasa-like
/// with 0.1 mm of backlash (the resonance leans to lower speeds), stability changing at
/// each.
#[test]
fn continuation_through_two_folds() {
    let c = with_order(&backlash(&nasa(), 1.0e-4), Method::Galerkin, 16);
    let b = c
        .continue_branch(12_000.0, 19_000.0, &mut |_| true)
        .unwrap();
    assert!(b.complete, "{} points", b.points.len());
    assert_eq!(b.folds.len(), 2, "{:?}", b.folds);
    let (hi, lo) = (b.folds[0], b.folds[1]);
    assert!(
        (13_000.0..14_500.0).contains(&hi) && (9_000.0..10_000.0).contains(&lo),
        "{hi} {lo}"
    );
    let stable: Vec<bool> = b
        .points
        .iter()
        .map(|p| p.stability.as_ref().is_some_and(|s| s.stable))
        .collect();
    let changes = stable.windows(2).filter(|w| w[0] != w[1]).count();
    assert!(changes >= 2, "stability changes {changes}");
}

/// A corner of the branch: on this generated pair (35/89 teeth, 0.1 mm backlash, contact
/// damping) a short contact interval appears at 3,334.27 rpm on the double-sided-impact
/// branch, where the Jacobian of the harmonic balance jumps (the damping force switches
/// on with `d′ ≠ 0` at the new switching instants) and the tangent turns by the same
/// angle at any step. The continuation used to halve its step there until it stopped;
/// it now steps over the corner, and its largest multiplier jumps there (0.553 → 0.648)
/// as the shooting reference's does, which also passes it.
#[test]
fn continuation_steps_over_a_corner_of_the_branch() {
    let c = Case::parse(CORNER_PAIR, "corner pair", std::path::Path::new(".")).unwrap();
    let c = with_order(&c, Method::Galerkin, 32);
    let b = c.continue_branch(3_300.0, 3_400.0, &mut |_| true).unwrap();
    assert!(
        b.complete,
        "stopped at {} rpm",
        b.points.last().unwrap().speed_rpm
    );
    let mu: Vec<(f64, f64)> = b
        .points
        .iter()
        .map(|p| (p.speed_rpm, p.stability.as_ref().unwrap().max_multiplier))
        .collect();
    let before = mu.iter().rfind(|(r, _)| *r < 3_334.0).unwrap().1;
    let after = mu.iter().find(|(r, _)| *r > 3_334.5).unwrap().1;
    assert!(
        (0.54..0.57).contains(&before) && (0.63..0.67).contains(&after),
        "{before} {after}"
    );
    // the shooting reference past the corner: the same orbit to the harmonic balance's
    // error at N = 32 (1.8e-4 of |δ₁| at N = 16 here, falling as N⁻³)
    let p = b.points.iter().find(|p| p.speed_rpm > 3_350.0).unwrap();
    let law = law_of(&c);
    let r = BacklashReference::new(
        c.model(),
        law,
        gearhbm_core::time::ShootingOptions::default(),
        gearhbm_core::time::switched::OrbitOptions::default(),
    )
    .unwrap();
    let o = r
        .orbit(p.speed_rpm, &OrbitGuess::Series(p.dte.clone()), 1)
        .unwrap();
    assert_orders_agree(&p.dte, &o.dte);
    let mine = p.stability.as_ref().unwrap().max_multiplier;
    assert!(
        (o.stability.max_multiplier - mine).abs() < 2e-3,
        "{} vs {mine}",
        o.stability.max_multiplier
    );
}

const CORNER_PAIR: &str = r#"[pair]
pinion_teeth = 35
gear_teeth = 89
base_radius_pinion = 0.05427785468464662
base_radius_gear = 0.13802083048381567
outside_radius_pinion = 0.062150567291632375
outside_radius_gear = 0.15279331112592767
center_distance = 0.20814259695282625
pressure_angle_deg = 22.5
inertia_pinion = 0.003955739731867383
inertia_gear = 0.16539240355858306
mass_pinion = 2.292150075028819
mass_gear = 14.821323056574101
[load]
torque_pinion = 509.56721125372326
[mesh]
friction_coefficient = 0.06500709739140725
damping_ratio = 0.06985027612149759
[mesh.stiffness]
kind = "profile"
rho = [0.0, 0.23526492334162996, 0.30889733729781355, 0.740982461083128, 0.7893811436261488, 1.018673763931564, 1.6591890325875946]
k = [132861113.6849875, 192105324.24268186, 148992454.55637547, 142419881.09995052, 108850311.50532292, 118424558.76723658, 166590017.2212215]
[mesh.static_error]
tau = [0.0, 0.25, 0.5, 0.75]
e = [-2.7860833172407037e-06, 2.277389835206106e-06, 5.977085097171032e-07, 1.6686504392594599e-06]
[contact]
model = "backlash"
backlash = 1e-4
damping = "contact"
"#;

/// The linear model has one solution per speed: `continue` is refused, naming the key.
#[test]
fn continuation_needs_the_backlash_model() {
    let e = nasa()
        .continue_branch(1000.0, 2000.0, &mut |_| true)
        .unwrap_err();
    assert_eq!(e.key(), Some("contact.model"), "{e}");
}

/// The fold speeds of harmonic balance (automatic order) and of the shooting
/// continuation agree to 1e-3 relative.
#[test]
#[cfg_attr(debug_assertions, ignore = "two whole branches: release only")]
fn fold_speeds_of_both_methods_agree() {
    let c = backlash(&nasa(), 1.0e-4);
    let hbm = c
        .continue_branch(12_000.0, 19_000.0, &mut |_| true)
        .unwrap();
    let time = with_order(&c, Method::Time, 8)
        .continue_branch(12_000.0, 19_000.0, &mut |_| true)
        .unwrap();
    assert_eq!(hbm.folds.len(), 2);
    assert_eq!(time.folds.len(), 2);
    for (a, b) in hbm.folds.iter().zip(&time.folds) {
        assert!((a - b).abs() <= 1e-3 * b, "{a} vs {b}");
    }
    assert_eq!(hbm.converged, Some(true));
}

/// At 14,000 rpm on nasa-like with 0.1 mm of backlash (inside the range the resonance
/// leans over) Newton from the linear solution does not converge; the branch then starts
/// from the orbit the single-speed solver reaches (its homotopy; for shooting, the orbit
/// the motion settles on), by both methods, instead of failing.
#[test]
fn continuation_starts_where_newton_from_the_linear_solution_fails() {
    use gearhbm_core::contact::harmonic_balance::BacklashHbm;
    let c = backlash(&nasa(), 1.0e-4);
    let ContactModel::Backlash(law) = *c.contact() else {
        panic!("backlash case");
    };
    let hbm = BacklashHbm::new(c.model(), law, 16, 1).unwrap();
    assert!(hbm.solve(16, c.model().mesh_period_rpm(14_000.0)).is_err());
    let at = c.solve(14_000.0).unwrap();
    for case in [c.clone(), with_order(&c, Method::Time, 8)] {
        let b = case
            .continue_branch(14_000.0, 14_600.0, &mut |_| true)
            .unwrap();
        assert!(b.complete, "{:?}: {} points", b.method, b.points.len());
        assert_eq!(b.points[0].speed_rpm, 14_000.0);
        assert_orders_agree(&b.points[0].dte, &at.solution.dte);
    }
}
