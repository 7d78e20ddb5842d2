//! Link 1's configuration-dependent torsion shapes (contract section 5, thesis
//! appendix A): at the initial theta2 they are the fixed shapes exactly, the table gives
//! the closed-form eigenvalue of `tan(lambda) = mu / lambda` at every theta2, and the
//! right-hand side that re-evaluates them allocates nothing.

mod common;
use common::alloc_count::{allocations, Counting};

use std::f64::consts::FRAC_PI_2;

use flexarm_core::control::Passive;
use flexarm_core::integrate::OdeSystem;
use flexarm_core::model::arm::ArmModel;
use flexarm_core::model::spec::{ModelKind, ModelSpec};
use flexarm_core::model::torsion_table::{TorsionShapes, TorsionTable};
use flexarm_core::modes::ModeFamily;
use flexarm_core::params::{presets, ArmParams, Payload};
use flexarm_core::sim::ArmSystem;

#[global_allocator]
static GLOBAL: Counting = Counting;

fn spec(shapes: TorsionShapes) -> ModelSpec {
    ModelSpec {
        link1_torsion_shapes: shapes,
        ..ModelSpec::new(ModelKind::Tftfel)
    }
}

/// The thesis arm with a centred payload of diagonal inertia: its tip inertia about link
/// 1's axis has a closed form in theta2.
fn arm() -> ArmParams {
    let mut p = presets::thesis();
    p.payload = Payload {
        mass: 1.0,
        offset: [0.0; 3],
        inertia: [[5e-4, 0.0, 0.0], [0.0, 3e-4, 0.0], [0.0, 0.0, 6e-4]],
    };
    p
}

/// Lowest root of `lambda tan(lambda) = mu` by bisection.
fn lambda(mu: f64) -> f64 {
    let (mut a, mut b) = (1e-14, FRAC_PI_2 - 1e-14);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if m * m.tan() < mu {
            a = m
        } else {
            b = m
        }
    }
    0.5 * (a + b)
}

/// Tip inertia of link 1 about its axis at theta2 (kg m^2), undeformed arm: the housing's
/// J_h2t, link 2 (a rod at theta2 from link 1's axis, plus its sections' polar inertia
/// along its own axis), the centred payload at link 2's tip and its tensor.
fn tip_inertia(p: &ArmParams, theta2: f64) -> f64 {
    let (s, c) = theta2.sin_cos();
    let l2 = p.link2.length;
    let iy = p.payload.inertia[1][1];
    let iz = p.payload.inertia[2][2];
    p.hub.inertia2_transverse
        + p.link2.rho_a() * l2.powi(3) / 3.0 * s * s
        + p.link2.rho_ip() * l2 * c * c
        + p.payload.mass * l2 * l2 * s * s
        + iy * c * c
        + iz * s * s
}

#[test]
fn the_table_gives_the_closed_form_eigenvalue() {
    let p = arm();
    let t0 = 0.26;
    let m = ArmModel::new(&p, &spec(TorsionShapes::ConfigurationDependent), [0.3, t0]).unwrap();
    let table: &TorsionTable = m.link1_torsion.as_ref().unwrap();
    let mu = |th: f64| p.link1.rho_ip() * p.link1.length / tip_inertia(&p, th);
    for k in [-300i32, -120, -7, 0, 1, 45, 180, 359] {
        let th = t0 + k as f64 * TorsionTable::STEP;
        let got = table.at(th).lambdas[0];
        let want = lambda(mu(th));
        println!("theta2 {th:.4} rad: table {got:.12}, closed form {want:.12}");
        assert!(
            (got - want).abs() < 1e-9 * want,
            "node {k}: {got} vs {want}"
        );
    }
    // between nodes: linear interpolation of a smooth function, 0.5 deg apart
    for th in [-1.234, 0.5, 1.0, 2.9] {
        let (got, want) = (table.at(th).lambdas[0], lambda(mu(th)));
        assert!((got - want).abs() < 1e-4 * want, "{th}: {got} vs {want}");
    }
    // the fixed shapes' eigenvalue is the table's at the initial theta2
    assert_eq!(m.torsion[0].eigenvalues()[0], table.at(t0).lambdas[0]);
    // and the swing of link 2 changes it by far more than the tolerances above
    assert!((table.at(t0 + 1.3).lambdas[0] / table.at(t0).lambdas[0] - 1.0).abs() > 1e-2);
}

#[test]
fn at_the_initial_theta2_the_right_hand_side_is_the_fixed_one() {
    let p = presets::thesis();
    let joints = [0.26, 0.4];
    let fixed = ArmModel::new(&p, &spec(TorsionShapes::Fixed), joints).unwrap();
    let varied = ArmModel::new(&p, &spec(TorsionShapes::ConfigurationDependent), joints).unwrap();
    assert!(fixed.link1_torsion.is_none());
    let n = fixed.dof();
    let sys_f = ArmSystem::new(&fixed.dynamics, &Passive);
    let sys_v = ArmSystem::new(&varied.dynamics, &Passive)
        .with_link1_torsion(varied.link1_torsion.as_ref());
    let mut x: Vec<f64> = (0..2 * n).map(|i| 0.01 * (i as f64 + 1.0)).collect();
    x[0] = 0.9;
    x[1] = joints[1];
    let (mut a, mut b) = (vec![0.0; 2 * n], vec![0.0; 2 * n]);
    sys_f.rhs(0.0, &x, &mut a);
    sys_v.rhs(0.0, &x, &mut b);
    assert_eq!(a, b, "theta2 at its initial value: the same equations");
    // elsewhere the shapes differ, and so do the accelerations
    x[1] = joints[1] + 0.8;
    sys_f.rhs(0.0, &x, &mut a);
    sys_v.rhs(0.0, &x, &mut b);
    let diff = a
        .iter()
        .zip(&b)
        .map(|(u, v)| (u - v).abs())
        .fold(0.0, f64::max);
    assert!(diff > 1e-6, "{diff}");
    // no allocation in the right-hand side or its Jacobian with the table
    let mut jac = nalgebra::DMatrix::zeros(2 * n, 2 * n);
    sys_v.rhs(0.0, &x, &mut b);
    sys_v.jacobian(0.0, &x, &mut jac);
    let before = allocations();
    for _ in 0..10 {
        sys_v.rhs(0.0, &x, &mut b);
        sys_v.jacobian(0.0, &x, &mut jac);
    }
    assert_eq!(allocations() - before, 0, "allocated");
}

#[test]
fn configuration_dependent_shapes_need_clamped_loaded_shapes() {
    let s = ModelSpec {
        mode_family: ModeFamily::ClampedFree,
        ..spec(TorsionShapes::ConfigurationDependent)
    };
    let e = ArmModel::new(&presets::thesis(), &s, [0.26, 0.26]).unwrap_err();
    let text = e.to_string();
    assert!(text.contains("model.link1_torsion_shapes"), "{text}");
    assert!(text.contains("clamped-loaded"), "{text}");
}
