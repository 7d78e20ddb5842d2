//! The thesis's optimal gear ratio (chapter 3): `N = sqrt(J_L / J_m)`.
//!
//! A motor of rotor inertia `J_m` driving a load `J_L` through a gear `N` gives
//! the load the acceleration `T_gen / (N J_m + J_L / N)`, largest at
//! `N = sqrt(J_L / J_m)` (friction and gravity ignored, as in the thesis).
//!
//! The load inertia seen by joint i is taken from the rigid (RR) model of the
//! same parameters at a configuration: the diagonal entry `M_ii` of its mass
//! matrix minus the joint's own reflected rotor inertia `N_i^2 J_m,i` (which the
//! model includes in `M_ii`). For joint 1 it depends on theta2.

use crate::model::arm::BuildError;
pub use crate::model::rigid::{rigid_dynamics, rigid_mass};
use crate::params::ArmParams;

/// The thesis's gear ratios, joint 1 and joint 2 (chapter 5: 400/1 and 175/1).
pub const THESIS_GEAR_RATIOS: [f64; 2] = [400.0, 175.0];

/// Load inertia seen by each joint at `joints` (rad), kg m^2: `M_ii(RR) - N_i^2 J_m,i`.
pub fn load_inertias(params: &ArmParams, joints: [f64; 2]) -> Result<[f64; 2], BuildError> {
    let m = rigid_mass(&rigid_dynamics(params, joints)?, joints);
    Ok([
        m[0][0] - params.motor1.reflected_inertia(),
        m[1][1] - params.motor2.reflected_inertia(),
    ])
}

/// Optimal gear ratios `N_i = sqrt(J_L,i / J_m,i)` at `joints` (rad).
pub fn optimal_gear_ratios(params: &ArmParams, joints: [f64; 2]) -> Result<[f64; 2], BuildError> {
    let jl = load_inertias(params, joints)?;
    Ok([
        params.motor1.optimal_gear_ratio(jl[0]),
        params.motor2.optimal_gear_ratio(jl[1]),
    ])
}

/// The gear-ratio rule evaluated at one configuration, for reports.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GearReport {
    /// Configuration (rad).
    pub joints: [f64; 2],
    /// Load inertia per joint (kg m^2).
    pub load_inertia: [f64; 2],
    /// Rotor inertia per joint (kg m^2).
    pub rotor_inertia: [f64; 2],
    /// `sqrt(J_L / J_m)` per joint.
    pub optimal: [f64; 2],
    /// The gear ratios of the parameters.
    pub current: [f64; 2],
    /// The thesis's 400 and 175.
    pub thesis: [f64; 2],
}

/// The optimal gear ratios at `joints` (rad) next to the current and the thesis's ratios.
pub fn gear_report(params: &ArmParams, joints: [f64; 2]) -> Result<GearReport, BuildError> {
    let load_inertia = load_inertias(params, joints)?;
    Ok(GearReport {
        joints,
        load_inertia,
        rotor_inertia: [params.motor1.rotor_inertia, params.motor2.rotor_inertia],
        optimal: [
            params.motor1.optimal_gear_ratio(load_inertia[0]),
            params.motor2.optimal_gear_ratio(load_inertia[1]),
        ],
        current: [params.motor1.gear_ratio, params.motor2.gear_ratio],
        thesis: THESIS_GEAR_RATIOS,
    })
}

impl std::fmt::Display for GearReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "gear ratio N = sqrt(J_L/J_m) at theta = {:.1} / {:.1} deg:",
            self.joints[0].to_degrees(),
            self.joints[1].to_degrees()
        )?;
        for i in 0..2 {
            writeln!(
                f,
                "  joint {}: J_L = {:.4} kg m^2, J_m = {:.3e} kg m^2, N = {:.1} (used {:.0}, thesis {:.0})",
                i + 1,
                self.load_inertia[i],
                self.rotor_inertia[i],
                self.optimal[i],
                self.current[i],
                self.thesis[i]
            )?;
        }
        Ok(())
    }
}
