//! Whole runs in process: the fall benchmark (`scenarios/fall.toml`) at rtol 1e-6 / atol
//! 1e-9 and 1e-10 / 1e-12, and the 2-s passive fall of the thesis arm (TFTFEL, 1 mode per
//! field, eccentric 1 kg payload, rtol 1e-6) from the horizontal and from 15/15 deg, with
//! every method and with `auto`.
//!
//! Run with `cargo bench -p flexarm-core --bench runs`; the step and
//! evaluation counts are printed once per configuration.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use flexarm_core::benchmark::fall::fall_model;
use flexarm_core::control::Passive;
use flexarm_core::integrate::{Method, SolverOptions};
use flexarm_core::model::arm::ArmModel;
use flexarm_core::model::spec::{ModelKind, ModelSpec};
use flexarm_core::params::presets;
use flexarm_core::sim::{initial_state, simulate, InitialFlex, MethodChoice, SimOptions};

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("run");
    g.sample_size(10);
    let thesis = |joints: [f64; 2]| {
        let model = ArmModel::new(
            &presets::thesis(),
            &ModelSpec::new(ModelKind::Tftfel),
            joints,
        )
        .unwrap();
        let init = initial_state(&model, &InitialFlex::Static, [0.0; 2]).unwrap();
        (model, init)
    };
    let fall = fall_model().unwrap();
    for (name, (model, init), rtol, atol) in [
        ("fall_1e-6", fall.clone(), 1e-6, 1e-9),
        ("fall_1e-10", fall, 1e-10, 1e-12),
        ("thesis_fall_horizontal", thesis([0.0, 0.0]), 1e-6, 1e-8),
        ("thesis_release_15_15", thesis([0.2618, 0.2618]), 1e-6, 1e-8),
    ] {
        let choices = std::iter::once(MethodChoice::Auto)
            .chain(Method::ALL.into_iter().map(MethodChoice::Fixed))
            // the L-stable one-step methods need minutes at rtol 1e-10 on the fall
            .filter(|c| {
                rtol >= 1e-6
                    || !matches!(
                        c,
                        MethodChoice::Fixed(Method::Esdirk34 | Method::TrBdf2 | Method::Radau5)
                    )
            });
        for choice in choices {
            let opts = SimOptions {
                end_time: 2.0,
                output_dt: 0.002,
                method: choice,
                solver: SolverOptions {
                    max_steps: 2_000_000,
                    ..SolverOptions::with_tolerances(rtol, atol)
                },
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
