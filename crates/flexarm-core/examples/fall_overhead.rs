//! The integration loop's own cost on the fall (`scenarios/fall.toml`): for each method, the
//! wall time of a bare run (`integrate_with` and an observer that does nothing) minus its
//! RHS count times the RHS time and its Jacobian count times the Jacobian time, both timed
//! here in the same process on the states of the run; per accepted step. The observer's cost
//! per output sample is the whole `simulate` minus the bare run. Medians of `REPEATS`.
//! `cargo run --release -p flexarm-core --example fall_overhead [-- RTOL ATOL]`
use std::hint::black_box;
use std::ops::ControlFlow;
use std::time::Instant;

use flexarm_core::benchmark::fall::{fall_model, fall_options};
use flexarm_core::control::Passive;
use flexarm_core::integrate::{integrate_with, Method, OdeSystem};
use flexarm_core::sim::{simulate, ArmSystem, MethodChoice, SimOptions};
use nalgebra::DMatrix;

const REPEATS: usize = 7;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("RTOL ATOL"))
        .collect();
    let (rtol, atol) = match args[..] {
        [r, a] => (r, a),
        _ => (1e-6, 1e-9),
    };
    let (model, init) = fall_model().unwrap();
    let system = ArmSystem::new(&model.dynamics, &Passive);
    let x0: Vec<f64> = init.q.iter().chain(&init.qd).copied().collect();
    let opts = fall_options(MethodChoice::Auto, rtol, atol);
    let t_out = opts.output_times();

    // RHS and Jacobian time on the states of a run (every output sample)
    let mut states = Vec::new();
    integrate_with(
        &system,
        Method::Tsit45,
        &x0,
        &t_out,
        &opts.solver,
        |_, x| {
            states.push(x.to_vec());
            ControlFlow::Continue(())
        },
    )
    .unwrap();
    let dim = x0.len();
    let mut dx = vec![0.0; dim];
    let mut jac = DMatrix::zeros(dim, dim);
    let time_per = |f: &mut dyn FnMut(&[f64])| {
        median(
            (0..REPEATS)
                .map(|_| {
                    let t = Instant::now();
                    for x in &states {
                        f(black_box(x));
                    }
                    t.elapsed().as_secs_f64() / states.len() as f64
                })
                .collect(),
        )
    };
    let t_rhs = time_per(&mut |x| system.rhs(0.0, x, &mut dx));
    let t_jac = time_per(&mut |x| system.jacobian(0.0, x, &mut jac));
    println!(
        "fall, rtol {rtol:.0e}, atol {atol:.0e}: RHS {:.3} us, Jacobian {:.2} us ({} states)",
        t_rhs * 1e6,
        t_jac * 1e6,
        states.len()
    );
    println!(
        "{:9} {:>9} {:>8} {:>8} {:>6} {:>10} {:>9} {:>12} {:>12}",
        "method",
        "bare ms",
        "steps",
        "RHS",
        "jac",
        "loop us/st",
        "RHS share",
        "sim ms",
        "obs us/smp"
    );
    for m in [Method::Tsit45, Method::Vern8, Method::Bdf, Method::Esdirk34] {
        let mut stats = None;
        let bare = median(
            (0..REPEATS)
                .map(|_| {
                    let t = Instant::now();
                    let r = integrate_with(&system, m, &x0, &t_out, &opts.solver, |_, x| {
                        black_box(x);
                        ControlFlow::Continue(())
                    })
                    .unwrap();
                    let w = t.elapsed().as_secs_f64();
                    stats = Some(r.stats);
                    w
                })
                .collect(),
        );
        let s = stats.unwrap();
        let sim = median(
            (0..REPEATS)
                .map(|_| {
                    let o = SimOptions {
                        method: MethodChoice::Fixed(m),
                        ..opts.clone()
                    };
                    let t = Instant::now();
                    simulate(&model, &Passive, &init, &o).unwrap();
                    t.elapsed().as_secs_f64()
                })
                .collect(),
        );
        let physics = s.rhs_evals as f64 * t_rhs + s.jacobian_evals as f64 * t_jac;
        println!(
            "{:9} {:9.2} {:8} {:8} {:6} {:10.2} {:8.0}% {:12.2} {:12.2}",
            m.name(),
            bare * 1e3,
            s.steps,
            s.rhs_evals,
            s.jacobian_evals,
            (bare - physics) / s.steps as f64 * 1e6,
            physics / bare * 100.0,
            sim * 1e3,
            (sim - bare) / t_out.len() as f64 * 1e6
        );
    }
}
