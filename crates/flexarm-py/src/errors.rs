//! The package's exceptions and the mapping of flexarm's failures (and Rust panics) to them.

use std::panic::{catch_unwind, AssertUnwindSafe};

use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

use crate::bridge::Error;

create_exception!(
    flexarm,
    ScenarioError,
    PyValueError,
    "Bad input: the message is the command line's (the key, the value, what is allowed)."
);
create_exception!(
    flexarm,
    SimulationError,
    PyRuntimeError,
    "A numerical failure; `run` holds the partial Run when there is one (else None)."
);

/// A flexarm failure as a Python exception: bad input (code 2) is a [`ScenarioError`].
pub fn to_py(e: Error) -> PyErr {
    if e.code == 2 {
        ScenarioError::new_err(e.message)
    } else {
        SimulationError::new_err(e.message)
    }
}

/// Text of a panic payload.
fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Runs `f`, turning a Rust panic into an [`Error`] (a [`SimulationError`] in Python).
pub fn guard<T>(f: impl FnOnce() -> Result<T, Error>) -> Result<T, Error> {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|p| {
        Err(Error {
            code: 1,
            message: format!("the simulator panicked: {}", panic_text(p.as_ref())),
        })
    })
}

/// [`guard`] with the GIL released while `f` runs.
pub fn detached<T: Send>(
    py: Python<'_>,
    f: impl FnOnce() -> Result<T, Error> + Send,
) -> PyResult<T> {
    py.detach(|| guard(f)).map_err(to_py)
}
