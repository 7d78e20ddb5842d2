//! The thesis's controlled move (chapter 5): model TFTFEL of the thesis arm with its 1 kg
//! payload 8 cm off centre, moved from 15 / 15 to 45 / 45 deg in 1 s along the ramped
//! profile by individual joint control (geared DC servos, double pole at -100 1/s).
//!
//! `cargo run --release -p flexarm-core --example controlled_move`

use flexarm_core::control::{Actuator, GainChoice, JointController, LawKind};
use flexarm_core::model::{ArmModel, ModelKind, ModelSpec};
use flexarm_core::params::presets;
use flexarm_core::sim::{initial_state, simulate, InitialFlex, SimOptions};
use flexarm_core::trajectory::{Move, Profile};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let deg = std::f64::consts::PI / 180.0;
    let spec = ModelSpec::new(ModelKind::Tftfel);
    let model = ArmModel::new(&presets::thesis(), &spec, [15.0 * deg; 2])?;
    let ramp = Move::new([15.0 * deg; 2], [45.0 * deg; 2], 1.0, Profile::Ramp)?;
    let law = JointController::new(
        &model,
        LawKind::Ijc,
        GainChoice::Pole(100.0),
        Actuator::Servo,
        ramp,
    )?;
    let start = initial_state(&model, &InitialFlex::Static, [0.0; 2])?;
    let run = simulate(
        &model,
        &law,
        &start,
        &SimOptions {
            end_time: 4.0,
            ..SimOptions::default()
        },
    )?;
    let end = run.samples.last().ok_or("no samples")?;
    println!(
        "t = {} s: theta = {:.3} / {:.3} deg, link-2 tip deflection {:.2e} m",
        end.t,
        end.theta[0] / deg,
        end.theta[1] / deg,
        end.w_tip[1]
    );
    Ok(())
}
