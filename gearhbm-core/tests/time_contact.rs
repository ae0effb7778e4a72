//! The shooting reference's contact metrics come from its orbit, not from the harmonics
//! it reports: the same at every order, and equal to the minimum and the share below zero
//! of a dense sampling of the orbit ([`gearhbm_core::time::sample`], an independent way
//! through the same integrator).

mod common;

use gearhbm_core::hbm::{Method, SolverOptions, Variant};
use gearhbm_core::model::{GearInput, GearModel};
use gearhbm_core::reference::SdofSystem;
use gearhbm_core::solver::Solver;
use gearhbm_core::time::{Output, ShootingOptions, periodic_steady_state, sample};

/// Samples of the orbit over one mesh period.
const SAMPLES: usize = 10_000;

/// nasa-like, and with a static error of ±1 µm (four nodes) so that `d = δ − ε` has kinks.
fn inputs() -> [GearInput; 2] {
    let plain = common::nasa_input();
    let with_error = GearInput {
        static_error: Some((vec![0.0, 0.25, 0.5, 0.75], vec![0.0, 1e-6, 0.0, -1e-6])),
        ..common::nasa_input()
    };
    [plain, with_error]
}

#[test]
fn time_method_contact_metrics_are_those_of_the_orbit() {
    for input in inputs() {
        let model = GearModel::new(&input).unwrap();
        // in contact throughout, and (15,500 rpm) separated over a third of the period
        for rpm in [2000.0, 15_500.0] {
            let summary = |n: usize| {
                let solver = Solver::new(
                    &model,
                    SolverOptions::given(Method::Time, n, Variant::Exact),
                )
                .unwrap();
                let (sol, contact) = solver.solve_with_contact(rpm, false).unwrap();
                (
                    sol,
                    contact.expect("the time method reports its orbit's metrics"),
                )
            };
            let (sol, c8) = summary(8);
            let (_, c64) = summary(64);
            let mean = sol.dte.mean;
            // one orbit, whatever number of harmonics is reported (the grids differ: the
            // step rule resolves the highest harmonic; both integrate to 1e-12)
            assert!(
                (c8.min_deflection - c64.min_deflection).abs() < 1e-11 * mean,
                "{rpm} rpm: {:e} vs {:e}",
                c8.min_deflection,
                c64.min_deflection
            );
            assert!((c8.separated_fraction - c64.separated_fraction).abs() < 1e-9);

            let t_c = model.mesh_period_rpm(rpm);
            let sys = SdofSystem::new(&model, t_c);
            let opts = ShootingOptions::default();
            let orbit = periodic_steady_state(&sys, &opts, &[Output::State(0)]).unwrap();
            let taus: Vec<f64> = (0..SAMPLES).map(|j| j as f64 / SAMPLES as f64).collect();
            let xs = sample(&sys, &opts, &orbit.x0, &taus).unwrap();
            let eps = |t: f64| model.static_error.as_ref().map_or(0.0, |(e, _)| e.eval(t));
            let d: Vec<f64> = xs.iter().zip(&taus).map(|(x, &t)| x[0] - eps(t)).collect();
            let sampled_min = d.iter().copied().fold(f64::INFINITY, f64::min);
            // the samples can only lie above the minimum, by at most max|d″| (Δτ/2)²/2,
            // with max|d″| from the samples' second differences; 1e-12 of the mean below
            // it is the integrator's accuracy. (At a kink of ε the bound would not hold in
            // general, but ε's nodes 0, 0.25, 0.5, 0.75 are samples here, so a minimum at
            // a kink is sampled exactly.)
            let dt = 1.0 / SAMPLES as f64;
            let curvature = (0..SAMPLES)
                .map(|j| {
                    let (a, b) = ((j + SAMPLES - 1) % SAMPLES, (j + 1) % SAMPLES);
                    (d[a] - 2.0 * d[j] + d[b]).abs() / (dt * dt)
                })
                .fold(0.0, f64::max);
            let gap = sampled_min - c8.min_deflection;
            let bound = 0.5 * curvature * (0.5 * dt) * (0.5 * dt);
            assert!(
                (-1e-12 * mean..=bound + 1e-12 * mean).contains(&gap),
                "{rpm} rpm: sampled {sampled_min:e}, watched {:e}, bound {bound:e}",
                c8.min_deflection
            );
            // the share of samples with d ≤ 0: off by at most one sample per crossing
            let share = d.iter().filter(|&&v| v <= 0.0).count() as f64 / SAMPLES as f64;
            let crossings = (0..SAMPLES)
                .filter(|&j| (d[j] <= 0.0) != (d[(j + 1) % SAMPLES] <= 0.0))
                .count();
            assert!(
                (share - c8.separated_fraction).abs() <= crossings as f64 / SAMPLES as f64,
                "{rpm} rpm: sampled share {share}, watched {}",
                c8.separated_fraction
            );
            assert_eq!(c8.contact_loss, rpm > 10_000.0, "{rpm} rpm");
        }
    }
}
