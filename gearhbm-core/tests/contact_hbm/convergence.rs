//! Convergence with the order N of the nonlinear harmonic balance of the backlash model
//! (docs/contact.md): the contact force's harmonics by exact integrals between the
//! switching instants against alternating frequency/time (AFT), measured against the
//! independent RK4 reference of `crate::rk4` and against the exact method at N = 256.
//! Run with `--nocapture` for the table docs/contact.md shows.

use crate::rk4::Reference;
use gearhbm_core::contact::harmonic_balance::{BacklashHbm, ForceHarmonics, resize, to_series};
use gearhbm_core::contact::{Backlash, ContactDamping};
use gearhbm_core::model::GearModel;
use gearhbm_core::series::Series;
use nalgebra::DVector;

const ORDERS: [usize; 5] = [8, 16, 32, 64, 128];
const TOP: usize = 256;

fn error(x: &Series, r: &Series) -> f64 {
    (0..=4)
        .map(|n| {
            let (a, b) = x.coef(n);
            let (ra, rb) = r.coef(n);
            (a - ra).hypot(b - rb)
        })
        .fold(0.0, f64::max)
        / r.amplitude(1)
}

struct Row {
    exact_ref: Vec<f64>,
    exact_self: Vec<f64>,
    aft: Vec<(usize, Vec<Option<f64>>)>,
}

/// Errors at `rpm` on the orbit Newton reaches from `start` (an exact N = 32 solution).
fn study(model: &GearModel, law: Backlash, rpm: f64, start: &DVector<f64>) -> Row {
    let t_c = model.mesh_period_rpm(rpm);
    let mut top = BacklashHbm::new(model, law, TOP, 1).unwrap();
    top.force = ForceHarmonics::Exact;
    let best = to_series(&top.solve_from(TOP, t_c, &resize(start, TOP)).unwrap().delta);
    let r = Reference::new(model, law.backlash, false, rpm, 4000);
    let x0 = [best.eval(0.0), {
        let d = best.derivative();
        d.eval(0.0)
    }];
    let x = r.periodic(x0, 1).unwrap();
    let h = r.harmonics(x, 1, 4);
    let mut reference = Series::zeros(4);
    reference.mean = h[0].0;
    for (q, &(a, b)) in h.iter().enumerate().skip(1) {
        reference.cos[q - 1] = a;
        reference.sin[q - 1] = b;
    }
    let mut exact_ref = Vec::new();
    let mut exact_self = Vec::new();
    let mut aft = vec![(4usize, Vec::new()), (16, Vec::new())];
    for &n in &ORDERS {
        let hbm = BacklashHbm::new(model, law, n, 1).unwrap();
        let s = to_series(&hbm.solve_from(n, t_c, &resize(start, n)).unwrap().delta);
        exact_ref.push(error(&s, &reference));
        exact_self.push(error(&s, &best));
        for (over, v) in aft.iter_mut() {
            let mut a = BacklashHbm::new(model, law, n, 1).unwrap();
            a.force = ForceHarmonics::Aft {
                oversampling: *over,
            };
            v.push(
                a.solve_from(n, t_c, &resize(start, n))
                    .ok()
                    .map(|s| error(&to_series(&s.delta), &best)),
            );
        }
    }
    Row {
        exact_ref,
        exact_self,
        aft,
    }
}

fn print(name: &str, row: &Row) {
    println!("{name}");
    println!("  N:                {:?}", ORDERS);
    println!("  exact vs RK4:     {}", fmt(&row.exact_ref));
    println!("  exact vs N={TOP}: {}", fmt(&row.exact_self));
    for (over, v) in &row.aft {
        let s: Vec<String> = v
            .iter()
            .map(|e| e.map_or("  failed".into(), |e| format!("{e:8.1e}")))
            .collect();
        println!("  AFT M={over:2}(2N+1):  {}", s.join(" "));
    }
}

fn fmt(v: &[f64]) -> String {
    v.iter()
        .map(|e| format!("{e:8.1e}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Exact integrals converge about as N⁻³ (the force jumps at the switching instants, so
/// `δ″` jumps and `δ_n ~ n⁻³`); AFT has an error of order `1/M` from the same jumps and
/// stays orders of magnitude behind at every N. The assertions: exact is the more
/// accurate at every N ≥ 16, and gains at least a factor 4 per doubling up to N = 64.
#[test]
#[cfg_attr(debug_assertions, ignore = "release only: orders up to 256")]
fn exact_integrals_beat_aft() {
    let nasa = crate::fixtures::nasa_like();
    let law = Backlash::new(1e-4, ContactDamping::Contact).unwrap();
    let low = crate::fixtures::low_torque();
    let law_low = Backlash::new(3e-6, ContactDamping::Contact).unwrap();
    let cases: Vec<(&str, &GearModel, Backlash, f64)> = vec![
        ("nasa-like 15,500 rpm (single-sided)", &nasa, law, 15500.0),
        ("nasa-like 17,000 rpm (single-sided)", &nasa, law, 17000.0),
        (
            "low-torque 15,000 rpm (double-sided)",
            &low,
            law_low,
            15000.0,
        ),
    ];
    for (name, model, law, rpm) in cases {
        let hbm = BacklashHbm::new(model, law, 32, 1).unwrap();
        let t_c = model.mesh_period_rpm(rpm);
        // the low-torque case has coexisting orbits at 15,000 rpm: take the double-sided
        // one by continuing the 32-order solution from the resonant side
        let start = if rpm == 15000.0 {
            use gearhbm_core::contact::branch::{SpeedBranchOptions, continue_speed};
            let b = continue_speed(
                &hbm,
                10000.0,
                22000.0,
                &SpeedBranchOptions {
                    order: 32,
                    ..Default::default()
                },
                None,
                &mut |_| true,
            )
            .unwrap();
            let p = b
                .points
                .iter()
                .filter(|p| p.contact.back_fraction > 0.2)
                .min_by(|a, b| {
                    (a.speed_rpm - rpm)
                        .abs()
                        .total_cmp(&(b.speed_rpm - rpm).abs())
                })
                .unwrap();
            hbm.solve_from(32, t_c, &DVector::from_vec(p.dte.to_vec()))
                .unwrap()
                .delta
        } else {
            hbm.solve(32, t_c).unwrap().delta
        };
        let row = study(model, law, rpm, &start);
        print(name, &row);
        for (i, e) in row.exact_self.iter().enumerate().skip(1) {
            for (_, v) in &row.aft {
                if let Some(a) = v[i] {
                    assert!(
                        *e < a,
                        "{name}: N = {}: exact {e:.2e} vs AFT {a:.2e}",
                        ORDERS[i]
                    );
                }
            }
        }
        for i in 0..3 {
            assert!(
                row.exact_self[i + 1] < 0.25 * row.exact_self[i],
                "{name}: {:?}",
                row.exact_self
            );
        }
    }
}
