//! A branch continued from an attractor of the census: the period-2 orbit of nasa-like
//! with 0.1 mm backlash at 19,000 rpm, which Newton from the linear solution does not
//! reach, followed down to its fold by harmonic balance and by shooting.

use gearhbm_case::{AttractorOptions, Case, OrderValue, SolverOverrides};
use gearhbm_core::hbm::Method;

fn backlash() -> Case {
    Case::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/cases/nasa-like-backlash.toml"
    ))
    .unwrap()
}

/// From the period-2 attractor with back-flank impacts at 19,000 rpm both methods follow
/// the period-2 branch (`ν = 2` taken from the orbit) down to its fold, at speeds within
/// 1e-3 relative of each other (the harmonic balance's fold-speed tolerance against the
/// reference, docs/contact.md; measured 1.1e-6); the branch starts at the attractor,
/// stable, and the harmonic balance's first point has the orbit's half-order harmonic to
/// 1e-4 of it (the automatic order's tolerance). The harmonic balance's branch goes on to
/// its branch point, which is not listed among the folds.
#[test]
fn a_period_two_branch_from_its_attractor() {
    let case = backlash();
    let opts = AttractorOptions {
        points: 5,
        ..AttractorOptions::default()
    };
    let census = case.attractors(19_000.0, &opts).unwrap();
    let start = &census
        .attractors
        .iter()
        .find(|a| a.orbit.subharmonic == 2 && a.orbit.back_fraction > 0.0)
        .expect("the period-2 orbit with back-flank impacts attracts some of 25 starts")
        .orbit;
    let hbm = case
        .continue_branch_from(start, 16_000.0, 200, &mut |_| true)
        .unwrap();
    assert_eq!(hbm.subharmonic, 2);
    // past its fold the branch turns back, unstable, and ends where it meets the period
    // doubling of the period-1 orbit (≈ 30,589 rpm); the continuation turns there too,
    // twice, but that is the branch point, not a fold
    let bp = hbm
        .branch_point
        .expect("the branch meets the period-1 orbit");
    assert!(bp > 30_000.0 && bp < 31_000.0, "{bp}");
    assert_eq!(hbm.folds.len(), 1, "{:?}", hbm.folds);
    assert!(hbm.points.iter().filter(|p| p.fold).count() == 1);
    let first = &hbm.points[0];
    assert_eq!(first.speed_rpm, 19_000.0);
    assert!(first.stability.as_ref().unwrap().stable);
    let half = start.dte.amplitude(1);
    let (a, b) = (first.dte.coef(1), start.dte.coef(1));
    assert!((a.0 - b.0).hypot(a.1 - b.1) <= 1e-4 * half);

    let time = case
        .with_solver(&SolverOverrides {
            method: Some(Method::Time),
            order: Some(OrderValue::Number(16)),
            ..Default::default()
        })
        .unwrap();
    let shooting = time
        .continue_branch_from(start, 16_000.0, 70, &mut |_| true)
        .unwrap();
    assert_eq!(shooting.subharmonic, 2);
    let (f_hbm, f_time) = (hbm.folds[0], shooting.folds[0]);
    assert!(
        (f_hbm - f_time).abs() <= 1e-3 * f_time,
        "{f_hbm} against {f_time}"
    );
    // the fold is below the start: the branch turned back there
    assert!(f_time < 17_000.0 && f_time > 16_000.0, "{f_time}");
}
