//! Cost comparison of the methods on arm-like oscillatory problems (run with
//! `cargo test --release measure -- --ignored --nocapture`; prints, asserts nothing).

use super::problems::{linspace, Oscillator, TwoModes};
use crate::integrate::{integrate, Method, OdeSystem, SolverOptions};

fn table(label: &str, sys: &dyn OdeSystem, x0: &[f64], t_end: f64, rtol: f64) {
    for m in Method::ALL {
        let opts = SolverOptions::with_tolerances(rtol, rtol * 1e-2);
        let s = integrate(sys, m, x0, &linspace(0.0, t_end, 101), &opts).unwrap();
        println!(
            "{label:34} rtol {rtol:.0e} {m:9} {:>9.3} ms  {}",
            s.stats.wall_time_s * 1e3,
            s.stats.counts_line()
        );
    }
}

#[test]
#[ignore]
fn measure() {
    let osc = Oscillator {
        w: 1000.0,
        zeta: 0.01,
    };
    for rtol in [1e-4, 1e-6] {
        table(
            "oscillator w=1000 zeta=0.01, 0.1 s",
            &osc,
            &[1.0, 0.0],
            0.1,
            rtol,
        );
    }
    let tm = TwoModes {
        w_slow: 1.0,
        w_fast: 1000.0,
        zeta: 0.01,
    };
    for rtol in [1e-4, 1e-6] {
        table(
            "2 modes quasi-static, 10 s",
            &tm,
            &[1.0, 0.01, 0.0, 0.0],
            10.0,
            rtol,
        );
        table(
            "2 modes fast mode excited, 10 s",
            &tm,
            &[1.0, 0.02, 0.0, 0.0],
            10.0,
            rtol,
        );
    }
}
