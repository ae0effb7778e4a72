//! The attractor census: each attractor checked by the flow alone (periodic over its
//! period and over no shorter one), each start's verdict checked by a long transient,
//! the attractors of nasa-like with 0.1 mm backlash against those docs/contact.md gives,
//! the linear limit, and the refusals.

use super::*;
use crate::contact::{Backlash, ContactDamping};
use crate::error::Error;
use crate::model::tests::nasa_input;
use crate::time::ShootingOptions;
use crate::time::switched::OrbitOptions;
use alloc::vec::Vec;

fn reference(model: &GearModel, b: f64) -> BacklashReference<'_> {
    BacklashReference::new(
        model,
        Backlash::new(b, ContactDamping::Contact).unwrap(),
        ShootingOptions::default(),
        OrbitOptions::default(),
    )
    .unwrap()
}

/// Scaled max-norm distance, as the census measures it (`x_s`, `2π x_s`).
fn distance(model: &GearModel, a: [f64; 2], b: [f64; 2]) -> f64 {
    let x_s = model.f_e / model.mean_mesh_stiffness();
    ((a[0] - b[0]).abs() / x_s).max((a[1] - b[1]).abs() / (core::f64::consts::TAU * x_s))
}

/// What the census claims, checked with the flow only: every attractor is stable and
/// returns to its start after `ν` cycles (1e-9: Newton's orbits close to about 1e-12)
/// but after no divisor of `ν` (then it would be of that shorter period: it must be
/// further than 1e-3 from its start, where distinct section points differ by order
/// one); its section is the flow's; the attractors are distinct; and the motion from
/// each settled start, followed 200 cycles beyond those the census took (it accepted
/// the orbit within 1e-2 of the state; `|μ|` ≤ 0.8 per period of at most 2 cycles
/// shrinks that by 1e-9 over 200 cycles), ends within 1e-6 of a section point of its
/// attractor.
fn check_census(r: &BacklashReference<'_>, c: &Census) {
    let model = r.model;
    let rpm = c.speed_rpm;
    for a in &c.attractors {
        let nu = a.orbit.subharmonic;
        assert!(a.orbit.stability.stable);
        assert_eq!(a.section.len(), nu);
        let end = r.monodromy(rpm, a.section[0], nu).unwrap().x_end;
        assert!(distance(model, end, a.section[0]) < 1e-9);
        for d in (1..nu).filter(|d| nu % d == 0) {
            let end = r.monodromy(rpm, a.section[0], d).unwrap().x_end;
            assert!(
                distance(model, end, a.section[0]) > 1e-3,
                "period {nu} is also {d}"
            );
        }
        for k in 1..nu {
            let p = r.monodromy(rpm, a.section[0], k).unwrap().x_end;
            assert!(distance(model, p, a.section[k]) < 1e-9);
        }
    }
    for (i, a) in c.attractors.iter().enumerate() {
        for b in &c.attractors[i + 1..] {
            let apart = a
                .section
                .iter()
                .all(|p| distance(model, *p, b.section[0]) > 1e-3);
            assert!(a.orbit.subharmonic != b.orbit.subharmonic || apart);
        }
    }
    let t_c = c.mesh_period;
    let mut counts = alloc::vec![0; c.attractors.len()];
    for (s, o) in c.starts.iter().zip(&c.outcomes) {
        let Outcome::Settled { attractor, cycles } = o else {
            continue;
        };
        counts[*attractor] += 1;
        let end = r
            .monodromy(rpm, [s[0], s[1] * t_c], cycles + 200)
            .unwrap()
            .x_end;
        let near = c.attractors[*attractor]
            .section
            .iter()
            .map(|p| distance(model, *p, end))
            .fold(f64::INFINITY, f64::min);
        assert!(near < 1e-6, "start {s:?}: {near:e} from its attractor");
    }
    let starts: Vec<usize> = c.attractors.iter().map(|a| a.starts).collect();
    assert_eq!(counts, starts);
    // an orbit of period 2 or more is reported from its section point of lowest δ
    for a in &c.attractors {
        assert!(a.section.iter().all(|p| p[0] >= a.section[0][0]));
    }
}

/// At 19,000 rpm docs/contact.md's independent check found three stable orbits: the
/// period-1 orbit that keeps contact, a period-2 orbit separated about two thirds of
/// the time (single-sided, `|μ|` about 0.79) and a period-2 orbit that strikes the back
/// flank. A 5 × 5 grid reaches all three.
#[test]
fn nasa_like_backlash_at_19000_rpm_has_three_attractors() {
    let model = GearModel::new(&nasa_input()).unwrap();
    let r = reference(&model, 1e-4);
    let grid = r.default_grid(19_000.0, 5).unwrap();
    let c = r
        .census(19_000.0, &grid, &CensusOptions::default())
        .unwrap();
    check_census(&r, &c);
    assert_eq!(c.unsettled() + c.failed(), 0);
    let kinds: Vec<(usize, bool, bool)> = c
        .attractors
        .iter()
        .map(|a| {
            let o = &a.orbit;
            (
                o.subharmonic,
                o.separated_fraction > 0.0,
                o.back_fraction > 0.0,
            )
        })
        .collect();
    assert_eq!(
        kinds,
        [(1, false, false), (2, true, true), (2, true, false)],
        "{kinds:?}"
    );
    let single = &c.attractors[2].orbit;
    assert!((0.6..0.72).contains(&single.separated_fraction));
    assert!((0.75..0.83).contains(&single.stability.max_multiplier));
    // the period-1 attractor is the orbit the shooting reference reports from the
    // linear state
    let lin = r.orbit(19_000.0, &OrbitGuess::Linear, 1).unwrap();
    assert!(distance(&model, lin.x0, c.attractors[0].orbit.x0) < 1e-9);
}

/// At 12,000 rpm, between the folds, the orbit that keeps contact and the separated
/// resonant orbit are both stable (docs/contact.md: `max|μ|` 0.5936 and 0.7735).
#[test]
fn nasa_like_backlash_at_12000_rpm_has_two_period_one_attractors() {
    let model = GearModel::new(&nasa_input()).unwrap();
    let r = reference(&model, 1e-4);
    let grid = r.default_grid(12_000.0, 4).unwrap();
    let c = r
        .census(12_000.0, &grid, &CensusOptions::default())
        .unwrap();
    check_census(&r, &c);
    assert_eq!(c.attractors.len(), 2);
    let mu: Vec<f64> = c
        .attractors
        .iter()
        .map(|a| a.orbit.stability.max_multiplier)
        .collect();
    // four digits of the shooting orbits (docs/contact.md's table); the continuation by
    // harmonic balance, another method, gives 0.594 and 0.774 to its three digits
    assert!(
        (mu[0] - 0.5936).abs() < 1e-4 && (mu[1] - 0.7735).abs() < 1e-4,
        "{mu:?}"
    );
    assert_eq!(c.attractors[0].orbit.drive_fraction, 1.0);
    assert!(c.attractors[1].orbit.separated_fraction > 0.5);
}

/// Where the teeth never separate the model is linear and its periodic orbit, stable,
/// attracts every start: one attractor, the linear shooting orbit.
#[test]
fn a_linear_regime_has_one_attractor() {
    let model = GearModel::new(&nasa_input()).unwrap();
    let r = reference(&model, f64::INFINITY);
    let grid = StartGrid {
        delta: [0.5e-5, 2.0e-5],
        velocity: [-0.05, 0.05],
        points: 3,
    };
    let c = r.census(2_000.0, &grid, &CensusOptions::default()).unwrap();
    check_census(&r, &c);
    assert_eq!(c.attractors.len(), 1);
    assert_eq!(c.attractors[0].starts, 9);
    let lin = r.linear_state(2_000.0).unwrap();
    assert!(distance(&model, lin, c.attractors[0].orbit.x0) < 1e-9);
}

/// A symmetric grid puts a start on the contact surface `d(0) = 0` with no rate, where
/// the contact state is undefined (the integrator stops there, grazing): it is moved off
/// it and settles like its neighbours.
#[test]
fn a_start_on_the_contact_surface_settles() {
    let model = GearModel::new(&nasa_input()).unwrap();
    let r = reference(&model, 1e-4);
    let grid = StartGrid {
        delta: [-1e-4, 1e-4],
        velocity: [-1.0, 1.0],
        points: 3,
    };
    assert!(grid.states().contains(&[0.0, 0.0]));
    let c = r
        .census(12_000.0, &grid, &CensusOptions::default())
        .unwrap();
    assert_eq!(c.failed(), 0, "{:?}", c.outcomes);
    assert_eq!(c.unsettled(), 0);
}

/// The attractors' presentation order moves the starts' indices with them: a 3-cycle,
/// which no permutation that is its own inverse can stand in for.
#[test]
fn reordering_moves_the_starts_with_their_attractors() {
    let settled = |attractor| Outcome::Settled {
        attractor,
        cycles: 1,
    };
    let mut outcomes = alloc::vec![settled(0), settled(1), Outcome::Unsettled, settled(2)];
    // place 0 gets item 2, place 1 item 0, place 2 item 1
    let items = super::attractors::reorder(alloc::vec!['a', 'b', 'c'], &[2, 0, 1], &mut outcomes);
    assert_eq!(items, ['c', 'a', 'b']);
    assert_eq!(
        outcomes,
        [settled(1), settled(2), Outcome::Unsettled, settled(0)]
    );
}

/// The result is the same on one thread and on two, bit for bit; and too few cycles
/// leave every start unsettled.
#[test]
fn threads_do_not_change_a_census_and_short_runs_stay_unsettled() {
    let model = GearModel::new(&nasa_input()).unwrap();
    let r = reference(&model, 1e-4);
    let grid = r.default_grid(17_000.0, 3).unwrap();
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                r.census(17_000.0, &grid, &CensusOptions::default())
                    .unwrap()
            })
    };
    assert_eq!(run(1), run(2));
    let short = CensusOptions {
        max_cycles: 2,
        ..CensusOptions::default()
    };
    let c = r.census(17_000.0, &grid, &short).unwrap();
    assert_eq!(c.unsettled(), 9);
    assert!(c.attractors.is_empty());
}

#[test]
fn bad_census_requests_are_refused_by_name() {
    let model = GearModel::new(&nasa_input()).unwrap();
    let r = reference(&model, 1e-4);
    let good = r.default_grid(17_000.0, 3).unwrap();
    let opts = CensusOptions::default();
    let key = |e: Error| match e {
        Error::Invalid { key, .. } => key,
        other => panic!("{other}"),
    };
    for (grid, want) in [
        (
            StartGrid {
                points: 1,
                ..good.clone()
            },
            "grid",
        ),
        (
            StartGrid {
                delta: [1e-5, 1e-5],
                ..good.clone()
            },
            "delta",
        ),
        (
            StartGrid {
                velocity: [f64::NAN, 1.0],
                ..good.clone()
            },
            "velocity",
        ),
    ] {
        assert_eq!(key(r.census(17_000.0, &grid, &opts).unwrap_err()), want);
    }
    for (o, want) in [
        (
            CensusOptions {
                max_period: 0,
                ..opts.clone()
            },
            "max_period",
        ),
        (
            CensusOptions {
                max_period: MAX_CENSUS_PERIOD + 1,
                ..opts.clone()
            },
            "max_period",
        ),
        (
            CensusOptions {
                max_cycles: 0,
                ..opts.clone()
            },
            "max_cycles",
        ),
    ] {
        assert_eq!(key(r.census(17_000.0, &good, &o).unwrap_err()), want);
    }
    assert_eq!(key(r.census(-1.0, &good, &opts).unwrap_err()), "speed_rpm");
    assert_eq!(key(r.default_grid(17_000.0, 1).unwrap_err()), "grid");
}

/// `census_with` calls `progress` once per start and gives the census of `census`;
/// a `false` from it stops the census (`None`), with no start begun after the one that
/// said so on one thread.
#[test]
fn progress_counts_the_starts_and_can_stop_the_census() {
    use core::sync::atomic::{AtomicUsize, Ordering};
    let model = GearModel::new(&nasa_input()).unwrap();
    let r = reference(&model, f64::INFINITY);
    let grid = StartGrid {
        delta: [0.5e-5, 2.0e-5],
        velocity: [-0.05, 0.05],
        points: 4,
    };
    let opts = CensusOptions::default();
    let calls = AtomicUsize::new(0);
    let counted = r
        .census_with(2_000.0, &grid, &opts, &|| {
            calls.fetch_add(1, Ordering::Relaxed);
            true
        })
        .unwrap()
        .unwrap();
    assert_eq!(calls.load(Ordering::Relaxed), 16);
    let plain = r.census(2_000.0, &grid, &opts).unwrap();
    assert_eq!(counted.outcomes, plain.outcomes);
    assert_eq!(counted.attractors[0].orbit.x0, plain.attractors[0].orbit.x0);

    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let calls = AtomicUsize::new(0);
    let stopped = pool.install(|| {
        r.census_with(2_000.0, &grid, &opts, &|| {
            calls.fetch_add(1, Ordering::Relaxed) + 1 < 3
        })
        .unwrap()
    });
    assert!(stopped.is_none());
    assert_eq!(calls.load(Ordering::Relaxed), 3);
}

/// A period-2 orbit's loads have every harmonic of `1/(2 t_c)`, the odd ones too: its
/// nodes span both mesh cycles. With `μ = 0` the equation of motion on both flanks and in
/// free flight, `m_e δ̈ + Σ_i N_i = F_e`, fixes the summed load,
/// `(Σ N)_q = m_e (2π q / (2 t_c))² δ_q` and a mean of `F_e`; on the double-sided
/// period-2 attractor of nasa-like with 0.1 mm backlash at 19,000 rpm (26 % of its
/// period on the back flank, 37 % separated) it holds to 7.9e-14 of the largest load
/// (asserted to 1e-9, the integrator's accuracy, as on the linear orbit) at each of the
/// 16 harmonics the orbit reports, where the odd harmonics of the summed load are of the
/// order of the largest load (asserted above 1e-3 of it).
#[test]
fn a_period_two_orbits_loads_balance_the_inertia() {
    use crate::loads::forces_on_orbit;
    let mut input = nasa_input();
    input.friction_coefficient = 0.0;
    let model = GearModel::new(&input).unwrap();
    let r = reference(&model, 1e-4);
    let grid = r.default_grid(19_000.0, 5).unwrap();
    let c = r
        .census(19_000.0, &grid, &CensusOptions::default())
        .unwrap();
    let a = c
        .attractors
        .iter()
        .find(|a| a.orbit.subharmonic == 2 && a.orbit.back_fraction > 0.0)
        .expect("the double-sided period-2 attractor");
    let orbit = &a.orbit;
    let nodes = r.orbit_nodes(orbit).unwrap();
    assert_eq!(nodes.periods, 2);
    let h = orbit.dte.harmonics();
    let (loads, _) = forces_on_orbit(&model, &nodes, orbit.mesh_period, 2, h, h, Some(r.law()));
    let scale = loads.iter().map(|l| l.max_abs()).fold(0.0, f64::max);
    let summed =
        |q: usize| -> num_complex::Complex64 { loads.iter().map(|l| l.complex(q as i64)).sum() };
    assert!((summed(0).re - model.f_e).abs() < 1e-9 * scale);
    let mut odd: f64 = 0.0;
    for q in 1..=h {
        let w = core::f64::consts::TAU * q as f64 / (2.0 * orbit.mesh_period);
        let inertia = orbit.dte.complex(q as i64) * (model.m_e * w * w);
        let err = (summed(q) - inertia).norm();
        assert!(err < 1e-9 * scale, "harmonic {q}: {err:e} N of {scale:e}");
        if q % 2 == 1 {
            odd = odd.max(summed(q).norm());
        }
    }
    assert!(odd > 1e-3 * scale, "{odd:e} of {scale:e}");
}
