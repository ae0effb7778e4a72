//! The `hbm_system!` pipeline of `gearhbm-macros` as a normal library.
//!
//! A proc-macro crate can export nothing but its macros, so its stages cannot be called
//! from a fuzz target or a test crate. Like `serde_derive_internals` does for
//! `serde_derive`, this crate compiles the very same source files (by `#[path]`, no copy)
//! as ordinary modules and exposes the front end on strings, through `syn::parse_str`:
//! [`parse_and_check`] (the DSL parser and every semantic check) and [`expand`] (the
//! whole pipeline to the generated Rust code). `gearhbm-macros` is unchanged by it.

#![allow(dead_code)] // the stages' helpers that only the macro's own tests use

#[path = "../../src/check.rs"]
mod check;
#[path = "../../src/codegen.rs"]
mod codegen;
#[path = "../../src/cse.rs"]
mod cse;
#[path = "../../src/model.rs"]
mod model;
#[path = "../../src/parse.rs"]
mod parse;

/// The tokens the proc macro receives for the user's `body`: the runtime crate's path in
/// brackets (what `gearhbm_core::hbm_system!` passes as `$crate`), then the body.
fn invocation(body: &str) -> String {
    format!("[gearhbm_core] {body}")
}

/// Parses the body of an `hbm_system! { … }` invocation and runs every semantic check;
/// the error is the macro's compile error message.
pub fn parse_and_check(body: &str) -> Result<(), String> {
    let spec: parse::Spec = syn::parse_str(&invocation(body)).map_err(|e| e.to_string())?;
    check::check(&spec).map_err(|e| e.to_string())?;
    Ok(())
}

/// The whole pipeline on the body of an invocation: the generated code as text, or the
/// macro's error message.
pub fn expand(body: &str) -> Result<String, String> {
    let spec: parse::Spec = syn::parse_str(&invocation(body)).map_err(|e| e.to_string())?;
    let checked = check::check(&spec).map_err(|e| e.to_string())?;
    let terms = model::Model::build(&spec, &checked).map_err(|e| e.to_string())?;
    let system = cse::System::build(&spec, &terms);
    Ok(codegen::generate(&spec, &system).to_string())
}
