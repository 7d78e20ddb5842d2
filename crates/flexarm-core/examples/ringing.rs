#![allow(clippy::needless_range_loop)]
//! Which structural modes ring in the thesis's controlled move, centred against eccentric
//! payloads: the states of a tight run are projected on the modes of the locked-joint
//! linearization at the goal, and for each mode the RMS of its modal rate over the hold
//! (1.2 s to the end, after the move) is printed with its frequency, next to the steps
//! ESDIRK34 needs at rtol 1e-6.
//! `cargo run --release -p flexarm-core --example ringing`
use flexarm_core::benchmark::cases::cases;
use flexarm_core::integrate::{Method, SolverOptions};
use flexarm_core::sim::{simulate, MethodChoice, SimOptions};

fn main() {
    for c in cases(false) {
        if !c.name.starts_with("move, centred") && !c.name.starts_with("move, eccentric") {
            continue;
        }
        let n = c.model.dof();
        let run = |m: Method, rtol: f64, atol: f64| {
            let opts = SimOptions {
                method: MethodChoice::Fixed(m),
                solver: SolverOptions::with_tolerances(rtol, atol),
                ..c.options.clone()
            };
            simulate(&c.model, c.controller.as_ref(), &c.init, &opts).unwrap()
        };
        let cost = run(Method::Esdirk34, 1e-6, 1e-8);
        let tight = run(Method::Vern8, 1e-10, 1e-12);
        let last = tight.states.last().unwrap();
        let lin = c.model.dynamics.linearize_locked(&last[..n]).unwrap();
        // modal rates: etadot = V^T M_ee qdot_e (V is M-normalized)
        let proj = lin.vectors.transpose() * &lin.mass;
        let names = c.model.coordinate_names();
        let mut sum = vec![0.0; n - 2];
        let mut count = 0.0;
        for (s, x) in tight.samples.iter().zip(&tight.states) {
            if s.t < 1.2 {
                continue;
            }
            let ed = nalgebra::DVector::from_column_slice(&x[n + 2..]);
            let eta = &proj * ed;
            for (k, v) in eta.iter().enumerate() {
                sum[k] += v * v;
            }
            count += 1.0;
        }
        println!(
            "{}: esdirk34 rtol 1e-6 {} steps, {} RHS",
            c.name, cost.stats.steps, cost.stats.rhs_evals
        );
        for k in 0..n - 2 {
            let col = lin.vectors.column(k);
            let (imax, _) =
                col.iter().enumerate().fold(
                    (0, 0.0),
                    |a, (i, v)| if v.abs() > a.1 { (i, v.abs()) } else { a },
                );
            println!(
                "  mode {k}: omega {:8.1} rad/s, mostly {:6}, RMS modal rate over the hold {:.3e} (kg^1/2 m/s)",
                lin.omega[k],
                names[imax + 2],
                (sum[k] / count).sqrt()
            );
        }
    }
}
