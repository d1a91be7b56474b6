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

/// A number as an error message shows it: as Rust prints it, but in exponent form beyond
/// 1e15 and below 1e-6 (1e308 is `1e308`, not 309 digits).
#[derive(Debug, Clone, Copy)]
pub struct Shown(pub f64);

impl std::fmt::Display for Shown {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let a = self.0.abs();
        if a.is_finite() && a != 0.0 && !(1e-6..1e15).contains(&a) {
            write!(f, "{:e}", self.0)
        } else {
            write!(f, "{}", self.0)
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
        return Err(invalid(
            field,
            format!("must be positive, got {}", Shown(value)),
        ));
    }
    Ok(())
}

/// Rejects a non-finite or negative value.
pub(crate) fn check_non_negative(field: &str, value: f64) -> Result<()> {
    if !value.is_finite() {
        return Err(invalid(field, format!("must be finite, got {value}")));
    }
    if value < 0.0 {
        return Err(invalid(
            field,
            format!("must be non-negative, got {}", Shown(value)),
        ));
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

#[cfg(test)]
mod tests {
    use super::Shown;

    #[test]
    fn numbers_in_messages_are_short() {
        let shown = |x: f64| Shown(x).to_string();
        assert_eq!(shown(1e308), "1e308");
        assert_eq!(shown(-2.5e20), "-2.5e20");
        assert_eq!(shown(3e-9), "3e-9");
        assert_eq!(shown(0.05), "0.05");
        assert_eq!(shown(95.0), "95");
        assert_eq!(shown(0.0), "0");
        assert_eq!(shown(f64::NAN), "NaN");
    }
}
