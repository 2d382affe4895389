//! Error types. Every message is one line that names the source, the field and what is wrong.

use thiserror::Error;

/// A rule of the schema that a field breaks.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{field}: {message}")]
pub struct FieldError {
    pub field: String,
    pub message: String,
}

impl FieldError {
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> FieldError {
        FieldError {
            field: field.into(),
            message: message.into(),
        }
    }
}

/// A model file that cannot be used.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{origin}: {message}")]
pub struct LoadError {
    pub origin: String,
    pub message: String,
}

impl LoadError {
    pub fn new(origin: impl Into<String>, message: impl Into<String>) -> LoadError {
        LoadError {
            origin: origin.into(),
            message: message.into(),
        }
    }
}

/// A valid model that cannot be solved with the chosen analysis settings.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SolveError {
    /// The case and coupling leave no generalized coordinate, or are inconsistent.
    #[error("{0}")]
    Settings(String),
    /// The reduced mass matrix is singular and the shifted form could not rescue it.
    #[error("{0}")]
    Singular(String),
    /// A numerical step failed (reported, never hidden).
    #[error("{0}")]
    Numerical(String),
}
