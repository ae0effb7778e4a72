//! Run-up and run-down of the backlash model (`Case::run_up_down`): each speed started
//! from the previous speed's response, a transient where that response ends. Checked
//! against the branch of `Case::continue_branch`, computed independently by
//! pseudo-arclength continuation: the runs must coincide outside the hysteresis range,
//! differ inside it, and jump within one grid step of the branch's folds.

use gearhbm_case::{Case, OrderValue, Response, SolverOverrides};
use gearhbm_core::hbm::Method;

fn case(method: Method, order: i64) -> Case {
    Case::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/cases/nasa-like.toml"
    ))
    .unwrap()
    .with_all([
        ("contact.model", toml::Value::String("backlash".into())),
        ("contact.backlash", toml::Value::Float(1.0e-4)),
    ])
    .unwrap()
    .with_solver(&SolverOverrides {
        method: Some(method),
        order: Some(OrderValue::Number(order)),
        ..Default::default()
    })
    .unwrap()
}

fn grid(from: f64, to: f64, step: f64) -> Vec<f64> {
    let n = ((to - from) / step).round() as usize;
    (0..=n).map(|k| from + step * k as f64).collect()
}

/// `max_{n=1..4} |δ_n^a − δ_n^b| / |δ_1^b|`.
fn difference(a: &Response, b: &Response) -> f64 {
    let (x, y) = (&a.solution.dte, &b.solution.dte);
    (1..=4)
        .map(|n| {
            let (p, q) = (x.coef(n), y.coef(n));
            (p.0 - q.0).hypot(p.1 - q.1)
        })
        .fold(0.0, f64::max)
        / y.amplitude(1)
}

/// The index `k` of the largest change of `|δ₁|` between consecutive responses.
fn jump(run: &[Response]) -> usize {
    let a: Vec<f64> = run.iter().map(|r| r.solution.dte.amplitude(1)).collect();
    (0..a.len() - 1)
        .max_by(|&i, &j| (a[i + 1] - a[i]).abs().total_cmp(&(a[j + 1] - a[j]).abs()))
        .unwrap()
}

fn check(c: &Case, speeds: &[f64], same: f64) {
    let step = speeds[1] - speeds[0];
    let branch = c
        .continue_branch(12_000.0, 19_000.0, &mut |_| true)
        .unwrap();
    assert_eq!(branch.folds.len(), 2, "{:?}", branch.folds);
    let (hi, lo) = (branch.folds[0], branch.folds[1]);
    let (up, mut down) = c.run_up_down(speeds).unwrap();
    assert_eq!(down[0].solution.speed_rpm, *speeds.last().unwrap());
    down.reverse();
    for (u, d) in up.iter().zip(&down) {
        let rpm = u.solution.speed_rpm;
        assert_eq!(rpm, d.solution.speed_rpm);
        for r in [u, d] {
            assert!(r.solution.stability.as_ref().unwrap().stable, "{rpm} rpm");
        }
        let e = difference(u, d);
        if rpm < lo - step || rpm > hi + step {
            // one stable response: both runs solve the same equations at that speed
            assert!(e <= same, "{rpm} rpm: up and down differ by {e:e}");
        } else if rpm > lo + step && rpm < hi - step {
            // two stable responses: the run-up is on the branch that keeps contact, the
            // run-down on the resonant one (|δ₁| about 8 against 35 µm at 12,000 rpm)
            assert!(e > 0.5, "{rpm} rpm: up and down differ by only {e:e}");
            assert!(
                !u.contact.contact_loss && d.contact.contact_loss,
                "{rpm} rpm"
            );
        }
    }
    // the jumps: up between the grid speeds around the upper fold, down around the lower
    let k = jump(&up);
    assert!(
        speeds[k] <= hi && hi < speeds[k + 1],
        "up jump after {} rpm, fold {hi}",
        speeds[k]
    );
    let k = jump(&down);
    assert!(
        speeds[k] < lo && lo <= speeds[k + 1],
        "down jump before {} rpm, fold {lo}",
        speeds[k + 1]
    );
    println!("folds {hi:.2} {lo:.2} rpm; runs agree outside, jump within {step} rpm");
}

/// Harmonic balance at order 16 on a 100 rpm grid over 9,000–14,500 rpm.
#[test]
fn harmonic_balance_run_up_down_jumps_at_the_folds() {
    // outside the hysteresis range both runs converge Newton (1e-11 relative step) on the
    // same solution, so they agree far below 1e-8 of |δ₁|
    check(
        &case(Method::Galerkin, 16),
        &grid(9000.0, 14_500.0, 100.0),
        1e-8,
    );
}

/// The same run by the event-located shooting (`method = "time"`): state carried from
/// speed to speed, transients at the jumps; folds from the shooting continuation.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "two shooting runs and a branch: release only"
)]
fn shooting_run_up_down_jumps_at_the_folds() {
    // shooting closes orbits to 1e-12 of the state; the harmonics agree to about that
    check(&case(Method::Time, 8), &grid(9000.0, 14_500.0, 100.0), 1e-8);
}

/// Refused: a run-up needs ascending speeds.
#[test]
fn run_up_down_needs_ascending_speeds() {
    let e = case(Method::Galerkin, 8)
        .run_up_down(&[2000.0, 1000.0])
        .unwrap_err();
    assert_eq!(e.key(), Some("speeds"), "{e}");
}
