//! The subharmonic index ν (docs/model.md §6): the periodic response of this linear system has
//! the mesh period, so with ν = 2 every odd ϑ-harmonic must vanish and ϑ-harmonic 2q must
//! be mesh harmonic q of the ν = 1 solution.

use std::path::Path;

use gearhbm::case::Case;
use gearhbm::core::hbm::{Method, Order, SolverOptions, Variant};
use gearhbm::core::solver::Solver;

fn solve(c: &Case, method: Method, n: usize, points: usize, nu: usize, rpm: f64) -> Vec<f64> {
    let o = SolverOptions {
        method,
        order: Order::Given(n),
        variant: Variant::Exact,
        points,
        subharmonic: nu,
    };
    Solver::new(c.model(), o)
        .unwrap()
        .solve(rpm)
        .unwrap()
        .dte
        .to_vec()
}

#[test]
fn nu_two_reproduces_nu_one() {
    let c = Case::load(Path::new("examples/cases/unequal.toml")).unwrap();
    let rpm = 2500.0;
    // Collocation: with ν = 2 the M samples visit each of M/2 points twice, so M = 264,
    // ν = 2 is the M = 132, ν = 1 collocation (same points, same aliasing); Galerkin: the
    // ν = 2 projection onto N = 16 ϑ-harmonics is the ν = 1 one onto 8 mesh harmonics.
    for (method, m2, m1) in [(Method::Collocation, 264, 132), (Method::Galerkin, 0, 0)] {
        let two = solve(&c, method, 16, m2, 2, rpm);
        let one = solve(&c, method, 8, m1, 1, rpm);
        let scale = one.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        assert!((two[0] - one[0]).abs() < 1e-12 * scale);
        for q in 1..=16 {
            let (a, b) = (two[2 * q - 1], two[2 * q]);
            if q % 2 == 1 {
                assert!(
                    a.abs().max(b.abs()) < 1e-12 * scale,
                    "{method:?}: odd harmonic {q} = ({a:e}, {b:e})"
                );
            } else {
                let (ra, rb) = (one[q - 1], one[q]);
                assert!(
                    (a - ra).abs() < 1e-12 * scale && (b - rb).abs() < 1e-12 * scale,
                    "{method:?}: ϑ-harmonic {q} ({a:e}, {b:e}) vs mesh harmonic {} ({ra:e}, {rb:e})",
                    q / 2
                );
            }
        }
    }
}
