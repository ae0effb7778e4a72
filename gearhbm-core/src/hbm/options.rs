//! What a user chooses about the solution method (docs/case-file.md `[solver]`).

use alloc::format;

use crate::error::{Error, Result};

pub use crate::variant::Variant;

/// The solution method.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Compile-time generated formulas (`hbm_system!`) for the built-in orders.
    Fixed,
    /// Galerkin harmonic balance assembled at run time, any order.
    Galerkin,
    /// Matrix-DFT (collocation) harmonic balance, Eq. 16.
    Collocation,
    /// Time-domain shooting reference, docs/model.md §7.
    Time,
}

impl Method {
    /// The case-file spelling.
    pub fn name(self) -> &'static str {
        match self {
            Method::Fixed => "fixed",
            Method::Galerkin => "galerkin",
            Method::Collocation => "collocation",
            Method::Time => "time",
        }
    }
}

/// The harmonic order `N`, given or chosen automatically.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Order {
    /// A given `N ≥ 1`.
    Given(usize),
    /// Orders doubling from a start set by the natural frequency (at least `8ν`) up to
    /// `max_order`, until the error estimate of mesh orders 0..4, relative to `|δ_1|`,
    /// is below `tolerance` (Galerkin, exact; the rule of [`crate::hbm::auto`]).
    Auto {
        /// Relative tolerance on the error estimate.
        tolerance: f64,
        /// Largest order tried, at least 16.
        max_order: usize,
    },
}

/// Default tolerance of the automatic order.
pub const DEFAULT_TOLERANCE: f64 = 1e-4;
/// Default largest automatic order. 512, not 256: stiff pairs at a few hundred rpm, whose
/// natural frequency lies 56–170 mesh harmonics up, stopped at 256 with estimates of
/// 1.1e-4 to 4.2e-4 and converge at 512; the example cases need 512 only below about
/// 110 rpm (docs/performance.md "The largest order").
pub const DEFAULT_MAX_ORDER: usize = 512;

/// Every choice that defines a solver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolverOptions {
    /// Method.
    pub method: Method,
    /// Harmonic order.
    pub order: Order,
    /// Coefficient variant (fixed and galerkin).
    pub variant: Variant,
    /// Collocation points `M`; 0 means `8 (2N+1)` rounded up to a multiple of `ν`.
    pub points: usize,
    /// Subharmonic index `ν ≥ 1`: the fundamental is `1/(ν t_c)`.
    pub subharmonic: usize,
}

impl Default for SolverOptions {
    fn default() -> Self {
        SolverOptions {
            method: Method::Galerkin,
            order: Order::Auto {
                tolerance: DEFAULT_TOLERANCE,
                max_order: DEFAULT_MAX_ORDER,
            },
            variant: Variant::Exact,
            points: 0,
            subharmonic: 1,
        }
    }
}

impl SolverOptions {
    /// `method` at the given order `n` in `variant`, `ν = 1`, default collocation points.
    pub fn given(method: Method, n: usize, variant: Variant) -> Self {
        SolverOptions {
            method,
            order: Order::Given(n),
            variant,
            points: 0,
            subharmonic: 1,
        }
    }

    /// Refuses inconsistent choices, naming the `[solver]` key.
    pub fn validate(&self) -> Result<()> {
        if self.subharmonic == 0 {
            return Err(Error::invalid("solver.subharmonic", "must be at least 1"));
        }
        if self.subharmonic > crate::limits::MAX_SUBHARMONIC {
            return Err(Error::invalid(
                "solver.subharmonic",
                format!(
                    "ν = {} is above the limit {} (gear pairs show subharmonic responses of order 2 or 3)",
                    self.subharmonic,
                    crate::limits::MAX_SUBHARMONIC
                ),
            ));
        }
        if self.points > crate::limits::MAX_POINTS {
            return Err(Error::invalid(
                "solver.points",
                format!(
                    "M = {} collocation points: the limit is {} (the default 8 (2N+1) at the largest order is {})",
                    self.points,
                    crate::limits::MAX_POINTS,
                    8 * (2 * crate::limits::MAX_ORDER + 1)
                ),
            ));
        }
        match self.order {
            Order::Given(n) => crate::limits::check_order("solver.order", n)?,
            Order::Auto { max_order, .. } => {
                crate::limits::check_order("solver.max_order", max_order)?
            }
        }
        match self.order {
            Order::Given(0) => {
                return Err(Error::invalid(
                    "solver.order",
                    "N = 0 has no harmonics; give N >= 1 or \"auto\"",
                ));
            }
            Order::Given(n) => {
                if self.method == Method::Collocation {
                    let m = self.collocation_points(n);
                    if m < 2 * n + 1 {
                        return Err(Error::invalid(
                            "solver.points",
                            format!(
                                "M = {m} collocation points are fewer than 2N+1 = {}",
                                2 * n + 1
                            ),
                        ));
                    }
                    if !m.is_multiple_of(self.subharmonic) {
                        return Err(Error::invalid(
                            "solver.points",
                            format!(
                                "M = {m} is not a multiple of the subharmonic index {} (spurious non-mesh harmonics would appear)",
                                self.subharmonic
                            ),
                        ));
                    }
                }
            }
            Order::Auto {
                tolerance,
                max_order,
            } => {
                if self.method != Method::Galerkin {
                    return Err(Error::invalid(
                        "solver.order",
                        format!(
                            "order = \"auto\" works with method = \"galerkin\" only, not \"{}\"; give an explicit order N",
                            self.method.name()
                        ),
                    ));
                }
                if self.variant != Variant::Exact {
                    return Err(Error::invalid(
                        "solver.order",
                        "order = \"auto\" works with coefficients = \"exact\" only; give an explicit order N for \"truncated\"",
                    ));
                }
                if !(tolerance.is_finite() && tolerance > 0.0) {
                    return Err(Error::invalid(
                        "solver.tolerance",
                        format!("must be a positive finite number, got {tolerance}"),
                    ));
                }
                if max_order < 16 {
                    return Err(Error::invalid(
                        "solver.max_order",
                        format!("must be at least 16, got {max_order}"),
                    ));
                }
            }
        }
        if self.points != 0 && self.method != Method::Collocation {
            return Err(Error::invalid(
                "solver.points",
                format!(
                    "applies to method = \"collocation\" only, not \"{}\"",
                    self.method.name()
                ),
            ));
        }
        Ok(())
    }

    /// The collocation point count `M` for order `n`.
    pub fn collocation_points(&self, n: usize) -> usize {
        if self.points != 0 {
            self.points
        } else {
            let m = 8 * (2 * n + 1);
            m.div_ceil(self.subharmonic) * self.subharmonic
        }
    }
}
