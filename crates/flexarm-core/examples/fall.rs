//! The 2-s passive fall of TFTFEL from the horizontal, with every method.
//!
//! `cargo run --release -p flexarm-core --example fall [MODES] [RTOL]`
use flexarm_core::integrate::{Method, SolverOptions};
use flexarm_core::model::arm::ArmModel;
use flexarm_core::model::spec::{ModelKind, ModelSpec};
use flexarm_core::params::presets;
use flexarm_core::sim::{initial_state, simulate, InitialFlex, MethodChoice, Passive, SimOptions};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let modes: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(1);
    let rtol: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1e-6);
    let model = ArmModel::new(
        &presets::thesis(),
        &ModelSpec::new(ModelKind::Tftfel).with_modes(modes),
        [0.0, 0.0],
    )
    .unwrap();
    let init = initial_state(&model, &InitialFlex::Static, [0.0; 2]).unwrap();
    for m in [
        Method::Bdf,
        Method::Esdirk34,
        Method::TrBdf2,
        Method::Tsit45,
    ] {
        let opts = SimOptions {
            end_time: 2.0,
            output_dt: 0.01,
            method: MethodChoice::Fixed(m),
            solver: SolverOptions::with_tolerances(rtol, 1e-6),
        };
        let r = simulate(&model, &Passive, &init, &opts).unwrap();
        let last = r.samples.last().unwrap();
        println!(
            "{m:9} {:?} theta=({:.6},{:.6}) drift {:.2e} | {}  wall {:.2} ms",
            r.status,
            last.theta[0],
            last.theta[1],
            r.energy.max_relative_deviation,
            r.stats.counts_line(),
            r.stats.wall_time_s * 1e3
        );
    }
}
