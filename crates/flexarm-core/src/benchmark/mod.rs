//! Benchmark cases of the integrators: arms, initial states and controllers built in
//! code, shared by the benches, the `auto` rule's tests and the table in
//! `docs/integrators.md`.

pub mod cases;
pub mod fall;
pub mod kernel_models;
pub mod stiffness;
