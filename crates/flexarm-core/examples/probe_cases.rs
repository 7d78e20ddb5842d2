//! The `auto` probe on every case of the benchmark set: what each candidate measured (rate
//! in simulated seconds per unit of counted work, its probe work, whether it was dropped),
//! the pick, and the probe's work and wall time against the former probe (each of `rk`,
//! `bdf`, `esdirk34` run twice from t0, to 150 and to 300 steps), timed back to back.
//! With `--whole`, also the whole `auto` run's counted work (the probe's, plus the chosen
//! method's own run unless its probe completed the run) against the cheapest candidate's
//! whole run.
//! `cargo run --release -p flexarm-core --example probe_cases [-- --quick] [-- --whole]`
use std::time::Instant;

use flexarm_core::benchmark::cases::cases;
use flexarm_core::integrate::{integrate, Method, SolverOptions};
use flexarm_core::sim::{
    auto_method_probe, auto_probe_costs, run_kernel, ArmSystem, AUTO_CANDIDATES, AUTO_PROBE_STEPS,
};

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let whole = std::env::args().any(|a| a == "--whole");
    let mut within = 0;
    let (mut old_sum, mut new_sum) = (0.0, 0.0);
    for c in cases(quick) {
        let system = ArmSystem::new(&c.model.dynamics, c.controller.as_ref())
            .with_link1_torsion(c.model.link1_torsion.as_ref())
            .with_kernel(run_kernel(&c.model));
        let x0: Vec<f64> = c.init.q.iter().chain(&c.init.qd).copied().collect();
        let costs = auto_probe_costs(c.model.dof());
        let span = [0.0, c.options.end_time];
        // the former probe: two runs per candidate
        let t = Instant::now();
        let mut old_work = 0.0;
        for m in [Method::Tsit45, Method::Bdf, Method::Esdirk34] {
            for steps in [AUTO_PROBE_STEPS, 2 * AUTO_PROBE_STEPS] {
                let o = SolverOptions {
                    max_steps: steps,
                    ..c.options.solver.clone()
                };
                c.controller.reset();
                if let Ok(s) = integrate(&system, m, &x0, &span, &o) {
                    old_work += costs.work(m, &s.stats);
                }
            }
        }
        let old_time = t.elapsed().as_secs_f64();
        c.controller.reset();
        let (pick, new_time, results) = auto_method_probe(
            &c.model,
            c.controller.as_ref(),
            &c.init,
            c.options.end_time,
            &c.options.solver,
        );
        let new_work: f64 = results.iter().map(|r| r.work).sum();
        old_sum += old_time;
        new_sum += new_time;
        println!(
            "{}: pick {pick}; probe work {new_work:.0} (former {old_work:.0}, {:.2} x), wall {:.1} ms (former {:.1} ms, {:.2} x)",
            c.name,
            new_work / old_work,
            1e3 * new_time,
            1e3 * old_time,
            new_time / old_time
        );
        for r in &results {
            println!(
                "    {:9} rate {:.3e} work {:6.0} reach {:.4} window {:?}{}",
                r.method.name(),
                r.rate.unwrap_or(f64::NAN),
                r.work,
                r.reach.unwrap_or(f64::NAN),
                r.window.map(|(w, dw)| (w, dw.round())),
                if r.over_budget { " dropped" } else { "" }
            );
        }
        if whole {
            let run = |m: Method| {
                c.controller.reset();
                let s = integrate(&system, m, &x0, &span, &c.options.solver).unwrap();
                costs.work(m, &s.stats)
            };
            let runs: Vec<(Method, f64)> = AUTO_CANDIDATES.iter().map(|&m| (m, run(m))).collect();
            let cheapest = runs.iter().map(|r| r.1).fold(f64::INFINITY, f64::min);
            let chosen = results.iter().find(|r| r.method == pick);
            let rerun = match chosen.and_then(|r| r.run_stats.as_ref()) {
                Some(_) => 0.0,
                None => runs.iter().find(|r| r.0 == pick).map_or(0.0, |r| r.1),
            };
            let ratio = (new_work + rerun) / cheapest;
            within += usize::from(ratio <= 1.3);
            println!(
                "    whole auto run {:.0} ({}), cheapest {cheapest:.0}: {ratio:.2} x; {runs:?}",
                new_work + rerun,
                if rerun == 0.0 {
                    "probe was the run"
                } else {
                    "probe + run"
                }
            );
        }
    }
    if whole {
        println!("whole auto run within 1.3 x of the cheapest candidate in {within} cases");
    }
    println!(
        "all cases: probe wall {:.1} ms against the former {:.1} ms ({:.2} x)",
        1e3 * new_sum,
        1e3 * old_sum,
        new_sum / old_sum
    );
}
