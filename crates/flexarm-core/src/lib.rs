//! flexarm-core (architecture tour written once the pieces land).
// The numeric kernels index several parallel arrays with one loop variable,
// mirroring the sums in the equations; iterator chains would hide them.
#![allow(clippy::needless_range_loop)]

pub mod integrate;
pub mod model;
pub mod modes;
pub mod params;
pub mod sim;
