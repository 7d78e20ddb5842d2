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
    auto_candidates, auto_method, auto_method_probe, auto_method_probe_into, auto_probe,
    auto_probe_costs, auto_probe_into, stiffness_index, ProbeSink, AUTO_CANDIDATES,
    AUTO_CANDIDATE_COUNT, AUTO_EXPLICIT_FIRST, AUTO_PACE_FLOOR, AUTO_PROBE_SHARE, AUTO_PROBE_STEPS,
    AUTO_RUN_ON, AUTO_SHORT_RUN, AUTO_STARTUP_ALLOWANCE, AUTO_STIFF_FIRST, AUTO_SWITCH_MARGIN,
};
pub use initial::{initial_state, static_configuration, InitialError, InitialFlex, InitialState};
pub use sample::{Sample, SampleColumn, N_COLUMNS};
pub use simulate::{simulate, EnergyDrift, MethodChoice, SimError, SimOptions, SimResult};
