//! Simulation: the arm under a controller, integrated in time and observed.
//!
//! [`simulate`] composes the four parts: the model's [`Dynamics`](crate::model::dynamics::Dynamics),
//! a [`Controller`](crate::control::Controller), an integrator from [`crate::integrate`] and an observer that turns each
//! output state into a [`Sample`].

mod arm_system;
mod auto;
mod initial;
mod sample;
mod simulate;
pub mod validity;

pub use arm_system::{run_kernel, ArmSystem};
pub use auto::{
    auto_method, auto_method_probe, auto_probe, auto_probe_costs, AUTO_CANDIDATES,
    AUTO_PROBE_SHARE, AUTO_PROBE_STEPS, AUTO_STARTUP_ALLOWANCE,
};
pub use initial::{initial_state, static_configuration, InitialError, InitialFlex, InitialState};
pub use sample::{Sample, SampleColumn, N_COLUMNS};
pub use simulate::{simulate, EnergyDrift, MethodChoice, SimError, SimOptions, SimResult};
