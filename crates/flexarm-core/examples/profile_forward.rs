//! Runs forward dynamics in a loop (for profilers).
use flexarm_core::model::arm::ArmModel;
use flexarm_core::model::spec::{ModelKind, ModelSpec};
use flexarm_core::params::presets;
fn main() {
    let m = ArmModel::new(
        &presets::thesis(),
        &ModelSpec::new(ModelKind::Tftfel),
        [0.26, 0.26],
    )
    .unwrap();
    let n = m.dof();
    let q: Vec<f64> = (0..n).map(|i| if i < 2 { 0.4 } else { 1e-4 }).collect();
    let qd = vec![0.3; n];
    let mut ws = m.dynamics.workspace();
    let mut qdd = vec![0.0; n];
    let mut s = 0.0;
    for _ in 0..20_000 {
        m.dynamics
            .forward(&q, &qd, [1.0, 0.5], &mut ws, &mut qdd)
            .unwrap();
        s += qdd[0];
    }
    println!("{s}");
}
