//! The `hbm_system!` front end (parse, check, expand) on arbitrary text through
//! `syn::parse_str` (gearhbm-macros-internals): an invalid body gives an error message,
//! a valid one generated code, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(body) = std::str::from_utf8(data) else {
        return;
    };
    if gearhbm_macros_internals::parse_and_check(body).is_ok() {
        let _ = gearhbm_macros_internals::expand(body);
    }
});
