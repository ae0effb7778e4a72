//! The error of the case layer, with its source chain.

use std::path::PathBuf;

/// An error in a case: where it came from and what is wrong. The `Display` text is
/// complete on its own (it names the file and the key); [`std::error::Error::source`]
/// gives the underlying error for programs that inspect it.
#[derive(Debug, thiserror::Error)]
pub enum CaseError {
    /// The file could not be read.
    #[error("cannot read case file {}: {source}", path.display())]
    Read {
        /// The path.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The TOML is malformed or has an unknown or ill-typed key.
    #[error("{origin}: {message}")]
    Syntax {
        /// The file (or "case" for text without a file).
        origin: String,
        /// The parser's message (names the key and, for text, the line).
        message: String,
    },
    /// A value breaks a rule of the model or of the solver options.
    #[error("{origin}: {source}")]
    Model {
        /// The file (or "case").
        origin: String,
        /// The model's error (names the key).
        source: gearhbm_core::error::Error,
    },
    /// A value of a case file breaks a rule: [`CaseError::Model`] with the line and
    /// column (1-based, in characters) where the key it names is written.
    #[error("{origin}: line {line}, column {column}: {source}")]
    InFile {
        /// The file.
        origin: String,
        /// Line of the key.
        line: usize,
        /// Column of the key.
        column: usize,
        /// The model's error (names the key).
        source: gearhbm_core::error::Error,
    },
    /// A solve or sweep failed at one speed.
    #[error("at {rpm} rpm: {source}")]
    Solve {
        /// Pinion speed, rpm.
        rpm: f64,
        /// Why.
        source: gearhbm_core::error::Error,
    },
    /// The output sink of a streaming sweep failed.
    #[error("{0}")]
    Sink(String),
}

impl CaseError {
    /// The case-file key the error names, when it names one.
    pub fn key(&self) -> Option<&str> {
        match self {
            CaseError::Model {
                source: gearhbm_core::error::Error::Invalid { key, .. },
                ..
            }
            | CaseError::InFile {
                source: gearhbm_core::error::Error::Invalid { key, .. },
                ..
            }
            | CaseError::Solve {
                source: gearhbm_core::error::Error::Invalid { key, .. },
                ..
            } => Some(key),
            _ => None,
        }
    }
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, CaseError>;
