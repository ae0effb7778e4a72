//! The errors of the command line. Each message is complete on its own (it names the
//! file, the key or the flag); the underlying error stays reachable as its source.

use std::path::PathBuf;

/// Why a command failed; nothing has been written when it is returned.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The case (file, key, model or a solve) was refused.
    #[error(transparent)]
    Case(#[from] gearhbm_case::CaseError),
    /// A library check of a command-line value failed (it names the flag).
    #[error(transparent)]
    Core(#[from] gearhbm_core::error::Error),
    /// A command-line value is out of its range.
    #[error("{flag}: {reason}")]
    Flag {
        /// The flag, e.g. `--steps`.
        flag: &'static str,
        /// What is wrong and what to give instead.
        reason: String,
    },
    /// A combination the command does not do.
    #[error("{0}; nothing was written")]
    Refused(String),
    /// A figure could not be drawn.
    #[error("figure: {0}")]
    Plot(String),
    /// A file could not be written.
    #[error("cannot write {}: {source}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// Output could not be formatted.
    #[error(transparent)]
    Json(#[from] serde_json::Error),
    /// CSV output could not be formatted.
    #[error(transparent)]
    Csv(#[from] csv::Error),
}

impl CliError {
    /// A flag's value refused with `reason`.
    pub fn flag(flag: &'static str, reason: impl Into<String>) -> Self {
        CliError::Flag {
            flag,
            reason: reason.into(),
        }
    }
}

impl From<String> for CliError {
    fn from(s: String) -> Self {
        CliError::Plot(s)
    }
}

/// Shorthand for the commands' results.
pub type Result<T> = std::result::Result<T, CliError>;
