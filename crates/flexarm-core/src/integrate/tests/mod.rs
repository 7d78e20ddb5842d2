//! Tests of the integrators against problems with known solutions.
mod accuracy;
mod api;
#[cfg(feature = "cvode")]
mod cvode;
mod failure;
mod measure;
mod problems;
mod snapshot;
mod stiff;
