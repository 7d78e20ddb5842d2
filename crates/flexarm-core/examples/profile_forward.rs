//! Runs forward dynamics or the state Jacobian in a loop (for profilers and instruction
//! counts, e.g. `valgrind --tool=callgrind`).
//!
//! `cargo run --release -p flexarm-core --example profile_forward -- [forward|jacobian]
//! [MODEL] [MODES] [CALLS] [compiled|generic]`, by default `forward tftfel 1 20000 generic`,
//! at the state of the `dynamics` bench (`compiled`: with the model's compiled kernel).
use flexarm_core::model::arm::ArmModel;
use flexarm_core::model::spec::{ModelKind, ModelSpec};
use flexarm_core::model::Kernel;
use flexarm_core::params::presets;
use nalgebra::DMatrix;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |i: usize, default: &str| args.get(i).cloned().unwrap_or(default.to_string());
    let what = arg(0, "forward");
    let kind: ModelKind = arg(1, "tftfel").parse().expect("model kind");
    let modes: usize = arg(2, "1").parse().expect("modes");
    let calls: usize = arg(3, "20000").parse().expect("calls");
    let spec = ModelSpec::new(kind).with_modes(modes);
    let m = ArmModel::new(&presets::thesis(), &spec, [0.26, 0.26]).unwrap();
    let n = m.dof();
    let q: Vec<f64> = (0..n)
        .map(|i| if i < 2 { 0.4 + 0.1 * i as f64 } else { 1e-4 })
        .collect();
    let qd: Vec<f64> = (0..n).map(|i| 0.5 - 0.05 * i as f64).collect();
    let mut ws = m.dynamics.workspace();
    if arg(4, "generic") == "compiled" {
        let k = std::sync::Arc::new(Kernel::new(&m.dynamics).expect("kernel"));
        k.compile_derivatives().expect("derivatives");
        m.dynamics.attach_kernel(&mut ws, k).expect("same model");
    }
    let mut qdd = vec![0.0; n];
    let mut jac = DMatrix::zeros(2 * n, 2 * n);
    let mut s = 0.0;
    for _ in 0..calls {
        if what == "jacobian" {
            m.dynamics
                .state_jacobian(&q, &qd, [1.0, 0.5], &mut ws, &mut jac)
                .unwrap();
            s += jac[(n, 0)];
        } else {
            m.dynamics
                .forward(&q, &qd, [1.0, 0.5], &mut ws, &mut qdd)
                .unwrap();
            s += qdd[0];
        }
    }
    println!("{s}");
}
