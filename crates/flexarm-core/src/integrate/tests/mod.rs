//! Tests of the integrators against problems with known solutions.
mod accuracy;
mod api;
#[cfg(feature = "cvode")]
mod cvode;
mod failure;
mod high_order;
mod measure;
mod probe;
mod problems;
mod snapshot;
mod stiff;
