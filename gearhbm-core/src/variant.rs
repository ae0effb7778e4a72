//! The coefficient variant of harmonic balance, shared by the run-time and the
//! compile-time (`no_std`) solvers.

/// How the Fourier coefficients of `K(τ)` and `C(τ)` are obtained (docs/model.md §5).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variant {
    /// (E) exact coefficients of `K`, `C` up to `2N`: the Galerkin projection is exact for
    /// the truncated `δ`; converges about as `N⁻³`.
    Exact,
    /// (T) every factor `k_i, c_i, s_i, f0 s_i` truncated to `N` harmonics, then
    /// multiplied: the paper's direct method, with an error floor of order `μ/N`.
    Truncated,
}

impl Variant {
    /// The case-file spelling.
    pub fn name(self) -> &'static str {
        match self {
            Variant::Exact => "exact",
            Variant::Truncated => "truncated",
        }
    }
}
