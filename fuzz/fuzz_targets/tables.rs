//! The CSV table readers: the bytes are the table file of `[mesh.stiffness] file = …`,
//! read as a profile (`rho,k`) or a mesh table (`tau,k0,…`) by the first byte. Whatever
//! the file holds, the case is refused naming a key or it solves to finite numbers.
#![no_main]

use std::path::PathBuf;

use gearhbm_case::{Case, OrderValue, SolverOverrides};
use libfuzzer_sys::fuzz_target;

const BASE: &str = include_str!("../../examples/cases/nasa-like.toml");
const PROFILE: &str = "kind = \"profile\"\nrho = [0.0, 0.1, 0.3, 0.64, 1.0, 1.34, 1.54, 1.64]\nk = [1.5e7, 4.0e7, 8.0e7, 9.5e7, 9.5e7, 8.0e7, 4.0e7, 1.5e7]";

fuzz_target!(|data: &[u8]| {
    let Some((&kind, csv)) = data.split_first() else {
        return;
    };
    let dir = std::env::temp_dir().join(format!("gearhbm-fuzz-tables-{}", std::process::id()));
    if std::fs::create_dir_all(&dir).is_err() {
        return;
    }
    let file: PathBuf = dir.join("t.csv");
    if std::fs::write(&file, csv).is_err() {
        return;
    }
    let kind = if kind % 2 == 0 { "profile" } else { "table" };
    let text = BASE.replace(PROFILE, &format!("kind = \"{kind}\"\nfile = \"t.csv\""));
    let Ok(case) = Case::parse(&text, "case", &dir) else {
        return;
    };
    let o = SolverOverrides {
        order: Some(OrderValue::Number(4)),
        ..Default::default()
    };
    if let Ok(r) = case.with_solver(&o).and_then(|c| c.solve(2000.0)) {
        assert!(r.check_finite().is_ok(), "non-finite response accepted");
    }
});
