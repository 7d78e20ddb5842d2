//! The error type of the mode-shape module.

use std::fmt;

/// Everything that can go wrong while building or evaluating mode shapes.
///
/// Every variant names the offending quantity, its value and what is allowed.
#[derive(Clone, Debug, PartialEq)]
pub enum ModeError {
    /// A physical or numerical input is out of its allowed range
    /// (e.g. a length <= 0 m, a NaN, a negative tip mass).
    InvalidInput {
        /// Name of the quantity, with its unit (e.g. `"length (m)"`).
        quantity: &'static str,
        /// The value that was given.
        value: f64,
        /// What would have been accepted.
        allowed: &'static str,
    },
    /// More modes were requested than [`super::MAX_SHAPE_MODES`].
    TooManyModes {
        /// Number of modes asked for.
        requested: usize,
        /// Largest number accepted.
        max: usize,
    },
    /// A quadrature rule with zero nodes was requested.
    NoQuadratureNodes,
    /// A mode index is not below the number of modes.
    ModeIndex {
        /// The 0-based index asked for.
        index: usize,
        /// Number of modes in the set.
        len: usize,
    },
    /// A position is outside the link, `[0, length]` (m).
    OutOfDomain {
        /// Position asked for (m).
        y: f64,
        /// Length of the link (m).
        length: f64,
    },
    /// The root finder could not locate eigenvalue number `mode` (1-based).
    RootNotFound {
        /// 1-based index of the eigenvalue.
        mode: usize,
        /// Which frequency equation.
        equation: &'static str,
    },
    /// A shape's tip value is zero or not finite, so it cannot be tip-normalized.
    ZeroTipValue {
        /// 1-based index of the mode.
        mode: usize,
        /// Its eigenvalue `lambda = beta l` (dimensionless).
        lambda: f64,
        /// The raw (un-normalized) tip value.
        tip_value: f64,
    },
}

impl fmt::Display for ModeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModeError::InvalidInput {
                quantity,
                value,
                allowed,
            } => write!(f, "{quantity} = {value} is not allowed: expected {allowed}"),
            ModeError::TooManyModes { requested, max } => write!(
                f,
                "number of modes = {requested} is not allowed: expected at most {max}"
            ),
            ModeError::NoQuadratureNodes => write!(
                f,
                "number of quadrature nodes = 0 is not allowed: expected at least 1"
            ),
            ModeError::ModeIndex { index, len } => write!(
                f,
                "mode index = {index} is not allowed: expected an index below {len}"
            ),
            ModeError::OutOfDomain { y, length } => write!(
                f,
                "position y = {y} m is not allowed: expected 0 <= y <= {length} m"
            ),
            ModeError::RootNotFound { mode, equation } => write!(
                f,
                "eigenvalue number {mode} of the {equation} frequency equation was not found"
            ),
            ModeError::ZeroTipValue {
                mode,
                lambda,
                tip_value,
            } => write!(
                f,
                "mode {mode} (lambda = {lambda}) has tip value {tip_value}: \
                 expected a finite non-zero tip value to normalize by"
            ),
        }
    }
}

impl std::error::Error for ModeError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_names_quantity_value_and_range() {
        let e = ModeError::InvalidInput {
            quantity: "length (m)",
            value: -1.0,
            allowed: "a finite number > 0",
        };
        let s = e.to_string();
        assert!(
            s.contains("length (m)") && s.contains("-1") && s.contains("> 0"),
            "{s}"
        );
        let e: Box<dyn std::error::Error> = Box::new(ModeError::TooManyModes {
            requested: 101,
            max: 100,
        });
        assert!(e.to_string().contains("101"));
    }
}
