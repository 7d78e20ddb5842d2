//! Simulation: the arm under a controller, integrated in time and observed.
//!
//! [`simulate`] composes the four parts: the model's [`Dynamics`](crate::model::dynamics::Dynamics),
//! a [`Controller`], an integrator from [`crate::integrate`] and an observer that turns each
//! output state into a [`Sample`].

mod arm_system;
mod controller;
mod initial;
mod sample;
mod simulate;
mod torque_table;

pub use arm_system::ArmSystem;
pub use controller::{Controller, OpenLoop, Passive};
pub use initial::{initial_state, static_configuration, InitialError, InitialFlex, InitialState};
pub use sample::Sample;
pub use simulate::{
    auto_method, auto_method_probe, auto_probe_costs, simulate, EnergyDrift, MethodChoice,
    SimError, SimOptions, SimResult, AUTO_CANDIDATES, AUTO_PROBE_STEPS,
};
pub use torque_table::{TableError, TorqueTable};
