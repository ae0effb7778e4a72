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

/// `min_deflection` of the shooting reference (`--method time`), taken on its orbit.
fn orbit_minimum(case: &Case, rpm: f64) -> f64 {
    let time = case
        .with_solver(&SolverOverrides {
            method: Some(Method::Time),
            order: Some(OrderValue::Number(8)),
            ..Default::default()
        })
        .unwrap();
    time.solve(rpm).unwrap().contact.min_deflection
}

#[test]
fn a_series_tail_does_not_move_the_reported_minimum() {
    let case = Case::load(Path::new("tests/data/tail-pair.toml")).unwrap();
    let exact = orbit_minimum(&case, RPM);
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

/// Two speeds where the upper half's *value* at the minimum is below the limit while the
/// series' minimum is off by more than 1e-3 of the mean (the value passes through zero
/// with its carrier's phase): the envelope of the upper half catches them, and the
/// metrics are the orbit's. Found on generated pairs (250–2,000 rpm, 1,426 speeds).
#[test]
fn the_envelope_catches_a_tail_whose_value_vanishes_at_the_minimum() {
    use gearhbm::core::contact::summary::upper_half_envelope_at;
    for (path, rpm) in [
        ("tests/data/profile-tail-pair.toml", 401.4),
        ("tests/data/tail-pair.toml", 689.8),
    ] {
        let case = Case::load(Path::new(path)).unwrap();
        let exact = orbit_minimum(&case, rpm);
        let r = case.solve(rpm).unwrap();
        let dte = &r.solution.dte;
        let mean = dte.mean.abs();
        let (series, at) = ContactSummary::located(case.model(), case.contact(), dte, 1).unwrap();
        let n = dte.harmonics();
        let value: f64 = (n / 2 + 1..=n)
            .map(|q| {
                let th = std::f64::consts::TAU * q as f64 * at;
                dte.cos[q - 1] * th.cos() + dte.sin[q - 1] * th.sin()
            })
            .sum();
        // what the case is here for: the value would have let the series through
        assert!(
            (series.min_deflection - exact).abs() > 1e-3 * mean && value.abs() < 1e-3 * mean,
            "{path} at {rpm}: series {:e}, orbit {exact:e}, value {:e}",
            series.min_deflection,
            value
        );
        assert!(
            upper_half_envelope_at(dte, at) > 1e-3 * mean,
            "{path} at {rpm}"
        );
        // the orbit used (4 stages, step scale 2) is within 3e-5 of the mean of the
        // reference's (docs/contact.md); 1e-4 leaves room for the reference's own error
        assert!(
            (r.contact.min_deflection - exact).abs() < 1e-4 * mean,
            "{path} at {rpm}: reported {:e} against the orbit's {exact:e}",
            r.contact.min_deflection
        );
    }
}
