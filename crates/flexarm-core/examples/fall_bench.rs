//! The fall benchmark (`scenarios/fall.toml`) with every method at the two tolerances of
//! the comparison (rtol 1e-6 / atol 1e-9 and rtol 1e-10 / atol 1e-12), against a tight
//! reference run. Prints, per run: wall time (median of `REPEATS` runs), steps, RHS and
//! Jacobian evaluations, the largest joint-angle error (rad) and the largest tip-deflection
//! error relative to the largest tip deflection of the reference.
//! `cargo run --release -p flexarm-core --example fall_bench [-- METHOD...]` (METHOD a
//! method's name or `auto`, whose wall time includes its probe; default: every method).
use flexarm_core::benchmark::fall::{fall_model, fall_options};
use flexarm_core::control::Passive;
use flexarm_core::integrate::Method;
use flexarm_core::sim::{run_kernel, simulate, MethodChoice, SimResult};

const REPEATS: usize = 5;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let methods: Vec<MethodChoice> = if args.is_empty() {
        Method::ALL
            .iter()
            .map(|&m| MethodChoice::Fixed(m))
            .collect()
    } else {
        args.iter().map(|a| a.parse().unwrap()).collect()
    };
    let (model, init) = fall_model().unwrap();
    // The times are those of the compiled kernel, derivatives included, as the compiled
    // peer's exclude its code generation: a single run compiles the derivatives only after
    // the Jacobians that pay for them (`model::kernel`).
    if let Some(k) = run_kernel(&model) {
        k.compile_derivatives().expect("the derivatives compile");
    }
    let run = |m: MethodChoice, rtol: f64, atol: f64| -> SimResult {
        let opts = fall_options(m, rtol, atol);
        simulate(&model, &Passive, &init, &opts).unwrap()
    };
    let reference = run(MethodChoice::Fixed(Method::Tsit45), 1e-13, 1e-15);
    assert!(reference.status.is_complete());
    let w_scale = reference.samples.iter().fold(0.0_f64, |a, s| {
        a.max(s.w_tip[0].abs()).max(s.w_tip[1].abs())
    });
    println!(
        "reference rk rtol 1e-13: {} (largest tip deflection {w_scale:.3e} m)",
        reference.stats.counts_line()
    );
    for (rtol, atol) in [(1e-6, 1e-9), (1e-10, 1e-12)] {
        for &m in &methods {
            let mut walls = Vec::new();
            let mut last = None;
            for _ in 0..REPEATS {
                let r = run(m, rtol, atol);
                walls.push(r.stats.wall_time_s);
                last = Some(r);
                if walls[0] > 3.0 {
                    break;
                }
            }
            walls.sort_by(f64::total_cmp);
            let r = last.unwrap();
            let (mut e_theta, mut e_w) = (0.0_f64, 0.0_f64);
            for (s, s_ref) in r.samples.iter().zip(&reference.samples) {
                for i in 0..2 {
                    e_theta = e_theta.max((s.theta[i] - s_ref.theta[i]).abs());
                    e_w = e_w.max((s.w_tip[i] - s_ref.w_tip[i]).abs() / w_scale);
                }
            }
            let name = match m {
                MethodChoice::Auto => format!("auto->{}", r.method),
                MethodChoice::Fixed(m) => m.to_string(),
            };
            println!(
                "rtol {rtol:.0e} {name:13} wall {:8.2} ms  steps {:7} rhs {:8} jac {:6}  theta err {e_theta:.2e} rad  tip err {:.2e} %{}",
                walls[walls.len() / 2] * 1e3,
                r.stats.steps,
                r.stats.rhs_evals,
                r.stats.jacobian_evals,
                e_w * 100.0,
                if r.status.is_complete() { "" } else { "  (FAILED)" }
            );
        }
    }
}
