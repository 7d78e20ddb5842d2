//! The single error type of parameter validation, plus the small checking
//! helpers every parameter file uses to build it.
//!
//! Every check produces a [`ParamError`] naming the offending field by its key
//! path (`link1.section.wall`, `payload.inertia`, `motor2.gear_ratio`, ...), the
//! value that was given, and a sentence saying what is allowed, with the unit.

use std::fmt;

/// A rejected parameter value.
///
/// Displayed as `"{key} = {value}: {allowed}"`, for example
/// `payload.mass = -1: must be >= 0 (kg)`.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    /// Dotted key path of the offending field, e.g. `link1.section.wall`.
    pub key: String,
    /// The rejected value as text (scalars in Rust's `Display` form, arrays in brackets).
    pub value: String,
    /// What is allowed, including the unit, e.g. `must be > 0 (m)`.
    pub allowed: String,
}

impl ParamError {
    /// Builds an error from its three parts.
    pub fn new(
        key: impl Into<String>,
        value: impl Into<String>,
        allowed: impl Into<String>,
    ) -> Self {
        Self {
            key: key.into(),
            value: value.into(),
            allowed: allowed.into(),
        }
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {}: {}", self.key, self.value, self.allowed)
    }
}

impl std::error::Error for ParamError {}

/// Joins a key prefix and a field name: `key("link1.section", "wall")` is
/// `link1.section.wall`; an empty prefix gives the bare field name.
pub(crate) fn key(prefix: &str, field: &str) -> String {
    if prefix.is_empty() {
        field.to_string()
    } else {
        format!("{prefix}.{field}")
    }
}

/// Formats a slice of numbers as `[a, b, c]`.
pub(crate) fn fmt_vec(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| x.to_string()).collect();
    format!("[{}]", items.join(", "))
}

/// Formats a 3x3 matrix as `[[a, b, c], [d, e, f], [g, h, i]]`.
pub(crate) fn fmt_mat(m: &[[f64; 3]; 3]) -> String {
    let rows: Vec<String> = m.iter().map(|r| fmt_vec(r)).collect();
    format!("[{}]", rows.join(", "))
}

/// `must be {cmp} ({unit})`, with `finite and ` inserted when `v` is NaN or infinite.
fn allowed_text(v: f64, cmp: &str, unit: &str) -> String {
    if v.is_finite() {
        format!("must be {cmp} ({unit})")
    } else {
        format!("must be finite and {cmp} ({unit})")
    }
}

/// Requires a finite value strictly greater than zero.
pub(crate) fn positive(prefix: &str, field: &str, v: f64, unit: &str) -> Result<(), ParamError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(ParamError::new(
            key(prefix, field),
            v.to_string(),
            allowed_text(v, "> 0", unit),
        ))
    }
}

/// Requires a finite value greater than or equal to zero.
pub(crate) fn non_negative(
    prefix: &str,
    field: &str,
    v: f64,
    unit: &str,
) -> Result<(), ParamError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(ParamError::new(
            key(prefix, field),
            v.to_string(),
            allowed_text(v, ">= 0", unit),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_matches_contract_format() {
        let e = ParamError::new("payload.mass", "-1", "must be >= 0 (kg)");
        assert_eq!(e.to_string(), "payload.mass = -1: must be >= 0 (kg)");
    }

    #[test]
    fn helpers_build_keys_and_reject() {
        assert_eq!(key("link1.section", "wall"), "link1.section.wall");
        assert_eq!(key("", "gravity"), "gravity");
        let e = positive("link1", "length", 0.0, "m").unwrap_err();
        assert_eq!(e.key, "link1.length");
        assert_eq!(e.value, "0");
        assert!(e.allowed.contains("(m)"));
        assert!(non_negative("hub", "mass2", f64::NAN, "kg").is_err());
        assert!(non_negative("hub", "mass2", 0.0, "kg").is_ok());
        assert_eq!(fmt_vec(&[0.08, 0.0, -1.5]), "[0.08, 0, -1.5]");
    }

    #[test]
    fn is_std_error() {
        let e: Box<dyn std::error::Error> = Box::new(ParamError::new("gravity", "NaN", "x"));
        assert!(e.to_string().starts_with("gravity = NaN"));
    }
}
