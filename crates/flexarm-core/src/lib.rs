//! # flexarm-core
//!
//! The library behind `flexarm`: two-link robot arms whose links bend and
//! twist (Hinds 1988, *Simulation of a two link robot manipulator with elastic
//! members*), with equations of motion derived exactly from the Lagrangian.
//! The crate does no file I/O.
//!
//! ## A tour
//!
//! * [`params`]: the physical arm (links: length, material, cross-section;
//!   payload, joint-2 housing, motors) with validation that names the key, and
//!   the thesis presets ([`params::presets`]).
//! * [`modes`]: assumed-mode shapes of the cantilever, clamped-free or carrying
//!   its tip body, their eigenvalues (bracketed root finding) and the modal
//!   integrals (Gauss-Legendre).
//! * [`model`]: the general model. [`model::spec`] says which fields are on
//!   (the thesis's RR, TT, TTEL, TTFEL and TFTFEL are presets), [`model::arm`]
//!   builds an immutable [`model::arm::ArmModel`] once, [`model::kinematics`]
//!   is the exact kinematics, [`model::geometric_jacobian`],
//!   [`model::jacobians`] and [`model::rates`] its derivatives (pose columns,
//!   rates and bias accelerations; the link objects' in their links' body axes,
//!   where the Gram forms' dot products are cheapest), [`model::support`] which
//!   coordinates move each part of the chain, [`model::mass_bias`] the mass
//!   matrix and bias forces from the energies, [`model::dynamics`] forward
//!   dynamics, energy and the state Jacobian, [`model::linearize`] the
//!   locked-joint modal analysis and [`model::observe`] the physical outputs.
//!   Everything that touches the physics is generic over the scalar
//!   ([`model::scalar::Real`]), so dual numbers give exact derivatives.
//! * [`codegen`]: a tracing scalar that records the generic physics as a tape of
//!   operations (shared, folded, pruned) and compiles it in process with Cranelift;
//!   [`model::kernel`] traces the model's terms and state-Jacobian derivatives into
//!   such kernels, which the runs use (with the generic code's bits).
//! * [`integrate`]: stiff (BDF, ESDIRK34, TR-BDF2) and explicit (Tsit45)
//!   integrators from diffsol, the Verner pairs and Radau IIA from
//!   differential-equations and, with the `cvode` (system SUNDIALS) or
//!   `cvode-vendored` (bundled) feature, SUNDIALS CVODE's variable-order
//!   Adams, behind a small [`integrate::OdeSystem`] trait, with dense output,
//!   statistics, failure reporting and the probe behind `auto`.
//! * [`control`]: geared DC servos and the joint control laws of the thesis
//!   (individual joint control, gravity feedforward, nonlinear feedback,
//!   computed torque, flexible feedback), each a [`control::Controller`]; the
//!   open-loop drivers [`control::Passive`] and [`control::OpenLoop`].
//! * [`trajectory`]: reference moves (the thesis's bang-bang and ramp, and a
//!   quintic), and [`metrics`]: overshoot, settling, lag, end-effector
//!   vibration and actuator use, computed from a run's samples.
//! * [`sim`]: [`sim::simulate`] composes dynamics, a [`control::Controller`], an
//!   integrator and an observer into a run of [`sim::Sample`]s; `auto` picks the
//!   method by a probe of the run's first steps ([`sim::auto_method_probe`]).
//!
//! The modules import one way, codegen -> params -> modes -> model -> {integrate,
//! trajectory} -> control -> sim (codegen at the bottom, importing nothing of the crate),
//! with metrics a leaf (`docs/architecture.md`; checked by
//! `tests/layering.rs`).
//!
//! Units are SI throughout (m, kg, s, rad, N, N m); the model is documented in
//! `docs/model.md`.
//!
//! ```
//! use flexarm_core::model::arm::ArmModel;
//! use flexarm_core::model::spec::{ModelKind, ModelSpec};
//! use flexarm_core::params::presets;
//! use flexarm_core::control::Passive;
//! use flexarm_core::sim::{initial_state, simulate, InitialFlex, SimOptions};
//!
//! let model = ArmModel::new(&presets::thesis(), &ModelSpec::new(ModelKind::Rr), [0.0, 0.0]).unwrap();
//! let init = initial_state(&model, &InitialFlex::Undeformed, [0.0; 2]).unwrap();
//! let opts = SimOptions { end_time: 0.5, output_dt: 0.1, ..SimOptions::default() };
//! let run = simulate(&model, &Passive, &init, &opts).unwrap();
//! assert!(run.samples.last().unwrap().theta[0] < 0.0); // released from the horizontal, it falls
//! ```

//! The thesis's controlled move (chapter 5; `examples/controlled_move.rs`): TFTFEL, the
//! 1 kg payload 8 cm off centre, ramp from 15 / 15 to 45 / 45 deg in 1 s under
//! individual joint control through the geared servos:
//!
//! ```
//! use flexarm_core::control::{Actuator, GainChoice, JointController, LawKind};
//! use flexarm_core::model::{ArmModel, ModelKind, ModelSpec};
//! use flexarm_core::params::presets;
//! use flexarm_core::sim::{initial_state, simulate, InitialFlex, SimOptions};
//! use flexarm_core::trajectory::{Move, Profile};
//!
//! let deg = std::f64::consts::PI / 180.0;
//! let model = ArmModel::new(&presets::thesis(), &ModelSpec::new(ModelKind::Tftfel), [15.0 * deg; 2])?;
//! let ramp = Move::new([15.0 * deg; 2], [45.0 * deg; 2], 1.0, Profile::Ramp)?;
//! let law = JointController::new(&model, LawKind::Ijc, GainChoice::Pole(100.0), Actuator::Servo, ramp)?;
//! let start = initial_state(&model, &InitialFlex::Static, [0.0; 2])?;
//! let run = simulate(&model, &law, &start, &SimOptions { end_time: 4.0, ..SimOptions::default() })?;
//! let end = run.samples.last().unwrap();
//! assert!(run.status.is_complete());
//! assert!((end.theta[0] / deg - 45.0).abs() < 0.5 && (end.theta[1] / deg - 45.0).abs() < 0.5);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

// The numeric kernels index several parallel arrays with one loop variable,
// mirroring the sums in the equations; iterator chains would hide them.
#![allow(clippy::needless_range_loop)]

pub mod benchmark;
pub mod codegen;
pub mod control;
pub mod integrate;
pub mod linear;
pub mod metrics;
pub mod model;
pub mod modes;
pub mod names;
pub mod params;
pub mod sim;
pub mod trajectory;
