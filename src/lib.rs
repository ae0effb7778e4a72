//! # gearhbm
//!
//! Semianalytical periodic solutions of spur gear dynamics by harmonic balance, after
//! He, Rook & Singh, ASME J. Mech. Des. 130(12), 2008: the dynamic transmission error
//! (DTE), mesh and friction forces and bearing motion of a spur gear pair with periodic
//! mesh stiffness and sliding friction, over a speed range, checked against a
//! time-domain reference.
//!
//! This crate re-exports the library ([`case`]: load or build a case, solve, sweep;
//! [`core`]: the model and the solvers; [`hbm_system!`]: the compile-time harmonic
//! balance) and carries the command-line program `gearhbm`.
//!
//! ```
//! use gearhbm::prelude::*;
//!
//! # fn main() -> Result<(), CaseError> {
//! # let path = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/cases/nasa-like.toml");
//! let case = Case::load(path)?;                  // "examples/cases/nasa-like.toml"
//! let r = case.solve(2000.0)?;                   // pinion speed, rpm
//! let dte = &r.solution.dte;                     // DTE δ in m, per mesh order
//! assert!(dte.amplitude(1) > 0.0);
//! let loads = &r.loads;                          // N_i per tooth pair, N
//! let friction = &r.friction;                    // F_fi per tooth pair, N
//! let bearings = r.bearings.as_ref();            // x_p, y_p, x_g, y_g, m
//! assert_eq!((loads.len(), friction.len()), (2, 2));
//! assert!(bearings.is_some());
//! # Ok(())
//! # }
//! ```

pub use gearhbm_case as case;
pub use gearhbm_core as core;

pub mod accuracy;
pub mod cli;
pub mod plot;
pub mod report;

/// The compile-time harmonic balance macro (through `gearhbm-core`'s `$crate`-passing
/// wrapper, so generated code names the runtime correctly from this crate too).
pub use gearhbm_core::hbm_system;
/// The procedural macro crate itself.
pub use gearhbm_macros as macros;

/// What most programs need: the case, its options and results.
pub mod prelude {
    pub use gearhbm_case::{Case, CaseError, Outputs, SolverOverrides, SweepOptions, SweepRoute};
    pub use gearhbm_core::hbm::{Method, Order, SolverOptions, Variant};
    pub use gearhbm_core::response::{ModelKind, Response};
    pub use gearhbm_core::series::Series;
    pub use gearhbm_core::solution::{Solution, Stability};
}
