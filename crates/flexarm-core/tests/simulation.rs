//! Time integration of the arm: energy conservation, the thesis's fall test,
//! agreement and convergence of the methods, pinned solver statistics and
//! structural damping.

// Index loops mirror the sums of the equations being checked.
#![allow(clippy::needless_range_loop)]

mod common;

use common::snapshot::{assert_snapshot, stats_line};
use common::{textbook_accel, Arm};
use flexarm_core::control::Passive;
use flexarm_core::integrate::{Method, SolverOptions, Status};
use flexarm_core::model::arm::ArmModel;
use flexarm_core::model::spec::{ModelKind, ModelSpec};
use flexarm_core::params::{presets, ArmParams, Payload};
use flexarm_core::sim::{
    initial_state, simulate, static_configuration, InitialFlex, MethodChoice, SimOptions, SimResult,
};
use nalgebra::Matrix3;

fn run(
    model: &ArmModel,
    flex: InitialFlex,
    end: f64,
    dt: f64,
    method: Method,
    rtol: f64,
    atol: f64,
) -> SimResult {
    let init = initial_state(model, &flex, [0.0; 2]).unwrap();
    let opts = SimOptions {
        end_time: end,
        output_dt: dt,
        method: MethodChoice::Fixed(method),
        solver: SolverOptions::with_tolerances(rtol, atol),
    };
    let r = simulate(model, &Passive, &init, &opts).unwrap();
    assert_eq!(r.status, Status::Complete, "{method}: {:?}", r.status);
    r
}

#[test]
fn passive_fall_conserves_energy_with_every_stiff_method() {
    // TFTFEL, 2 modes per field, eccentric 1 kg payload, both links horizontal, no damping.
    let p = presets::thesis_original();
    let model = ArmModel::new(
        &p,
        &ModelSpec::new(ModelKind::Tftfel).with_modes(2),
        [0.0, 0.0],
    )
    .unwrap();
    for method in [Method::Bdf, Method::Esdirk34, Method::TrBdf2] {
        let r = run(
            &model,
            InitialFlex::Undeformed,
            2.0,
            0.01,
            method,
            1e-7,
            1e-9,
        );
        let d = r.energy.max_relative_deviation;
        println!(
            "{method}: max relative energy deviation {d:.2e}, {}",
            r.stats.counts_line()
        );
        assert!(d < 1e-7, "{method}: {d:e}");
    }
}

/// The thesis arm as a textbook rigid double pendulum (centred payload).
fn rigid_arm(p: &ArmParams) -> Arm {
    Arm {
        l1: p.link1.length,
        l2: p.link2.length,
        m1: p.link1.mass(),
        m2: p.link2.mass(),
        mh: p.hub.mass2,
        jh: p.hub.inertia2,
        mp: p.payload.mass,
        ip: Matrix3::from_fn(|r, c| p.payload.inertia[r][c]),
        j1: p.motor1.reflected_inertia() + p.hub.inertia1,
        j2: p.motor2.reflected_inertia(),
        g: p.gravity,
    }
}

#[test]
fn rr_fall_matches_an_independent_double_pendulum_integration() {
    let mut p = presets::thesis();
    p.payload = p.payload.centred();
    let model = ArmModel::new(&p, &ModelSpec::new(ModelKind::Rr), [0.0, 0.0]).unwrap();
    let r = run(
        &model,
        InitialFlex::Undeformed,
        2.0,
        0.05,
        Method::Esdirk34,
        1e-11,
        1e-13,
    );
    // Classical RK4 with a fixed 1e-4 s step on the textbook equations.
    let arm = rigid_arm(&p);
    let f = |x: [f64; 4]| {
        let a = textbook_accel(&arm, [x[0], x[1]], [x[2], x[3]], [0.0; 2]);
        [x[2], x[3], a[0], a[1]]
    };
    let h = 1e-4;
    let mut x = [0.0; 4];
    let mut worst = 0.0_f64;
    let mut k = 0;
    for s in &r.samples {
        while (k as f64) * h < s.t - 1e-12 {
            let add = |a: [f64; 4], b: [f64; 4], c: f64| {
                [
                    a[0] + c * b[0],
                    a[1] + c * b[1],
                    a[2] + c * b[2],
                    a[3] + c * b[3],
                ]
            };
            let k1 = f(x);
            let k2 = f(add(x, k1, h / 2.0));
            let k3 = f(add(x, k2, h / 2.0));
            let k4 = f(add(x, k3, h));
            for i in 0..4 {
                x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            k += 1;
        }
        worst = worst
            .max((s.theta[0] - x[0]).abs())
            .max((s.theta[1] - x[1]).abs());
    }
    println!(
        "RR fall vs textbook double pendulum over 2 s: worst angle difference {worst:.2e} rad"
    );
    assert!(worst < 1e-6, "{worst:e}");
    assert!(
        r.samples.last().unwrap().theta[0] < -1.0,
        "the arm must actually fall"
    );
}

/// Physical outputs of a run (joint angles, tip deflections and twists, end-effector) per sample.
fn outputs(r: &SimResult) -> Vec<[f64; 9]> {
    r.samples
        .iter()
        .map(|s| {
            [
                s.theta[0],
                s.theta[1],
                s.w_tip[0],
                s.w_tip[1],
                s.eta_tip[0],
                s.eta_tip[1],
                s.ee[0],
                s.ee[1],
                s.ee[2],
            ]
        })
        .collect()
}

#[test]
fn stiff_and_explicit_methods_agree_and_converge() {
    let p = presets::thesis();
    let model = ArmModel::new(&p, &ModelSpec::new(ModelKind::Tftfel), [0.26, 0.26]).unwrap();
    let (rtol, atol) = (1e-7, 1e-9);
    let go = |m: Method, rt: f64, at: f64| {
        outputs(&run(&model, InitialFlex::Static, 0.5, 0.01, m, rt, at))
    };
    let reference = go(Method::Tsit45, 1e-11, 1e-13);
    // The claim per output: rtol times the output's size over the run, plus atol.
    let size: Vec<f64> = (0..9)
        .map(|k| reference.iter().fold(0.0_f64, |a, x| a.max(x[k].abs())))
        .collect();
    let worst = |a: &[[f64; 9]], b: &[[f64; 9]]| {
        a.iter()
            .zip(b)
            .flat_map(|(x, y)| (0..9).map(move |k| (x[k] - y[k]).abs()))
            .enumerate()
            .map(|(i, d)| d / (rtol * size[i % 9] + atol))
            .fold(0.0_f64, f64::max)
    };
    for m in [
        Method::Bdf,
        Method::Esdirk34,
        Method::TrBdf2,
        Method::Tsit45,
        Method::Vern9,
        Method::Radau5,
    ] {
        let a = go(m, rtol, atol);
        let b = go(m, rtol / 2.0, atol / 2.0);
        let err = worst(&a, &reference);
        let change = worst(&a, &b);
        println!("{m}: outputs within {err:.1} x the tolerance of the reference; halving the tolerance changes them by {change:.1} x");
        // Local error control bounds the global error only up to a factor; measured here:
        // bdf 18, esdirk34 30, trbdf2 (second order) 262, rk 1.8; vern9 below 0.05, radau5 1.4.
        assert!(err < 400.0, "{m}: error {err} x tolerance");
        // Convergence: the change on halving is bounded by the error the run had.
        assert!(
            change <= 1.5 * err + 1.0,
            "{m}: halving changed the outputs by {change} x tolerance (error {err})"
        );
    }
}

/// The counts are the committed snapshot `tests/snapshots/simulation_fall.txt`
/// (`common::snapshot`; `UPDATE_SNAPSHOTS=1` rewrites it, for an intended change only).
#[test]
fn solver_statistics_are_pinned() {
    let p = presets::thesis();
    let model = ArmModel::new(&p, &ModelSpec::new(ModelKind::Tftfel), [0.26, 0.26]).unwrap();
    let mut got = String::new();
    for m in [Method::Bdf, Method::Esdirk34, Method::Tsit45] {
        let s = run(&model, InitialFlex::Static, 0.2, 0.01, m, 1e-6, 1e-8).stats;
        got += &stats_line(m, &s.counts_line());
    }
    // With the housing's transverse inertia J_h2t in the thesis preset, link 1's torsion is
    // heavier and the fastest locked mode drops from 2606 to 1407 rad/s: fewer steps than
    // before it (bdf 1666, esdirk34 1783, rk 595).
    assert_snapshot("simulation_fall", &got);
}

#[test]
fn structural_damping_gives_the_logarithmic_decrement_of_its_ratio() {
    // Link 2 bending alone (TTFEL, centred payload with diagonal inertia, no gravity,
    // enormous rotor inertias so the joints stay put): a one-degree-of-freedom vibration.
    let zeta = 0.02;
    let mut p = presets::thesis();
    p.gravity = 0.0;
    p.payload = Payload {
        mass: 1.0,
        offset: [0.0; 3],
        inertia: [[1e-3, 0.0, 0.0], [0.0, 1e-3, 0.0], [0.0, 0.0, 1e-3]],
    };
    p.motor1.rotor_inertia = 1e3;
    p.motor2.rotor_inertia = 1e3;
    let model = ArmModel::new(
        &p,
        &ModelSpec::new(ModelKind::Ttfel).with_damping(zeta),
        [0.3, 0.4],
    )
    .unwrap();
    let n = model.dof();
    let mut flex = vec![0.0; n - 2];
    flex[n - 3] = 1e-3; // d2_1 = 1 mm tip deflection
    let r = run(
        &model,
        InitialFlex::Given {
            elastic: flex,
            rates: Vec::new(),
        },
        1.5,
        2e-4,
        Method::Esdirk34,
        1e-9,
        1e-12,
    );
    // Energy decays monotonically.
    for w in r.samples.windows(2) {
        assert!(
            w[1].energy <= w[0].energy + 1e-12 * w[0].energy.abs(),
            "energy rose at t = {}",
            w[1].t
        );
    }
    // Successive positive peaks of the tip deflection.
    let w: Vec<f64> = r.samples.iter().map(|s| s.w_tip[1]).collect();
    let peaks: Vec<f64> = (1..w.len() - 1)
        .filter(|&i| w[i] > w[i - 1] && w[i] >= w[i + 1] && w[i] > 0.0)
        .map(|i| w[i])
        .collect();
    assert!(peaks.len() >= 8, "only {} peaks", peaks.len());
    let cycles = (peaks.len() - 1) as f64;
    let measured = (peaks[0] / peaks[peaks.len() - 1]).ln() / cycles;
    let expected = 2.0 * std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt();
    println!("log decrement: measured {measured:.5}, from the damping ratio {expected:.5} over {cycles} cycles");
    assert!(
        (measured - expected).abs() < 0.1 * expected,
        "{measured} vs {expected}"
    );
}

#[test]
fn static_configuration_balances_gravity_at_any_joint_angles() {
    let p = presets::thesis();
    let model = ArmModel::new(&p, &ModelSpec::new(ModelKind::Tftfel), [0.26, 0.26]).unwrap();
    // At the model's own joints it is the static initial state.
    let init = initial_state(&model, &InitialFlex::Static, [0.0; 2]).unwrap();
    let (q, residual) = static_configuration(&model, [0.26, 0.26]).unwrap();
    assert!(residual < 1e-9, "residual {residual}");
    for (a, b) in q.iter().zip(&init.q) {
        assert!((a - b).abs() <= 1e-12 * (1.0 + b.abs()), "{a} vs {b}");
    }
    // Elsewhere the elastic rows of dV/dq vanish and the sag follows gravity: the arm
    // held vertical (90/0 deg) bends link 2 only through the eccentric payload's moment,
    // 0.19 mm against 1.84 mm held horizontal (0/0 deg).
    let (qv, rv) = static_configuration(&model, [std::f64::consts::FRAC_PI_2, 0.0]).unwrap();
    let (qh, rh) = static_configuration(&model, [0.0, 0.0]).unwrap();
    // Residuals in N (gravity loads here are ~100 N): 1.2e-7 and 2.8e-14 measured.
    assert!(rv < 1e-6 && rh < 1e-6, "residuals {rv:e}, {rh:e}");
    let (gv, _) = model.dynamics.elastic_potential_derivatives(&qv);
    assert!(gv.norm() < 1e-6);
    let tip = |q: &[f64]| model.dynamics.observe(q).tip_deflection[1].abs();
    assert!(
        tip(&qv) < 0.2 * tip(&qh) && tip(&qh) > 1e-3,
        "{} vs {}",
        tip(&qv),
        tip(&qh)
    );
    assert!(static_configuration(&model, [f64::NAN, 0.0]).is_err());
}
