//! Results of a run: [`Solution`], [`Status`], [`RunReport`], and the input error
//! [`IntegrateError`].

use std::fmt;

use super::stats::SolverStats;

/// How a run ended. Numerical failure is a status, not an error: the samples computed before
/// it are kept.
#[derive(Debug, Clone, PartialEq)]
pub enum Status {
    /// Every requested output time was reached.
    Complete,
    /// The run stopped early at solver time `time` (s), for `reason` (in words): step-size
    /// collapse, a diffsol error, a non-finite state, an `OdeSystem::check` error, or
    /// `max_steps` exceeded.
    Failed {
        /// Time (s) of the last accepted step (the failing step did not complete).
        time: f64,
        /// Why the run stopped.
        reason: String,
    },
    /// The observer of [`integrate_with`](super::integrate_with) asked to stop after the
    /// sample at `time` (s).
    Stopped {
        /// Time (s) of the last sample delivered.
        time: f64,
    },
}

impl Status {
    /// True for [`Status::Complete`].
    pub fn is_complete(&self) -> bool {
        matches!(self, Status::Complete)
    }
}

/// Samples at the requested output times, with statistics and the final status.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// Output times reached (s): a prefix of the requested `t_out`.
    pub times: Vec<f64>,
    /// State at each entry of `times` (one `Vec` of length `dim` per time).
    pub states: Vec<Vec<f64>>,
    /// Work counters of the run.
    pub stats: SolverStats,
    /// How the run ended.
    pub status: Status,
}

impl Solution {
    /// True unless the run completed (then fewer samples than requested may be present).
    pub fn is_partial(&self) -> bool {
        !self.status.is_complete()
    }

    /// The last sample `(t, x)`, if any.
    pub fn last(&self) -> Option<(f64, &[f64])> {
        Some((*self.times.last()?, self.states.last()?.as_slice()))
    }
}

/// What [`integrate_with`](super::integrate_with) returns: the samples went to the observer.
#[derive(Debug, Clone, PartialEq)]
pub struct RunReport {
    /// Number of samples delivered to the observer (a prefix of `t_out`).
    pub samples: usize,
    /// Work counters of the run.
    pub stats: SolverStats,
    /// How the run ended.
    pub status: Status,
}

/// Bad input to [`integrate`](super::integrate): nothing was integrated.
#[derive(Debug, Clone, PartialEq)]
pub enum IntegrateError {
    /// A field of `SolverOptions` is out of its allowed range.
    InvalidOption {
        /// Field name, e.g. `"rtol"`.
        field: &'static str,
        /// The rejected value, formatted.
        value: String,
        /// What is allowed, in words with the unit (`must be ...`).
        allowed: &'static str,
    },
    /// `t_out` has fewer than two entries.
    TooFewOutputTimes {
        /// Length given.
        len: usize,
    },
    /// `t_out[index]` is not finite.
    NonFiniteTime {
        /// Offending index.
        index: usize,
    },
    /// `t_out[index] <= t_out[index - 1]`.
    TimesNotIncreasing {
        /// Offending index.
        index: usize,
    },
    /// `x0.len()` differs from `OdeSystem::dim()`.
    StateLength {
        /// `OdeSystem::dim()`.
        expected: usize,
        /// `x0.len()`.
        got: usize,
    },
    /// The system has dimension 0.
    EmptySystem,
    /// `x0[index]` is NaN or infinite.
    NonFiniteInitialState {
        /// Offending index.
        index: usize,
    },
    /// diffsol rejected the problem while it was being set up (message from diffsol).
    Setup(String),
}

impl fmt::Display for IntegrateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IntegrateError::InvalidOption {
                field,
                value,
                allowed,
            } => write!(
                f,
                "invalid solver option `{field}` = {value} is not allowed: {allowed}"
            ),
            IntegrateError::TooFewOutputTimes { len } => {
                write!(f, "t_out needs at least 2 times, got {len}")
            }
            IntegrateError::NonFiniteTime { index } => {
                write!(f, "t_out[{index}] is not finite")
            }
            IntegrateError::TimesNotIncreasing { index } => write!(
                f,
                "t_out must be strictly increasing: t_out[{index}] <= t_out[{}]",
                index - 1
            ),
            IntegrateError::StateLength { expected, got } => write!(
                f,
                "x0 has length {got} but the system dimension is {expected}"
            ),
            IntegrateError::EmptySystem => write!(f, "the system has dimension 0"),
            IntegrateError::NonFiniteInitialState { index } => {
                write!(f, "x0[{index}] is not finite")
            }
            IntegrateError::Setup(msg) => write!(f, "solver setup failed: {msg}"),
        }
    }
}

impl std::error::Error for IntegrateError {}

/// The text of a caught panic.
pub(crate) fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_string())
}
