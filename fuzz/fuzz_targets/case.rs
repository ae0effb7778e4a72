//! Case parser → model → solve at N = 4. The input is either a case file as it is (when
//! it starts with `[`, e.g. the seed corpus of example cases) or, after a first byte
//! choosing an example case, mutations of it decoded by the generator the property tests
//! share (`gearhbm-case/tests/mutate`). Accepted cases must solve to finite numbers or
//! fail with an error; nothing may panic.
#![no_main]

use std::path::Path;

use gearhbm_case::{Case, OrderValue, SolverOverrides};
use libfuzzer_sys::fuzz_target;

#[path = "../../gearhbm-case/tests/mutate/mod.rs"]
mod mutate;

const BASES: [&str; 5] = [
    include_str!("../../examples/cases/nasa-like.toml"),
    include_str!("../../examples/cases/unequal.toml"),
    include_str!("../../examples/cases/high-contact.toml"),
    include_str!("../../examples/cases/geometry.toml"),
    include_str!("../../examples/cases/geometry-relief.toml"),
];

fuzz_target!(|data: &[u8]| {
    let text = if data.first() == Some(&b'[') || data.first() == Some(&b'#') {
        String::from_utf8_lossy(data).into_owned()
    } else if let Some((&which, ops)) = data.split_first() {
        mutate::apply(BASES[which as usize % BASES.len()], &mutate::Op::list(ops))
    } else {
        return;
    };
    let Ok(case) = Case::parse(&text, "case", Path::new(".")) else {
        return;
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
        assert!(r.check_finite().is_ok(), "non-finite response accepted");
    }
});
