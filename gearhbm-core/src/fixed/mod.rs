//! Fixed-order harmonic balance solvers generated at compile time by
//! [`hbm_system!`](crate::hbm_system) (`method = "fixed"`).
//!
//! The gear equation in `τ = t/t_c` (docs/model.md §3, §5), `′ = d/dτ`:
//!
//! ```text
//! (m_e/t_c²) δ″ + (1/t_c) C(τ) δ′ + K(τ) δ = F_e + rhs(τ)
//! ```
//!
//! is instantiated for every order in [`BUILT_IN_ORDERS`] in two coefficient variants
//! (docs/model.md §5), for up to [`MAX_PAIRS`] tooth pairs (`S ≤ 2`; absent pairs are passed
//! as zero series, so one type per order and variant serves every `S`):
//!
//! - **T** (truncated factors, the paper's direct method):
//!   `K = Σ_i k_i (1 + a_i s_i + b f0s_i)`, `C` alike with `c_i`, every factor truncated
//!   to `N` harmonics and the products kept whole (up to `2N`); the right-hand side is
//!   `K ε + C ε′/t_c` with `ε`, `ε′` truncated to `N`.
//! - **E** (exact grouping): `K = Σ_i [k_i + a_i (s_i k_i) + b (f0 s_i k_i)]`, `C` alike,
//!   each bracketed product an input with its exact coefficients up to `2N`; the
//!   right-hand side is `qk + qc/t_c` with the exact series `qk = K ε`, `qc = C ε′`
//!   (harmonics `0..N`).
//!
//! The mesh period `t_c` is the generator's `parameter`: [`prepare_gear`] computes once
//! everything that does not depend on it (the products, the sums, the parts of `K_h` per
//! power of `t_c`), and [`PreparedGear::solve`] only scales, adds and factorises.
//!
//! [`solve_gear`] dispatches on the order and the variant; [`paper`] holds the literal
//! `S = 1` form of the paper's Eq. 4a (`N = 1` gives Eq. 10a–10c).

mod gear;
pub mod paper;

use crate::lu::padded_width;
pub use crate::lu::{SingularMatrix, lu_solve_padded};
pub use gear::*;

/// Orders for which `method = "fixed"` is compiled in.
pub const BUILT_IN_ORDERS: &[usize] = &[1, 2, 3, 4, 5, 6, 7, 8];
/// Largest built-in order.
pub const MAX_ORDER: usize = 8;
/// Tooth pairs supported (`i = 0..S`, `S ≤ 2`).
pub const MAX_PAIRS: usize = 3;
/// Length of every series in [`GearInputs`]: harmonics `0..=2·MAX_ORDER`.
pub const SERIES_LEN: usize = 4 * MAX_ORDER + 1;
/// Largest `K_h` dimension, `2·MAX_ORDER + 1`.
pub const MAX_DIM: usize = 2 * MAX_ORDER + 1;

pub use crate::variant::Variant;

/// Plain-data inputs of the fixed gear solvers.
///
/// Every series holds Fourier coefficients `[A_0, A_1, B_1, …]` of
/// `A_0 + Σ (A_n cos 2πnτ + B_n sin 2πnτ)` up to harmonic `2·MAX_ORDER`; a solver of
/// order `N` reads the first `2N+1` (variant T factors, `eps`, `deps`, `q`) or `4N+1`
/// (variant E products) entries. Pair `i` is row `i`; unused pairs stay zero.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GearInputs {
    /// `k_i(τ)` (T and E).
    pub k: [[f64; SERIES_LEN]; MAX_PAIRS],
    /// `c_i(τ)` (T and E).
    pub c: [[f64; SERIES_LEN]; MAX_PAIRS],
    /// `s_i(τ)` (T only).
    pub s: [[f64; SERIES_LEN]; MAX_PAIRS],
    /// `f0(τ) s_i(τ)` (T only).
    pub fs: [[f64; SERIES_LEN]; MAX_PAIRS],
    /// `s_i k_i` (E only).
    pub sk: [[f64; SERIES_LEN]; MAX_PAIRS],
    /// `f0 s_i k_i` (E only).
    pub fsk: [[f64; SERIES_LEN]; MAX_PAIRS],
    /// `s_i c_i` (E only).
    pub sc: [[f64; SERIES_LEN]; MAX_PAIRS],
    /// `f0 s_i c_i` (E only).
    pub fsc: [[f64; SERIES_LEN]; MAX_PAIRS],
    /// `ε(τ)`, static transmission error (T only; zero in the paper's case).
    pub eps: [f64; SERIES_LEN],
    /// `ε′(τ) = dε/dτ` (T only).
    pub deps: [f64; SERIES_LEN],
    /// exact `K ε` (E only; zero when `ε = 0`).
    pub qk: [f64; SERIES_LEN],
    /// exact `C ε′` (E only; zero when `ε = 0`); the forcing is `qk + qc/t_c`.
    pub qc: [f64; SERIES_LEN],
    /// `a_i` of the friction factor `g_i = 1 + s_i (a_i + b f0)`.
    pub a: [f64; MAX_PAIRS],
    /// `b` of the friction factor.
    pub b: f64,
    /// effective mass `m_e` (kg).
    pub m_e: f64,
    /// mesh period `t_c` (s).
    pub t_c: f64,
    /// effective force `F_e` (N/kg·…; docs/model.md §3).
    pub f_e: f64,
}

impl GearInputs {
    /// All series and constants zero.
    pub const ZERO: Self = Self {
        k: [[0.0; SERIES_LEN]; MAX_PAIRS],
        c: [[0.0; SERIES_LEN]; MAX_PAIRS],
        s: [[0.0; SERIES_LEN]; MAX_PAIRS],
        fs: [[0.0; SERIES_LEN]; MAX_PAIRS],
        sk: [[0.0; SERIES_LEN]; MAX_PAIRS],
        fsk: [[0.0; SERIES_LEN]; MAX_PAIRS],
        sc: [[0.0; SERIES_LEN]; MAX_PAIRS],
        fsc: [[0.0; SERIES_LEN]; MAX_PAIRS],
        eps: [0.0; SERIES_LEN],
        deps: [0.0; SERIES_LEN],
        qk: [0.0; SERIES_LEN],
        qc: [0.0; SERIES_LEN],
        a: [0.0; MAX_PAIRS],
        b: 0.0,
        m_e: 0.0,
        t_c: 0.0,
        f_e: 0.0,
    };
}

impl Default for GearInputs {
    fn default() -> Self {
        Self::ZERO
    }
}

/// `K_h`, its right-hand side and the solution `Δ = [A_0, A_1, B_1, …, A_N, B_N]`,
/// in the top-left `dim × dim` corner of fixed-size arrays.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FixedSolution {
    /// Harmonic order `N`.
    pub order: usize,
    /// `2N + 1`.
    pub dim: usize,
    /// `K_h` (rows and columns beyond `dim` are zero).
    pub matrix: [[f64; MAX_DIM]; MAX_DIM],
    /// right-hand side.
    pub rhs: [f64; MAX_DIM],
    /// `Δ`.
    pub delta: [f64; MAX_DIM],
}

impl FixedSolution {
    /// Row `r` of `K_h` (length `dim`).
    pub fn row(&self, r: usize) -> &[f64] {
        &self.matrix[r][..self.dim]
    }
    /// `Δ` (length `dim`).
    pub fn delta(&self) -> &[f64] {
        &self.delta[..self.dim]
    }
    /// right-hand side (length `dim`).
    pub fn rhs(&self) -> &[f64] {
        &self.rhs[..self.dim]
    }
}

/// Errors of the fixed-order solvers.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum FixedError {
    /// The order is not compiled in.
    #[error(
        "method \"fixed\" is not built for order N = {order}; built-in orders: {}",
        OrderList
    )]
    UnsupportedOrder {
        /// the requested order
        order: usize,
    },
    /// `K_h` is singular.
    #[error(transparent)]
    Singular(#[from] SingularMatrix),
}

/// Displays [`BUILT_IN_ORDERS`] as `1, 2, …`.
struct OrderList;

impl core::fmt::Display for OrderList {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        for (i, n) in BUILT_IN_ORDERS.iter().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            write!(f, "{n}")?;
        }
        Ok(())
    }
}

/// One built-in order and variant with its speed-independent work done
/// ([`prepare_gear`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PreparedGear {
    order: usize,
    variant: Variant,
    parts: Parts,
}

macro_rules! parts {
    ($($n:tt => $t:ident, $e:ident, $tp:ident, $ep:ident;)*) => {
        /// The prepared parts of one generated type.
        #[derive(Clone, Copy, Debug, PartialEq)]
        #[allow(clippy::large_enum_variant, clippy::enum_variant_names)]
        enum Parts {
            $($tp($tp), $ep($ep),)*
        }

        /// Prepares order `order` in `variant` from `inputs` (its `t_c` is not used).
        pub fn prepare_gear(
            order: usize,
            variant: Variant,
            inputs: &GearInputs,
        ) -> Result<PreparedGear, FixedError> {
            let parts = match (order, variant) {
                $(
                    ($n, Variant::Truncated) => Parts::$tp($t::from_inputs(inputs).prepare()),
                    ($n, Variant::Exact) => Parts::$ep($e::from_inputs(inputs).prepare()),
                )*
                _ => return Err(FixedError::UnsupportedOrder { order }),
            };
            Ok(PreparedGear { order, variant, parts })
        }

        impl PreparedGear {
            /// Order `N`.
            pub fn order(&self) -> usize {
                self.order
            }

            /// Coefficient variant.
            pub fn variant(&self) -> Variant {
                self.variant
            }

            /// `Δ` at mesh period `t_c` into `delta[..2N+1]` (allocates nothing); returns
            /// `2N + 1`.
            pub fn solve_into(&self, t_c: f64, delta: &mut [f64; MAX_DIM]) -> Result<usize, FixedError> {
                match &self.parts {
                    $(
                        Parts::$tp(p) => {
                            delta[..$t::DIM].copy_from_slice(&p.solve(t_c)?);
                            Ok($t::DIM)
                        }
                        Parts::$ep(p) => {
                            delta[..$e::DIM].copy_from_slice(&p.solve(t_c)?);
                            Ok($e::DIM)
                        }
                    )*
                }
            }

            /// `K_h`, the right-hand side and `Δ` at mesh period `t_c`.
            pub fn solve(&self, t_c: f64) -> Result<FixedSolution, FixedError> {
                match &self.parts {
                    $(
                        Parts::$tp(p) => {
                            let mut m = [[0.0; $t::DIM]; $t::DIM];
                            let mut r = [0.0; $t::DIM];
                            p.assemble(t_c, &mut m, &mut r);
                            finish::<{ $t::DIM }, { padded_width($t::DIM) }>($n, &m, &r)
                        }
                        Parts::$ep(p) => {
                            let mut m = [[0.0; $e::DIM]; $e::DIM];
                            let mut r = [0.0; $e::DIM];
                            p.assemble(t_c, &mut m, &mut r);
                            finish::<{ $e::DIM }, { padded_width($e::DIM) }>($n, &m, &r)
                        }
                    )*
                }
            }
        }
    };
}

parts! {
    1 => GearT1, GearE1, GearT1Prepared, GearE1Prepared;
    2 => GearT2, GearE2, GearT2Prepared, GearE2Prepared;
    3 => GearT3, GearE3, GearT3Prepared, GearE3Prepared;
    4 => GearT4, GearE4, GearT4Prepared, GearE4Prepared;
    5 => GearT5, GearE5, GearT5Prepared, GearE5Prepared;
    6 => GearT6, GearE6, GearT6Prepared, GearE6Prepared;
    7 => GearT7, GearE7, GearT7Prepared, GearE7Prepared;
    8 => GearT8, GearE8, GearT8Prepared, GearE8Prepared;
}

/// Copy an assembled `D×D` system into a [`FixedSolution`] and solve it (`W` the padded
/// width of [`lu_solve_padded`]).
fn finish<const D: usize, const W: usize>(
    order: usize,
    matrix: &[[f64; D]; D],
    rhs: &[f64; D],
) -> Result<FixedSolution, FixedError> {
    let mut out = FixedSolution {
        order,
        dim: D,
        matrix: [[0.0; MAX_DIM]; MAX_DIM],
        rhs: [0.0; MAX_DIM],
        delta: [0.0; MAX_DIM],
    };
    for (dst, src) in out.matrix.iter_mut().zip(matrix) {
        dst[..D].copy_from_slice(src);
    }
    out.rhs[..D].copy_from_slice(rhs);
    let mut x = *rhs;
    lu_solve_padded::<D, W>(matrix, &mut x)?;
    out.delta[..D].copy_from_slice(&x);
    Ok(out)
}

/// The first `L` coefficients of a stored series (truncation to `(L−1)/2` harmonics).
#[inline]
fn head<const L: usize>(s: &[f64; SERIES_LEN]) -> [f64; L] {
    let mut out = [0.0; L];
    out.copy_from_slice(&s[..L]);
    out
}

/// Assemble and solve the gear system of order `order` in `variant`.
///
/// Returns `K_h`, the right-hand side and `Δ`; an order outside [`BUILT_IN_ORDERS`] is
/// [`FixedError::UnsupportedOrder`] (its message lists the built-in orders), a singular
/// `K_h` is [`FixedError::Singular`]. Allocates nothing.
pub fn solve_gear(
    order: usize,
    variant: Variant,
    inputs: &GearInputs,
) -> Result<FixedSolution, FixedError> {
    macro_rules! dispatch {
        ($($n:tt => $t:ident, $e:ident;)*) => {
            match (order, variant) {
                $(
                    ($n, Variant::Truncated) => {
                        let sys = $t::from_inputs(inputs);
                        let mut m = [[0.0; $t::DIM]; $t::DIM];
                        let mut r = [0.0; $t::DIM];
                        sys.assemble(&mut m, &mut r);
                        finish::<{ $t::DIM }, { padded_width($t::DIM) }>($n, &m, &r)
                    }
                    ($n, Variant::Exact) => {
                        let sys = $e::from_inputs(inputs);
                        let mut m = [[0.0; $e::DIM]; $e::DIM];
                        let mut r = [0.0; $e::DIM];
                        sys.assemble(&mut m, &mut r);
                        finish::<{ $e::DIM }, { padded_width($e::DIM) }>($n, &m, &r)
                    }
                )*
                _ => Err(FixedError::UnsupportedOrder { order }),
            }
        };
    }
    dispatch! {
        1 => GearT1, GearE1;
        2 => GearT2, GearE2;
        3 => GearT3, GearE3;
        4 => GearT4, GearE4;
        5 => GearT5, GearE5;
        6 => GearT6, GearE6;
        7 => GearT7, GearE7;
        8 => GearT8, GearE8;
    }
}
