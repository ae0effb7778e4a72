//! Re-exports used by code that `hbm_system!` generates; not a public API.
//!
//! Generated code reaches everything through `$crate::private::…`, so it compiles in
//! `no_std` crates, inside `gearhbm-core` and under a renamed dependency.

pub use crate::lu::{SingularMatrix, lu_solve_padded, padded_width, place_block};
pub use gearhbm_macros::hbm_system_impl;
pub use libm;

/// Compile-time symbolic harmonic balance for a linear periodic ODE in one unknown.
///
/// The macro expands the products of truncated Fourier series with the product rules,
/// balances the mean and the `cos`/`sin` coefficients of harmonics `0..N` and emits a
/// type whose `assemble` fills the `(2N+1)×(2N+1)` harmonic matrix `K_h` and the
/// right-hand side with unrolled formulas, a `solve` with a fixed-size LU (no
/// allocation, singular matrix reported as [`SingularMatrix`]) and the formulas as text
/// (`FORMULAS`). Coefficient ordering everywhere: `[A_0, A_1, B_1, …, A_H, B_H]` of
/// `A_0 + Σ (A_n cos 2πnτ + B_n sin 2πnτ)`; `d(x)` is `dx/dτ` (period 1).
///
/// ```
/// gearhbm_core::hbm_system! {
///     /// A damped Mathieu equation `x″ + 2ζω x′ + ω²(1 + ε q(τ)) x = f(τ)`.
///     pub struct Mathieu;
///     N = 3;
///     unknown x;
///     input q[N], f[N];          // truncated series: [f64; 2N+1] each
///     constant zeta, w, eps;
///     equation d2(x) + 2.0 * zeta * w * d(x) + w * w * (1.0 + eps * q) * x = f;
/// }
/// let mut sys = Mathieu::ZERO;
/// sys.zeta = 0.05;
/// sys.w = 10.0;
/// sys.eps = 0.1;
/// sys.q[1] = 1.0; // q = cos 2πτ
/// sys.f[0] = 1.0; // f = 1
/// let delta = sys.solve().unwrap();
/// assert!((delta[0] - 0.01).abs() < 1e-3);
/// ```
///
/// Statements: `pub struct Name;`, `N = 4;` (1 ≤ N ≤ 16), `unknown x;`,
/// `input a[N], b[2*N], c[3];` (harmonics of each input), `constant m, k;`,
/// `let K = a * (1.0 + k * b);` (a named periodic coefficient, hoisted and kept whole),
/// `equation … = …;` (linear in `x`, `d(x)`, `d2(x)`; division only by constants) and
/// optionally `text expanded;` (formula text in input coefficients).
#[macro_export]
macro_rules! hbm_system {
    ($($body:tt)*) => {
        $crate::private::hbm_system_impl! { [$crate] $($body)* }
    };
}
