//! Traces and compiles the compiled kernel (`model::Kernel`) of the fall's model and of the
//! thesis arm's TFTFEL with 1 and 3 modes per field, three times each, and prints the tape
//! sizes (nodes of the terms and the derivatives) and their trace and compile times (ms).
//! `cargo run --release -p flexarm-core --example kernel_compile_time`
use flexarm_core::benchmark::fall::fall_model;
use flexarm_core::model::arm::ArmModel;
use flexarm_core::model::spec::{ModelKind, ModelSpec};
use flexarm_core::model::Kernel;
use flexarm_core::params::presets;
fn main() {
    let p = presets::thesis();
    let mut v = vec![("fall".to_string(), fall_model().unwrap().0)];
    for modes in [1, 3] {
        let spec = ModelSpec::new(ModelKind::Tftfel).with_modes(modes);
        v.push((
            format!("TFTFEL {modes} mode(s) per field"),
            ArmModel::new(&p, &spec, [0.26, 0.26]).unwrap(),
        ));
    }
    for (name, m) in &v {
        for _ in 0..3 {
            let k = Kernel::new(&m.dynamics).unwrap();
            k.compile_derivatives().unwrap();
            let (t, d) = (k.info().terms, k.info().derivatives.unwrap());
            println!(
                "{name}: nodes {}/{} trace {:.1}/{:.1} ms compile {:.1}/{:.1} ms",
                t.nodes,
                d.nodes,
                t.trace_s * 1e3,
                d.trace_s * 1e3,
                t.compile_s * 1e3,
                d.compile_s * 1e3
            );
        }
    }
}
