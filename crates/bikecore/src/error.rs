//! The one error type of bikecore.
//!
//! Every fallible function returns [`Result`]; the pyo3 layer maps each variant to a
//! Python exception in one place (`src/error.rs`), so nothing panics across the FFI
//! boundary and every message names the parameter, its value and the allowed range.

use thiserror::Error;

/// Errors raised by bikecore. Messages are written for the end user.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum BikestabError {
    /// A parameter has a value outside its allowed range (or is not finite).
    #[error("{name} = {}: {allowed}", short(*value))]
    InvalidParameter {
        /// Benchmark name of the parameter, e.g. `mB` or `rear_frame inertia`.
        name: String,
        /// The offending value (NaN or infinite values are shown as such).
        value: f64,
        /// A human-readable statement of the allowed range.
        allowed: String,
    },
    /// A parameter name that no model knows.
    #[error("unknown parameter {name:?}; allowed names: {allowed}")]
    UnknownParameter {
        /// The name that was given.
        name: String,
        /// Comma-separated list of valid names.
        allowed: String,
    },
    /// Array or batch shapes that do not fit together.
    #[error("shape mismatch: {0}")]
    Shape(String),
    /// A numerical procedure failed to converge or met a degenerate case.
    #[error("numerical failure: {0}")]
    Numerical(String),
}

/// `x` for a message, never longer than about 25 characters: plain decimal for
/// `1e-5 <= |x| < 1e16` (and 0), otherwise scientific (`1e300`, `1.5e-200`), so a huge
/// value does not print as 300 digits.
pub fn short(x: f64) -> String {
    let a = x.abs();
    if !x.is_finite() || a == 0.0 || (1e-5..1e16).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// Shorthand used throughout bikecore.
pub type Result<T> = std::result::Result<T, BikestabError>;

impl BikestabError {
    /// Build an [`BikestabError::InvalidParameter`].
    pub fn invalid(name: impl Into<String>, value: f64, allowed: impl Into<String>) -> Self {
        Self::InvalidParameter {
            name: name.into(),
            value,
            allowed: allowed.into(),
        }
    }

    /// The same error with `prefix` put before the parameter name of an
    /// [`BikestabError::InvalidParameter`] (`front tyre` + `C_alpha` -> `front tyre
    /// C_alpha`), so a nested field is named by its path; other variants unchanged.
    pub fn prefixed(self, prefix: &str) -> Self {
        match self {
            Self::InvalidParameter {
                name,
                value,
                allowed,
            } => Self::InvalidParameter {
                name: format!("{prefix} {name}"),
                value,
                allowed,
            },
            other => other,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prefixed_names_the_nested_field_and_keeps_other_variants() {
        let e = BikestabError::invalid("C_alpha", -1.0, "must be > 0").prefixed("front tyre");
        assert_eq!(e.to_string(), "front tyre C_alpha = -1: must be > 0");
        let big = BikestabError::invalid("c", 1e300, "must be <= 1e6");
        assert_eq!(big.to_string(), "c = 1e300: must be <= 1e6");
        assert_eq!(short(-1.5e-200), "-1.5e-200");
        assert_eq!(short(0.25), "0.25");
        let s = BikestabError::Shape("3 != 4".into());
        assert_eq!(s.clone().prefixed("front tyre"), s);
    }
}
