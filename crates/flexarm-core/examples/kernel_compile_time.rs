//! Traces and compiles the compiled kernel (`model::Kernel`) of the fall's model and of the
//! thesis arm's TFTFEL with 1 and 3 modes per field, three times each, and prints the tape
//! sizes (nodes of the terms and the derivatives) and their trace and compile times (ms).
//! `cargo run --release -p flexarm-core --example kernel_compile_time`
use flexarm_core::benchmark::kernel_models::kernel_models;
use flexarm_core::model::Kernel;
fn main() {
    let v = kernel_models().unwrap();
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
