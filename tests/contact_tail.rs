//! The contact metrics of a harmonic balance series whose truncated tail moves its
//! minimum: a generated pair with a stiffness table that jumps (its `δ″` jumps, so the
//! harmonics fall as `q⁻³`), at low speed. The series' own minimum is off by 1.4e-3 of
//! the mean deflection (more than the 1e-3 promised); the responder takes the metrics
//! on the orbit there, and `solve` and `sweep` then agree with `--method time` to the
//! accuracy of the orbit it uses (4 stages, step scale 2: 3e-5 of the mean measured).

use std::path::Path;

use gearhbm::case::{Case, OrderValue, SolverOverrides, SweepOptions};
use gearhbm::core::contact::ContactSummary;
use gearhbm::core::hbm::Method;

const RPM: f64 = 565.7;

#[test]
fn a_series_tail_does_not_move_the_reported_minimum() {
    let case = Case::load(Path::new("tests/data/tail-pair.toml")).unwrap();
    let time = case
        .with_solver(&SolverOverrides {
            method: Some(Method::Time),
            order: Some(OrderValue::Number(8)),
            ..Default::default()
        })
        .unwrap();
    let exact = time.solve(RPM).unwrap().contact.min_deflection;
    let r = case.solve(RPM).unwrap();
    let mean = r.solution.dte.mean.abs();
    let series = ContactSummary::of(case.model(), case.contact(), &r.solution.dte, 1)
        .unwrap()
        .min_deflection;
    // the case still shows what it is here for: the series alone misses the promise
    assert!(
        (series - exact).abs() > 1e-3 * mean,
        "series {series:e} against the orbit's {exact:e}"
    );
    assert!(
        (r.contact.min_deflection - exact).abs() < 1e-4 * mean,
        "reported {:e} against the orbit's {exact:e}",
        r.contact.min_deflection
    );
    let swept = case.sweep(&[RPM], &SweepOptions::default()).unwrap();
    assert_eq!(swept[0].contact, r.contact);
}
