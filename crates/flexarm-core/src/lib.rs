//! flexarm-core (architecture tour written once the pieces land).
pub mod integrate;
pub mod model;
pub mod modes;
pub mod params;
pub mod sim;
