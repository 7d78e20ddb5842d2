//! Forward dynamics and the state Jacobian for every model with 1 and 3 modes per field: the
//! generic code (`forward_dynamics`, `state_jacobian`, `state_jacobian_from_mass`), and the
//! model's compiled kernel as the simulation attaches it (`forward_dynamics_compiled`,
//! `state_jacobian_compiled`; the derivatives compiled thoroughly, as they serve after
//! `model::kernel::JACOBIANS_BEFORE_RECOMPILE` Jacobians of a model).
//!
//! Run with `cargo bench -p flexarm-core --bench dynamics`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use flexarm_core::model::arm::ArmModel;
use flexarm_core::model::spec::{ModelKind, ModelSpec};
use flexarm_core::model::{Kernel, Workspace};
use flexarm_core::params::presets;
use nalgebra::DMatrix;
use std::hint::black_box;
use std::sync::Arc;

fn state(m: &ArmModel) -> (Vec<f64>, Vec<f64>) {
    let n = m.dof();
    let q: Vec<f64> = (0..n)
        .map(|i| if i < 2 { 0.4 + 0.1 * i as f64 } else { 1e-4 })
        .collect();
    let qd: Vec<f64> = (0..n).map(|i| 0.5 - 0.05 * i as f64).collect();
    (q, qd)
}

/// Every model with 1 and 3 modes per field (RR has no modes to vary).
fn models() -> Vec<(String, ArmModel)> {
    let p = presets::thesis();
    let mut v = Vec::new();
    for kind in ModelKind::ALL {
        for modes in [1, 3] {
            if kind == ModelKind::Rr && modes == 3 {
                continue;
            }
            let m =
                ArmModel::new(&p, &ModelSpec::new(kind).with_modes(modes), [0.26, 0.26]).unwrap();
            v.push((format!("{}/{modes}", kind.name()), m));
        }
    }
    v
}

/// A workspace of `m`, with its compiled kernel attached when `compiled`.
fn workspace(m: &ArmModel, compiled: bool) -> Workspace {
    let mut ws = m.dynamics.workspace();
    if compiled {
        let kernel = Kernel::new(&m.dynamics).unwrap();
        kernel.compile_derivatives().unwrap();
        kernel.compile_derivatives_thoroughly().unwrap();
        m.dynamics.attach_kernel(&mut ws, Arc::new(kernel)).unwrap();
    }
    ws
}

fn bench(c: &mut Criterion) {
    let models = models();
    for (group, compiled) in [
        ("forward_dynamics", false),
        ("forward_dynamics_compiled", true),
    ] {
        let mut fwd = c.benchmark_group(group);
        for (name, m) in &models {
            let (q, qd) = state(m);
            let mut ws = workspace(m, compiled);
            let mut qdd = vec![0.0; m.dof()];
            fwd.bench_function(BenchmarkId::from_parameter(name), |b| {
                b.iter(|| {
                    m.dynamics
                        .forward(black_box(&q), black_box(&qd), [1.0, 0.5], &mut ws, &mut qdd)
                        .unwrap()
                })
            });
        }
        fwd.finish();
    }
    for (group, compiled) in [("state_jacobian", false), ("state_jacobian_compiled", true)] {
        let mut jac = c.benchmark_group(group);
        for (name, m) in &models {
            let (q, qd) = state(m);
            let mut ws = workspace(m, compiled);
            let mut j = DMatrix::zeros(2 * m.dof(), 2 * m.dof());
            jac.bench_function(BenchmarkId::from_parameter(name), |b| {
                b.iter(|| {
                    m.dynamics
                        .state_jacobian(black_box(&q), black_box(&qd), [1.0, 0.5], &mut ws, &mut j)
                        .unwrap()
                })
            });
        }
        jac.finish();
    }
    let mut jac = c.benchmark_group("state_jacobian_from_mass");
    for (name, m) in &models {
        let (q, qd) = state(m);
        let mut ws = m.dynamics.workspace();
        let mut j = DMatrix::zeros(2 * m.dof(), 2 * m.dof());
        jac.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter(|| {
                m.dynamics
                    .state_jacobian_from_mass(
                        black_box(&q),
                        black_box(&qd),
                        [1.0, 0.5],
                        &mut ws,
                        &mut j,
                    )
                    .unwrap()
            })
        });
    }
    jac.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(std::time::Duration::from_millis(300)).measurement_time(std::time::Duration::from_secs(1));
    targets = bench
}
criterion_main!(benches);
