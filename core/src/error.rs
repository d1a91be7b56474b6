//! Errors of the core. Every invalid input names the field or argument it concerns.

use thiserror::Error;

/// The error type of `cpg_biped_core`.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum Error {
    /// A parameter is out of its domain. `field` is its dotted path, e.g. `body.thigh_mass`.
    #[error("invalid parameter `{field}`: {reason}")]
    InvalidParameter { field: String, reason: String },
    /// The state became non-finite at model time `time_s` (docs/model.md §7).
    #[error("the simulation state became non-finite at t = {time_s} s")]
    NonFinite { time_s: f64 },
    /// A snapshot, checkpoint or serialized buffer could not be used.
    #[error("invalid state data: {0}")]
    InvalidState(String),
}

impl Error {
    /// The error for a message that already names its file: a state error's text without
    /// its "invalid state data" prefix, any other in full.
    pub fn reason(&self) -> String {
        match self {
            Error::InvalidState(reason) => reason.clone(),
            other => other.to_string(),
        }
    }
}

/// Result alias of the core.
pub type Result<T> = std::result::Result<T, Error>;

pub(crate) fn invalid(field: impl Into<String>, reason: impl Into<String>) -> Error {
    Error::InvalidParameter {
        field: field.into(),
        reason: reason.into(),
    }
}

/// Rejects a non-finite or non-positive value.
pub(crate) fn check_positive(field: &str, value: f64) -> Result<()> {
    if !value.is_finite() {
        return Err(invalid(field, format!("must be finite, got {value}")));
    }
    if value <= 0.0 {
        return Err(invalid(field, format!("must be positive, got {value}")));
    }
    Ok(())
}

/// Rejects a non-finite or negative value.
pub(crate) fn check_non_negative(field: &str, value: f64) -> Result<()> {
    if !value.is_finite() {
        return Err(invalid(field, format!("must be finite, got {value}")));
    }
    if value < 0.0 {
        return Err(invalid(field, format!("must be non-negative, got {value}")));
    }
    Ok(())
}

/// Rejects a non-finite value.
pub(crate) fn check_finite(field: &str, value: f64) -> Result<()> {
    if !value.is_finite() {
        return Err(invalid(field, format!("must be finite, got {value}")));
    }
    Ok(())
}
