//! Checks of numeric arguments shared by the subcommands; each error names its flag.

/// Rejects a count of 0 for `flag`.
pub fn at_least_one(flag: &str, count: u64) -> Result<(), String> {
    match count {
        0 => Err(format!("{flag}: must be at least 1")),
        _ => Ok(()),
    }
}

/// Rejects a time limit for `flag` that is not a positive number of seconds.
pub fn positive_seconds(flag: &str, seconds: f64) -> Result<(), String> {
    if seconds.is_finite() && seconds > 0.0 {
        Ok(())
    } else {
        Err(format!(
            "{flag}: must be a positive number of seconds, got {seconds}"
        ))
    }
}
