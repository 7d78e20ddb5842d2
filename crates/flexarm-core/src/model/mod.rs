//! The general elastic two-link arm: kinematics, energies, equations of motion.
pub mod inertia;
pub mod jacobians;
pub mod kinematics;
pub mod layout;
pub mod mass_bias;
pub mod scalar;
pub mod spec;
pub mod dynamics;
pub mod linearize;
pub mod tip_body;
pub mod observe;
pub mod arm;
