//! The derivatives' two compiles against each other (`model::kernel`, "compiled again,
//! thoroughly"): the compile time of each and the time per Jacobian with each, on the fall's
//! model and the thesis arm's TFTFEL with 1 and 3 modes per field, and the break-even count
//! behind `JACOBIANS_BEFORE_RECOMPILE` (the extra compile time over the time saved per
//! Jacobian). The two are timed in rounds of 2 500 Jacobians, alternated in one process.
//! `cargo run --release -p flexarm-core --example derivatives_recompile`
use std::sync::Arc;
use std::time::Instant;

use flexarm_core::benchmark::kernel_models::kernel_models;
use flexarm_core::model::Kernel;
use nalgebra::DMatrix;

fn main() {
    let v = kernel_models().unwrap();
    for (name, m) in &v {
        let d = &m.dynamics;
        let n = m.dof();
        let q: Vec<f64> = (0..n)
            .map(|i| if i < 2 { 0.4 + 0.1 * i as f64 } else { 1e-4 })
            .collect();
        let qd: Vec<f64> = (0..n).map(|i| 0.5 - 0.05 * i as f64).collect();
        // One kernel keeps its first compile (fewer Jacobians than the recompile needs), the
        // other is compiled again at once.
        let fast = Arc::new(Kernel::new(d).unwrap());
        fast.compile_derivatives().unwrap();
        let thorough = Arc::new(Kernel::new(d).unwrap());
        thorough.compile_derivatives().unwrap();
        thorough.compile_derivatives_thoroughly().unwrap();
        let compile_ms = |k: &Kernel| 1e3 * k.info().derivatives.unwrap().compile_s;
        let (mut wf, mut wt) = (d.workspace(), d.workspace());
        d.attach_kernel(&mut wf, fast.clone()).unwrap();
        d.attach_kernel(&mut wt, thorough.clone()).unwrap();
        let mut jac = DMatrix::zeros(2 * n, 2 * n);
        let calls = 2_500;
        let mut time = |ws: &mut _| {
            let start = Instant::now();
            for _ in 0..calls {
                d.state_jacobian(&q, &qd, [1.0, 0.5], ws, &mut jac).unwrap();
            }
            1e6 * start.elapsed().as_secs_f64() / calls as f64
        };
        let (mut tf, mut tt) = (Vec::new(), Vec::new());
        for _ in 0..5 {
            tf.push(time(&mut wf));
            tt.push(time(&mut wt));
        }
        assert!(!fast.info().derivatives_thorough && thorough.info().derivatives_thorough);
        let median = |t: &mut Vec<f64>| {
            t.sort_by(f64::total_cmp);
            t[t.len() / 2]
        };
        let (f, t) = (median(&mut tf), median(&mut tt));
        let (cf, ct) = (compile_ms(&fast), compile_ms(&thorough));
        println!(
            "{name}: compile {cf:.1} / {ct:.1} ms, per Jacobian (median of 5 rounds) {f:.2} / \
             {t:.2} us ({:.2} x), break-even {:.0} Jacobians",
            t / f,
            1e3 * (ct - cf) / (f - t)
        );
    }
}
