//! Whole runs in process: the 2-s passive fall of TFTFEL (1 mode per field,
//! eccentric 1 kg payload, rtol 1e-6) from the horizontal and from 15/15 deg
//! (the current default job), with every method and with `auto`.
//!
//! Run with `cargo bench -p flexarm-core --bench runs`; the step and
//! evaluation counts are printed once per configuration.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use flexarm_core::integrate::{Method, SolverOptions};
use flexarm_core::model::arm::ArmModel;
use flexarm_core::model::spec::{ModelKind, ModelSpec};
use flexarm_core::params::presets;
use flexarm_core::sim::{initial_state, simulate, InitialFlex, MethodChoice, Passive, SimOptions};

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("run");
    g.sample_size(10);
    for (name, joints) in [
        ("fall_horizontal", [0.0, 0.0]),
        ("release_15_15", [0.2618, 0.2618]),
    ] {
        let model = ArmModel::new(
            &presets::thesis(),
            &ModelSpec::new(ModelKind::Tftfel),
            joints,
        )
        .unwrap();
        let init = initial_state(&model, &InitialFlex::Static, [0.0; 2]).unwrap();
        let choices = [
            MethodChoice::Auto,
            MethodChoice::Fixed(Method::Bdf),
            MethodChoice::Fixed(Method::Esdirk34),
            MethodChoice::Fixed(Method::TrBdf2),
            MethodChoice::Fixed(Method::Tsit45),
        ];
        for choice in choices {
            let opts = SimOptions {
                end_time: 2.0,
                output_dt: 0.002,
                method: choice,
                solver: SolverOptions::with_tolerances(1e-6, 1e-8),
            };
            let r = simulate(&model, &Passive, &init, &opts).unwrap();
            let label = match choice {
                MethodChoice::Auto => format!("auto({})", r.method),
                MethodChoice::Fixed(m) => m.to_string(),
            };
            println!(
                "{name} {label}: {} wall {:.1} ms",
                r.stats.counts_line(),
                r.stats.wall_time_s * 1e3
            );
            g.bench_function(BenchmarkId::new(name, &label), |b| {
                b.iter(|| simulate(&model, &Passive, &init, &opts).unwrap())
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
