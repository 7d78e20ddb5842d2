//! Runs the fall (`scenarios/fall.toml`) `REPEATS` times with one method, for profiling
//! (`perf record --call-graph dwarf target/release/examples/fall_run METHOD`).
//! `cargo run --release -p flexarm-core --example fall_run -- METHOD [RTOL ATOL REPEATS]`
use flexarm_core::benchmark::fall::{fall_model, fall_options};
use flexarm_core::control::Passive;
use flexarm_core::sim::{simulate, MethodChoice};

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let method: MethodChoice = a.first().map_or("auto", String::as_str).parse().unwrap();
    let num = |i: usize, d: f64| a.get(i).map_or(d, |s| s.parse().unwrap());
    let (rtol, atol, repeats) = (num(1, 1e-6), num(2, 1e-9), num(3, 5.0) as usize);
    let (model, init) = fall_model().unwrap();
    let opts = fall_options(method, rtol, atol);
    for _ in 0..repeats {
        let r = simulate(&model, &Passive, &init, &opts).unwrap();
        println!(
            "{}: {:.2} ms {}",
            r.method,
            r.stats.wall_time_s * 1e3,
            r.stats.counts_line()
        );
    }
}
