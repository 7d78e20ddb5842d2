//! The O(n) inverse dynamics and the state Jacobian built on it, against the mass-matrix
//! route: `r(q, qdot, qddot) = M qddot + h` for arbitrary accelerations, `r = Q` at the
//! accelerations of the forward dynamics, and the two exact Jacobians equal to round-off.

// Index loops mirror the sums of the equations being checked.
#![allow(clippy::needless_range_loop)]

mod common;
use common::rng::Rng;

use flexarm_core::benchmark::fall::fall_model;
use flexarm_core::model::arm::ArmModel;
use flexarm_core::model::inverse_dynamics::inverse_dynamics;
use flexarm_core::model::mass_bias::Terms;
use flexarm_core::model::spec::{ModelKind, ModelSpec};
use flexarm_core::modes::ModeFamily;
use flexarm_core::params::presets;
use nalgebra::DMatrix;

fn models() -> Vec<ArmModel> {
    let mut v = vec![fall_model().unwrap().0];
    let p = presets::thesis();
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
    v
}

#[test]
fn inverse_dynamics_is_m_qdd_plus_h_and_inverts_the_forward_dynamics() {
    let mut rng = Rng(11);
    let (mut worst_id, mut worst_inv) = (0.0_f64, 0.0_f64);
    for m in models() {
        let d = &m.dynamics;
        let n = m.dof();
        let mut ws = d.workspace();
        let mut t = Terms::<f64>::new(n);
        let mut r = vec![0.0; n];
        let mut h = nalgebra::DVector::zeros(n);
        for _ in 0..4 {
            let (q, qd, a) = (
                rng.vec(n, 3.1, 0.03),
                rng.vec(n, 2.0, 0.5),
                rng.vec(n, 5.0, 50.0),
            );
            let g = &d.geometry;
            inverse_dynamics(
                g, &d.mass, &d.elastic, d.gravity, &q, &qd, &a, &mut t, &mut r,
            );
            d.terms(&q, &qd, &mut ws.terms);
            ws.terms.bias_into(&mut h);
            for i in 0..n {
                let mut expect = h[i];
                let mut scale = 1.0 + h[i].abs();
                for k in 0..n {
                    expect += ws.terms.mass[(i, k)] * a[k];
                    scale += (ws.terms.mass[(i, k)] * a[k]).abs();
                }
                worst_id = worst_id.max((r[i] - expect).abs() / scale);
            }
            let tau = [4.0 * rng.next(), 2.0 * rng.next()];
            let mut qdd = vec![0.0; n];
            d.forward(&q, &qd, tau, &mut ws, &mut qdd).unwrap();
            inverse_dynamics(
                g, &d.mass, &d.elastic, d.gravity, &q, &qd, &qdd, &mut t, &mut r,
            );
            let scale = 1.0
                + r.iter()
                    .chain(&h.as_slice()[..n])
                    .fold(0.0_f64, |a, v| a.max(v.abs()));
            for i in 0..n {
                let q_i = if i < 2 { tau[i] } else { 0.0 };
                worst_inv = worst_inv.max((r[i] - q_i).abs() / scale);
            }
        }
    }
    println!("r - (M a + h): {worst_id:e}; r(qdd(tau)) - Q: {worst_inv:e}");
    assert!(worst_id < 1e-13, "{worst_id:e}");
    assert!(worst_inv < 1e-12, "{worst_inv:e}");
}

#[test]
fn fast_state_jacobian_equals_the_mass_matrix_route() {
    let mut rng = Rng(5);
    let mut worst = 0.0_f64;
    for m in models() {
        let d = &m.dynamics;
        let n = m.dof();
        let mut ws = d.workspace();
        let (mut fast, mut slow) = (DMatrix::zeros(2 * n, 2 * n), DMatrix::zeros(2 * n, 2 * n));
        for _ in 0..2 {
            let (q, qd) = (rng.vec(n, 3.1, 0.03), rng.vec(n, 2.0, 0.5));
            let tau = [3.0 * rng.next(), -rng.next()];
            d.state_jacobian(&q, &qd, tau, &mut ws, &mut fast).unwrap();
            d.state_jacobian_from_mass(&q, &qd, tau, &mut ws, &mut slow)
                .unwrap();
            for c in 0..2 * n {
                let scale = 1.0 + slow.column(c).amax();
                for r in 0..2 * n {
                    worst = worst.max((fast[(r, c)] - slow[(r, c)]).abs() / scale);
                }
            }
        }
    }
    println!("fast vs mass-matrix Jacobian: worst relative difference {worst:e}");
    // M^-1 times stiff elastic forces: round-off grows with the condition number of M.
    assert!(worst < 1e-9, "{worst:e}");
}
