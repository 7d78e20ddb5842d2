//! Physical parameters of a two-link elastic arm, their validation, and the
//! thesis presets.
//!
//! All quantities are SI (m, kg, s, rad, N, N m, Pa, V, A, ohm). The parts follow
//! the model (`docs/model.md`; actuators in `docs/control.md`):
//!
//! - [`Material`] and [`Section`] give a [`LinkParams`] its distributed properties
//!   rhoA (kg/m), EI and GJ (N m^2) and rhoIp (kg m);
//! - [`Payload`] is the rigid body in the end-effector (mass, CG offset, inertia);
//! - [`Hub`] holds the joint-2 housing (motor 2's body at link 1's tip) and the
//!   joint-1 hub inertia;
//! - [`Motor`] is a geared DC servo (inductance neglected);
//! - [`ArmParams`] is the whole set; [`ArmParams::validate`] rejects NaN, infinities
//!   and unphysical values with a [`ParamError`] naming the key path
//!   (`link1.section.wall`, `payload.inertia`, `motor2.gear_ratio`, `gravity`, ...);
//! - [`presets`] reconstructs the arm of Hinds (1988); `docs/parameters.md`
//!   documents every number.
//!
//! Nothing here panics on bad input: constructors take any numbers, and
//! `validate` reports the first problem.

mod arm;
mod error;
mod link;
mod material;
mod motor;
mod payload;
pub mod presets;
mod section;

pub use arm::{ArmParams, STANDARD_GRAVITY};
pub use error::ParamError;
pub use link::LinkParams;
pub use material::Material;
pub use motor::Motor;
pub use payload::{Hub, Payload};
pub use section::{rectangle_torsion_constant, Section};
