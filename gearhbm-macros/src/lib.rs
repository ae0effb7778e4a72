//! # gearhbm-macros
//!
//! `hbm_system!`: compile-time symbolic harmonic balance for linear periodic ODEs
//! in one unknown `x(τ)` of period 1,
//!
//! ```text
//! Σ_p X_p(τ) x^(p)(τ) = F(τ),
//! ```
//!
//! whose coefficients `X_p` and forcing `F` are polynomials in truncated Fourier
//! series ("inputs") and scalar constants. With the truncated solution
//! `x = A_0 + Σ_{n=1..N} (A_n cos 2πnτ + B_n sin 2πnτ)`, the macro multiplies the series
//! out with the product rules `cos a cos b = ½[cos(a−b) + cos(a+b)]`,
//! `sin a sin b = ½[cos(a−b) − cos(a+b)]`, `sin a cos b = ½[sin(a+b) + sin(a−b)]`,
//! balances the mean and the `cos`/`sin` coefficients of harmonics `0..N` and emits the
//! resulting harmonic matrix `K_h` and right-hand side as unrolled formulas.
//!
//! Use it through `gearhbm_core::hbm_system!`, which passes the path of the runtime
//! crate (`$crate`) so that the generated code is fully qualified and compiles in
//! `no_std` crates, inside `gearhbm-core` and under a renamed dependency.
//!
//! The pipeline mirrors `serde_derive`: `parse` (DSL → declarations and syntax trees),
//! `check` (every semantic error, spanned and combined), `model` (symbolic expansion
//! into terms and exact Fourier algebra), `cse` (hoisting of products, coefficient
//! series and the balance itself), `codegen` (Rust code and the formula text).

mod check;
mod codegen;
mod cse;
mod model;
mod parse;
#[cfg(test)]
mod tests;

use proc_macro::TokenStream;

/// Implementation of `gearhbm_core::hbm_system!`; call that macro instead (it passes the
/// runtime crate's path as a leading `[path]` group).
///
/// ```text
/// gearhbm_core::hbm_system! {
///     /// A damped Mathieu equation.
///     pub struct Mathieu;
///     N = 4;
///     unknown x;
///     input q[N], f[N];
///     constant zeta, w, eps;
///     equation d2(x) + 2.0 * zeta * w * d(x) + w * w * (1.0 + eps * q) * x = f;
/// }
/// ```
#[proc_macro]
pub fn hbm_system_impl(input: TokenStream) -> TokenStream {
    expand(input.into()).into()
}

/// The whole pipeline on `proc_macro2` tokens (unit-testable outside a macro context).
pub(crate) fn expand(input: proc_macro2::TokenStream) -> proc_macro2::TokenStream {
    match expand_result(input) {
        Ok(tokens) => tokens,
        Err(err) => err.into_compile_error(),
    }
}

fn expand_result(input: proc_macro2::TokenStream) -> syn::Result<proc_macro2::TokenStream> {
    let spec: parse::Spec = syn::parse2(input)?;
    let checked = check::check(&spec)?;
    let terms = model::Model::build(&spec, &checked)?;
    let system = cse::System::build(&spec, &terms);
    Ok(codegen::generate(&spec, &system))
}
