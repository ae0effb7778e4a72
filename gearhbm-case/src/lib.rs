//! # gearhbm-case
//!
//! The library front of gearhbm: load a case file (TOML, with CSV tables) or build a
//! case in code, change it key by key, and solve it at one speed or sweep it over many,
//! with every output the command line prints — the dynamic transmission error (DTE),
//! mesh loads, friction forces, bearing motion, stability — as typed values.
//!
//! ```
//! use gearhbm_case::{Case, SweepOptions};
//!
//! # fn main() -> Result<(), gearhbm_case::CaseError> {
//! # let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/cases/nasa-like.toml");
//! let case = Case::load(path)?;                 // e.g. "examples/cases/nasa-like.toml"
//! let r = case.solve(2000.0)?;                  // pinion speed, rpm
//! let dte = &r.solution.dte;                    // δ, m: mean, cos, sin per mesh order
//! println!("|δ₁| = {:.3e} m, stable: {:?}", dte.amplitude(1), r.solution.stability.map(|s| s.stable));
//!
//! // a changed copy: half the torque, then three speeds in parallel
//! let lighter = case.with("torque_pinion", 31.07)?;
//! let sweep = lighter.sweep(&[1000.0, 1500.0, 2000.0], &SweepOptions::default())?;
//! assert_eq!(sweep.len(), 3);
//! # Ok(())
//! # }
//! ```
//!
//! The case file's keys are described in `docs/case-file.md`, the model in
//! `docs/model.md`. Errors ([`CaseError`]) name the file and the key that is wrong.

mod attractors;
mod branch;
mod branch_end;
mod build;
mod case;
mod chunks;
mod contact_section;
mod engine;
mod error;
mod file;
mod geometry_keys;
mod key_position;
mod keys;
mod numbers;
mod responders;
mod run;
mod solver_section;
mod speed_run;
mod stability_map;
mod stiffness;
mod tables;
mod text;

pub use attractors::AttractorOptions;
pub use branch::{Branch, BranchPoint};
pub use branch_end::{BranchEnd, DEFAULT_MAX_POINTS};
pub use case::Case;
pub use error::{CaseError, Result};
pub use keys::{NUMERIC_KEYS, resolve as resolve_key};
pub use run::{Outputs, SweepOptions, SweepRoute};
pub use solver_section::{OrderValue, SolverOverrides, SolverSection, method_named, variant_named};
pub use stability_map::{MAX_RESONANCE_ORDER, NEUTRAL, StabilityMap, Tongue};

pub use gearhbm_core::contact::shooting::{Attractor, Census, CensusOptions, Outcome, StartGrid};
pub use gearhbm_core::response::{ModelKind, Response};
