//! Times `Case::sweep` over the speeds of a file, the Rust side of the Python
//! benchmark `benches/python_sweep.py` (which times `gearhbm.Case.sweep` on the same
//! speeds in the same run).
//!
//! ```text
//! cargo run --release --example sweep_timing -- CASE SPEEDS_FILE REPEATS [METHOD ORDER]
//! ```
//!
//! `SPEEDS_FILE` has one speed (rpm) per line; `METHOD ORDER` override `[solver]` (as
//! `case.sweep(speeds, method=…, order=…)` does). The sweep has the options Python's
//! `case.sweep(speeds)` uses: with bearings the loads and bearing motion to the
//! harmonics its arrays keep (`harmonics=8`: `Outputs::Truncated`), the DTE alone
//! without, no stability, the global thread pool. Prints one JSON object: the seconds of each
//! repeat after one untimed warm-up, and a checksum of the results (`Σ |δ_1|` in m and
//! `Σ N`) so that the caller can check both sides computed the same.

use std::time::Instant;

use gearhbm_case::{Case, OrderValue, Outputs, SolverOverrides, SweepOptions, method_named};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (case, speeds, repeats, solver) = match args.as_slice() {
        [c, s, r] => (c, s, r, SolverOverrides::default()),
        [c, s, r, method, order] => (
            c,
            s,
            r,
            SolverOverrides {
                method: Some(method_named(method)?),
                order: Some(OrderValue::Number(order.parse()?)),
                ..SolverOverrides::default()
            },
        ),
        _ => return Err("usage: sweep_timing CASE SPEEDS_FILE REPEATS [METHOD ORDER]".into()),
    };
    let case = Case::load(case)?.with_solver(&solver)?;
    let speeds: Vec<f64> = std::fs::read_to_string(speeds)?
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.trim().parse::<f64>())
        .collect::<Result<_, _>>()?;
    let repeats: usize = repeats.parse()?;
    let options = SweepOptions {
        outputs: if case.bearings().is_some() {
            // Python's default harmonics=8
            Outputs::Truncated { harmonics: 8 }
        } else {
            Outputs::Dte
        },
        ..SweepOptions::default()
    };
    let mut seconds = Vec::with_capacity(repeats);
    let mut checksum = (0.0, 0);
    for i in 0..=repeats {
        let t = Instant::now();
        let r = case.sweep(&speeds, &options)?;
        let dt = t.elapsed().as_secs_f64();
        if i > 0 {
            seconds.push(dt);
        }
        checksum = (
            r.iter().map(|x| x.solution.dte.amplitude(1)).sum::<f64>(),
            r.iter().map(|x| x.solution.order).sum::<usize>(),
        );
    }
    let list = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:?}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    println!(
        "{{\"speeds\": {}, \"seconds\": [{}], \"sum_dte_amp_1\": {:?}, \"sum_order\": {}}}",
        speeds.len(),
        list(&seconds),
        checksum.0,
        checksum.1
    );
    Ok(())
}
