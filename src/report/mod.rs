//! What the commands print: the `solve` JSON and text, the `sweep` CSV, the `kh` and
//! `modes` JSON (docs/cli.md), in one number format.

pub mod json;
pub mod number;
pub mod sweep_csv;
pub mod text;

pub use json::{contact_json, kh_json, modes_json, series_json, solve_json};
pub use number::{mesh_hz, number, optional};
pub use sweep_csv::SweepColumns;
pub use text::solve_text;
