//! The default job's integration time split into its parts: the benchmark set's eccentric
//! 1 kg move (the default job's simulation) run cold (the kernel traced and compiled on
//! first use, `auto`'s probe), then warm with `auto` and with each candidate method alone.
//! Prints wall times (ms) and the counts. Run it in a fresh process: the kernel cache is
//! process-wide. Another case of the set by its name: `-- "move, centred 1 kg"`.
//! `cargo run --release -p flexarm-core --example default_job_parts [-- CASE]`
use std::time::Instant;

use flexarm_core::benchmark::cases::cases;
use flexarm_core::model::Kernel;
use flexarm_core::sim::{simulate, MethodChoice, SimOptions, AUTO_CANDIDATES};

fn main() {
    let name = std::env::args()
        .nth(1)
        .unwrap_or("move, eccentric 1 kg".to_string());
    let c = cases(false)
        .into_iter()
        .find(|c| c.name == name)
        .expect("a case of the benchmark set");
    let run = |method: MethodChoice| {
        let opts = SimOptions {
            method,
            ..c.options.clone()
        };
        let start = Instant::now();
        let r = simulate(&c.model, c.controller.as_ref(), &c.init, &opts).expect("valid options");
        let ms = 1e3 * start.elapsed().as_secs_f64();
        println!(
            "{:>12} -> {:<8} {ms:7.2} ms (wall_time_s {:.2} ms)  {}",
            format!("{method:?}"),
            r.method.to_string(),
            1e3 * r.stats.wall_time_s,
            r.stats.counts_line()
        );
    };
    print!("cold ");
    run(MethodChoice::Auto);
    let k = Kernel::shared(&c.model.dynamics).expect("kernel");
    let i = k.info();
    println!(
        "kernel: terms trace {:.2} + compile {:.2} ms; derivatives {}",
        1e3 * i.terms.trace_s,
        1e3 * i.terms.compile_s,
        i.derivatives
            .map_or("not compiled".to_string(), |d| format!(
                "trace {:.2} + compile {:.2} ms",
                1e3 * d.trace_s,
                1e3 * d.compile_s
            ))
    );
    for _ in 0..3 {
        print!("warm ");
        run(MethodChoice::Auto);
    }
    for &m in &AUTO_CANDIDATES {
        print!("warm ");
        run(MethodChoice::Fixed(m));
    }
}
