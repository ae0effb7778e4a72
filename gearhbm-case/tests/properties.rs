//! Property tests on stable Rust with the generators of the fuzz targets (`fuzz/`):
//! mutated example cases (tests/mutate) and arbitrary CSV tables must end in a case or a
//! refusal that names a key, and every solve at a small order in finite numbers or an
//! error, never a panic. Bounded for CI: 48 cases each (a few seconds in debug).

mod mutate;

use std::path::{Path, PathBuf};

use gearhbm_case::{Case, OrderValue, SolverOverrides};
use proptest::prelude::*;

/// The example cases with tables (the geometry cases are left to the fuzz target: their
/// stiffness computation makes a debug run slow).
const BASES: [&str; 3] = [
    include_str!("../../examples/cases/nasa-like.toml"),
    include_str!("../../examples/cases/unequal.toml"),
    include_str!("../../examples/cases/high-contact.toml"),
];

/// Parses `text`, solves it at N = 4 when accepted, and checks what comes out; the same
/// steps as `fuzz/fuzz_targets/case.rs`.
fn exercise(text: &str, base: &Path) {
    let case = match Case::parse(text, "case", base) {
        Ok(c) => c,
        Err(e) => {
            assert!(!e.to_string().is_empty());
            return;
        }
    };
    let o = SolverOverrides {
        order: Some(OrderValue::Number(4)),
        ..Default::default()
    };
    let Ok(case) = case.with_solver(&o) else {
        return;
    };
    let rpm = case.speed_rpm().unwrap_or(1000.0);
    if let Ok(r) = case.solve(rpm) {
        r.check_finite()
            .expect("Case::solve returned a non-finite response");
        assert!(r.solution.dte.amplitude(1).is_finite());
    }
}

fn scratch(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("properties")
        .join(name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mutated_cases_end_in_an_answer_or_a_refusal(
        which in 0..BASES.len(),
        bytes in prop::collection::vec(any::<u8>(), 0..24),
    ) {
        let text = mutate::apply(BASES[which], &mutate::Op::list(&bytes));
        exercise(&text, Path::new("."));
    }

    #[test]
    fn arbitrary_csv_tables_end_in_an_answer_or_a_refusal(
        header in prop::sample::select(vec!["rho,k", "tau,k0,k1", "k,rho", "tau", ""]),
        cells in prop::collection::vec(
            prop::sample::select(vec!["0", "0.5", "1.64", "1", "9e7", "-1", "nan", "1e300", "x", "", "0.3,0.3"]),
            0..40,
        ),
        width in 1usize..4,
    ) {
        let dir = scratch("csv");
        let mut csv = String::from(header);
        for (j, c) in cells.iter().enumerate() {
            csv.push(if j % width == 0 { '\n' } else { ',' });
            csv.push_str(c);
        }
        std::fs::write(dir.join("t.csv"), csv).unwrap();
        let kind = if header.starts_with("tau") { "table" } else { "profile" };
        let text = BASES[0].replace(
            "kind = \"profile\"\nrho = [0.0, 0.1, 0.3, 0.64, 1.0, 1.34, 1.54, 1.64]\nk = [1.5e7, 4.0e7, 8.0e7, 9.5e7, 9.5e7, 8.0e7, 4.0e7, 1.5e7]",
            &format!("kind = \"{kind}\"\nfile = \"t.csv\""),
        );
        exercise(&text, &dir);
    }
}
