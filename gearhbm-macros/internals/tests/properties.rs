//! The `hbm_system!` front end on arbitrary statements (the vocabulary of the DSL in any
//! order, the generator of the fuzz target's seed corpus mutated): an error message or
//! generated code, never a panic. 64 cases, well under a second.

use proptest::prelude::*;

const TOKENS: [&str; 30] = [
    "pub struct S;",
    "N = 2;",
    "N = 0;",
    "N = 99999999999999999999;",
    "N = 1;",
    "unknown x;",
    "unknown y;",
    "input k[N];",
    "input p[2*N];",
    "input e[3];",
    "input q[0];",
    "constant m, c;",
    "let K = k * (1.0 + c * p);",
    "let K = K;",
    "equation d2(x) + K * x = e;",
    "equation m * d2(x) + c * d(x) + k * x = 1.0;",
    "equation d(d(x)) + x * x = 0.0;",
    "equation d3(x) + x = k;",
    "equation x = x;",
    "text expanded;",
    "/// doc",
    "#[derive(Debug)]",
    "= ;",
    "(",
    ")",
    "d2(",
    "1e308 *",
    "equation d2(x) + (k / 0.0) * x = e;",
    "let e = d(k);",
    "input k[N], k[N];",
];

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_statements_give_code_or_an_error(
        picks in prop::collection::vec(0..TOKENS.len(), 0..10),
    ) {
        let body: Vec<&str> = picks.iter().map(|&i| TOKENS[i]).collect();
        let body = body.join("\n");
        match gearhbm_macros_internals::parse_and_check(&body) {
            Ok(()) => {
                let code = gearhbm_macros_internals::expand(&body);
                prop_assert!(code.is_ok() || !code.unwrap_err().is_empty());
            }
            Err(e) => prop_assert!(!e.is_empty()),
        }
    }
}

#[test]
fn a_valid_system_expands() {
    let body = "pub struct S;\nN = 2;\nunknown x;\ninput k[2*N], f[N];\nconstant m;\nequation m * d2(x) + k * x = f;";
    parse_and_check(body);
    let code = gearhbm_macros_internals::expand(body).expect("expands");
    assert!(code.contains("struct S"), "{code}");
}

fn parse_and_check(body: &str) {
    gearhbm_macros_internals::parse_and_check(body).expect("valid");
}
