//! Invariants of every model built from the thesis presets: a symmetric
//! positive-definite mass matrix, AD derivatives equal to finite differences,
//! instantaneous power balance, and independence of the modal normalization
//! and quadrature order.

// Index loops mirror the sums of the equations being checked.
#![allow(clippy::needless_range_loop)]

mod common;
use common::rng::Rng;

use flexarm_core::model::arm::ArmModel;
use flexarm_core::model::mass_bias::Terms;
use flexarm_core::model::spec::{ModelKind, ModelSpec};
use flexarm_core::modes::{ModeFamily, DEFAULT_QUADRATURE_NODES};
use flexarm_core::params::presets;
use nalgebra::{DMatrix, SymmetricEigen};
use num_dual::Dual64;

/// A state with joint angles up to +-pi, deflections up to 3 cm, twists up to 0.05 rad.
fn state(rng: &mut Rng, m: &ArmModel) -> (Vec<f64>, Vec<f64>) {
    let n = m.dof();
    let lay = m.dynamics.geometry.layout;
    let q = (0..n)
        .map(|i| {
            let s = if i < 2 {
                3.1
            } else if i < 2 + lay.torsion[0] + lay.torsion[1] {
                0.05
            } else {
                0.03
            };
            s * rng.next()
        })
        .collect();
    let qd = (0..n).map(|_| 2.0 * rng.next()).collect();
    (q, qd)
}

fn models() -> Vec<ArmModel> {
    let mut v = Vec::new();
    for preset in ["thesis", "thesis-original"] {
        let p = presets::by_name(preset).unwrap();
        for kind in ModelKind::ALL {
            for modes in 1..=3 {
                for family in [ModeFamily::ClampedFree, ModeFamily::ClampedLoaded] {
                    let spec = ModelSpec::new(kind)
                        .with_modes(modes)
                        .with_family(family)
                        .with_damping(0.02);
                    v.push(ArmModel::new(&p, &spec, [0.26, 0.26]).unwrap());
                }
            }
        }
    }
    // geometric stiffening on the models that bend
    for preset in ["thesis", "thesis-original"] {
        let p = presets::by_name(preset).unwrap();
        for kind in [ModelKind::Ttfel, ModelKind::Tftfel] {
            for modes in 1..=3 {
                for family in [ModeFamily::ClampedFree, ModeFamily::ClampedLoaded] {
                    let spec = ModelSpec::new(kind)
                        .with_modes(modes)
                        .with_family(family)
                        .with_damping(0.02)
                        .with_stiffening(true);
                    v.push(ArmModel::new(&p, &spec, [0.26, 0.26]).unwrap());
                }
            }
        }
    }
    v
}

#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    let mut rng = Rng(17);
    let mut worst_ratio = f64::INFINITY;
    for m in models() {
        let mut t = Terms::<f64>::new(m.dof());
        for _ in 0..10 {
            let (q, qd) = state(&mut rng, &m);
            m.dynamics.terms(&q, &qd, &mut t);
            let asym = (&t.mass - t.mass.transpose()).amax();
            assert!(asym == 0.0, "asymmetry {asym}");
            let eig = SymmetricEigen::new(t.mass.clone()).eigenvalues;
            let (lo, hi) = (eig.min(), eig.max());
            assert!(
                lo > 0.0,
                "{} x{}: eigenvalue {lo}",
                m.spec.kind,
                m.spec.bending_modes
            );
            worst_ratio = worst_ratio.min(lo / hi);
        }
    }
    println!("smallest eigenvalue ratio of M over all models and states: {worst_ratio:e}");
}

/// Fourth-order central difference of f at x along coordinate i with step h.
fn central(f: &mut dyn FnMut(&[f64]) -> f64, x: &[f64], i: usize, h: f64) -> f64 {
    let mut at = |s: f64| {
        let mut y = x.to_vec();
        y[i] += s;
        f(&y)
    };
    (-at(2.0 * h) + 8.0 * at(h) - 8.0 * at(-h) + at(-2.0 * h)) / (12.0 * h)
}

/// Step for component i of x = [q, qdot] (n coordinates): elastic coordinates 1e-7,
/// angles and all rates 1e-4 (forces are quadratic in the rates, so a large step is exact).
fn step(i: usize, n: usize) -> f64 {
    if (2..n).contains(&i) {
        1e-7
    } else {
        1e-4
    }
}

#[test]
fn ad_derivatives_match_central_differences() {
    let mut rng = Rng(99);
    let mut worst = 0.0_f64;
    // The stiffened models' state Jacobian is checked by two independent AD routes in
    // tests/stiffening.rs (7e-13): their foreshortening terms (H_jk up to ~100 /m on the
    // short links) push these finite differences to 1e-6 of round-off.
    let plain = models()
        .into_iter()
        .filter(|m| !m.spec.geometric_stiffening);
    for m in plain.step_by(3) {
        let before = worst;
        let n = m.dof();
        let d = &m.dynamics;
        let mut ws = d.workspace();
        // Elastic coordinates near their static size (tens of micrometres): far
        // from equilibrium the elastic accelerations reach 1e7 and finite
        // differences drown in round-off.
        let (mut q, mut qd) = state(&mut rng, &m);
        for i in 2..n {
            q[i] *= 1e-3;
            qd[i] *= 1e-3;
        }
        // Potential gradient (gravity + elastic forces) and momentum M qdot.
        d.terms(&q, &qd, &mut ws.terms);
        let grad: Vec<f64> = (0..n)
            .map(|i| ws.terms.gravity[i] + ws.terms.elastic[i])
            .collect();
        let momentum: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|k| ws.terms.mass[(i, k)] * qd[k]).sum())
            .collect();
        let mut ws2 = d.workspace();
        for i in 0..n {
            let mut v = |x: &[f64]| {
                let e = d.energy(x, &vec![0.0; n], &mut ws2);
                e.gravity + e.elastic
            };
            let fd = central(&mut v, &q, i, step(i, n));
            worst = worst.max((fd - grad[i]).abs() / (1.0 + grad[i].abs()));
            let mut t = |x: &[f64]| d.energy(&q, x, &mut ws2).kinetic;
            let fd = central(&mut t, &qd, i, step(n + i, n));
            worst = worst.max((fd - momentum[i]).abs() / (1.0 + momentum[i].abs()));
        }
        // State Jacobian against differences of forward dynamics.
        let mut jac = DMatrix::zeros(2 * n, 2 * n);
        let tau = [3.0, -1.0];
        d.state_jacobian(&q, &qd, tau, &mut ws, &mut jac).unwrap();
        let x: Vec<f64> = q.iter().chain(&qd).copied().collect();
        for r in 0..n {
            for col in 0..2 * n {
                let mut f = |x: &[f64]| {
                    let mut qdd = vec![0.0; n];
                    d.forward(&x[..n], &x[n..], tau, &mut ws2, &mut qdd)
                        .unwrap();
                    qdd[r]
                };
                let fd = central(&mut f, &x, col, step(col, n));
                let scale = 1.0 + jac.column(col).amax();
                worst = worst.max((fd - jac[(n + r, col)]).abs() / scale);
            }
        }
        if worst > before {
            let s = &m.spec;
            println!(
                "{} x{} {:?} stiffening {}: worst so far {worst:e}",
                s.kind, s.bending_modes, s.mode_family, s.geometric_stiffening
            );
        }
    }
    println!("AD vs central differences: worst relative difference {worst:e}");
    // 4th-order differences reach about 3e-7 here (round-off of stiff elastic forces).
    assert!(worst < 1e-6, "worst {worst:e}");
}

#[test]
fn power_balance_holds_at_random_states() {
    let mut rng = Rng(5);
    let mut worst = 0.0_f64;
    for m in models() {
        let n = m.dof();
        let d = &m.dynamics;
        let mut ws = d.workspace();
        let mut dual = Terms::<Dual64>::new(n);
        for _ in 0..4 {
            let (q, qd) = state(&mut rng, &m);
            let tau = [5.0 * rng.next(), 2.0 * rng.next()];
            let mut qdd = vec![0.0; n];
            d.forward(&q, &qd, tau, &mut ws, &mut qdd).unwrap();
            let qs: Vec<Dual64> = (0..n).map(|i| Dual64::new(q[i], qd[i])).collect();
            let qds: Vec<Dual64> = (0..n).map(|i| Dual64::new(qd[i], qdd[i])).collect();
            let de_dt = d.total_energy(&qs, &qds, &mut dual).eps;
            let dissipation: f64 = (0..n).map(|i| d.elastic.damping[i] * qd[i] * qd[i]).sum();
            let power = tau[0] * qd[0] + tau[1] * qd[1] - dissipation;
            // Scale: the largest single power flow (kinetic, strain or gravity rate).
            let mut scale = 1.0 + power.abs() + dissipation;
            for (i, v) in qd.iter().enumerate() {
                let mq: f64 = (0..n).map(|k| ws.terms.mass[(i, k)] * qdd[k]).sum();
                scale = scale
                    .max((v * mq).abs())
                    .max((v * ws.terms.elastic[i]).abs());
            }
            worst = worst.max((de_dt - power).abs() / scale);
        }
    }
    println!("power balance: worst relative residual {worst:e}");
    assert!(worst < 1e-10, "worst {worst:e}");
}

#[test]
fn normalization_and_quadrature_order_change_no_physical_output() {
    let p = presets::thesis();
    let mut rng = Rng(31);
    for kind in [ModelKind::Tftfel, ModelKind::Ttfel] {
        let spec = ModelSpec::new(kind).with_modes(2).with_damping(0.01);
        let a = ArmModel::new(&p, &spec, [0.3, 0.2]).unwrap();
        let scale = 2.5;
        let b = ArmModel::with_quadrature(
            &p,
            &spec,
            [0.3, 0.2],
            2 * DEFAULT_QUADRATURE_NODES,
            Some(scale),
        )
        .unwrap();
        let n = a.dof();
        let (q, qd) = state(&mut rng, &a);
        let to_b = |v: &[f64]| -> Vec<f64> {
            v.iter()
                .enumerate()
                .map(|(i, x)| if i < 2 { *x } else { x / scale })
                .collect()
        };
        let (qb, qdb) = (to_b(&q), to_b(&qd));
        let (mut wa, mut wb) = (a.dynamics.workspace(), b.dynamics.workspace());
        let ea = a.dynamics.energy(&q, &qd, &mut wa).total();
        let eb = b.dynamics.energy(&qb, &qdb, &mut wb).total();
        assert!(
            (ea - eb).abs() < 1e-11 * ea.abs().max(1.0),
            "energy {ea} vs {eb}"
        );
        let oa = a.dynamics.observe(&q);
        let ob = b.dynamics.observe(&qb);
        assert!((oa.end_effector - ob.end_effector).norm() < 1e-13);
        for l in 0..2 {
            assert!((oa.tip_deflection[l] - ob.tip_deflection[l]).abs() < 1e-14);
            assert!((oa.tip_twist[l] - ob.tip_twist[l]).abs() < 1e-14);
        }
        let (mut qa, mut qbb) = (vec![0.0; n], vec![0.0; n]);
        a.dynamics
            .forward(&q, &qd, [1.0, 0.5], &mut wa, &mut qa)
            .unwrap();
        b.dynamics
            .forward(&qb, &qdb, [1.0, 0.5], &mut wb, &mut qbb)
            .unwrap();
        for i in 0..n {
            let back = if i < 2 { qbb[i] } else { qbb[i] * scale };
            assert!(
                (qa[i] - back).abs() < 1e-9 * (1.0 + qa[i].abs()),
                "qdd[{i}] {} vs {back}",
                qa[i]
            );
        }
        let la = a.dynamics.linearize_locked(&a.undeformed()).unwrap().omega;
        let lb = b.dynamics.linearize_locked(&b.undeformed()).unwrap().omega;
        for (x, y) in la.iter().zip(&lb) {
            assert!((x - y).abs() < 1e-9 * x.abs(), "omega {x} vs {y}");
        }
    }
}
