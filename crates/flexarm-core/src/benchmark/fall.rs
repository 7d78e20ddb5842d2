//! The fall benchmark arm (`scenarios/fall.toml`), built in code for benches and tests.
//!
//! Both links 1 m aluminium tubes (outer diameter 50 mm, wall 3 mm, E = 72.4 GPa,
//! G = 27.6 GPa, rho = 2800 kg/m^3), a 2 kg point mass at joint 2, a 1 kg point payload
//! with its CG at (0.08, 0, 0.08) m in the end-effector frame, no hub or rotor inertia,
//! TFTFEL with one clamped-free mode per field, no damping, g = 9.81 m/s^2; released at
//! rest and undeformed from both links horizontal and simulated for 2 s.

use crate::model::arm::{ArmModel, BuildError};
use crate::model::spec::{ModelKind, ModelSpec};
use crate::modes::ModeFamily;
use crate::params::{presets, ArmParams, Hub, LinkParams, Material, Payload, Section};

use crate::integrate::SolverOptions;
use crate::sim::{initial_state, InitialFlex, InitialState, MethodChoice, SimOptions};

/// Simulated time of the fall (s).
pub const FALL_END_TIME: f64 = 2.0;

/// The fall's physical parameters.
pub fn fall_params() -> ArmParams {
    let link = LinkParams {
        length: 1.0,
        material: Material {
            youngs_modulus: 72.4e9,
            shear_modulus: 27.6e9,
            density: 2800.0,
        },
        section: Section::Tube {
            outer_diameter: 0.05,
            wall: 0.003,
        },
    };
    let mut p = presets::thesis();
    p.link1 = link;
    p.link2 = link;
    p.payload = Payload::point(1.0, [0.08, 0.0, 0.08]);
    p.hub = Hub {
        mass2: 2.0,
        inertia2: 0.0,
        inertia2_transverse: 0.0,
        inertia1: 0.0,
    };
    p.motor1.rotor_inertia = 0.0;
    p.motor2.rotor_inertia = 0.0;
    p.gravity = 9.81;
    p
}

/// The fall's model spec: TFTFEL, one clamped-free mode per field, no damping.
pub fn fall_spec() -> ModelSpec {
    let mut s = ModelSpec::new(ModelKind::Tftfel).with_modes(1);
    s.mode_family = ModeFamily::ClampedFree;
    s.damping_ratio = 0.0;
    s
}

/// The fall's model and its initial state (at rest, undeformed, both links horizontal).
pub fn fall_model() -> Result<(ArmModel, InitialState), BuildError> {
    let model = ArmModel::new(&fall_params(), &fall_spec(), [0.0, 0.0])?;
    let init = initial_state(&model, &InitialFlex::Undeformed, [0.0; 2])
        .expect("the undeformed initial state needs no solve");
    Ok((model, init))
}

/// The options of the fall's comparison runs: [`FALL_END_TIME`], output every 2 ms, the given
/// method and tolerances, and a step limit (10 million) no method reaches on the fall.
pub fn fall_options(method: MethodChoice, rtol: f64, atol: f64) -> SimOptions {
    SimOptions {
        end_time: FALL_END_TIME,
        output_dt: 0.002,
        method,
        solver: SolverOptions {
            max_steps: 10_000_000,
            ..SolverOptions::with_tolerances(rtol, atol)
        },
    }
}
