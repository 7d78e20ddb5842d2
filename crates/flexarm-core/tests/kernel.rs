//! The compiled kernels against the generic code they were traced from: M, every part of h,
//! the forward dynamics and the state Jacobian bit for bit (up to the sign of zeros) at
//! random states far from the trace point, for every kind of model; the tape interpreter
//! against the compiled code; the model check; no allocation in the compiled path.

mod common;
use common::alloc_count::{allocations, Counting};
use common::rng::Rng;

use std::sync::Arc;

use flexarm_core::benchmark::fall::fall_model;
use flexarm_core::codegen::{Allocation, Compiled};
use flexarm_core::control::Passive;
use flexarm_core::integrate::OdeSystem;
use flexarm_core::model::arm::ArmModel;
use flexarm_core::model::kernel::{derivatives_tape, terms_tape};
use flexarm_core::model::spec::{ModelKind, ModelSpec};
use flexarm_core::model::{Dynamics, Kernel, KernelError, Workspace};
use flexarm_core::modes::ModeFamily;
use flexarm_core::params::presets;
use flexarm_core::sim::ArmSystem;
use nalgebra::DMatrix;

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Every kind of model: the fall, each thesis preset with 1 and 3 modes per field (both
/// mode families, damped), geometric stiffening, one-link arms.
fn models() -> Vec<(String, ArmModel)> {
    let p = presets::thesis();
    let mut v = vec![("fall".to_string(), fall_model().unwrap().0)];
    for kind in ModelKind::ALL {
        for modes in [1, 3] {
            let family = if modes == 1 {
                ModeFamily::ClampedLoaded
            } else {
                ModeFamily::ClampedFree
            };
            let spec = ModelSpec::new(kind)
                .with_modes(modes)
                .with_family(family)
                .with_damping(0.02);
            let name = format!("{} {modes} modes", kind.name());
            v.push((name, ArmModel::new(&p, &spec, [0.26, 0.26]).unwrap()));
        }
    }
    let stiff = ModelSpec::new(ModelKind::Tftfel)
        .with_modes(2)
        .with_stiffening(true);
    v.push((
        "tftfel stiffening".into(),
        ArmModel::new(&p, &stiff, [0.26, 0.26]).unwrap(),
    ));
    for kind in [ModelKind::Rr, ModelKind::Tftfel] {
        let spec = ModelSpec::new(kind).with_links(1).with_modes(2);
        let name = format!("{} one link", kind.name());
        v.push((name, ArmModel::new(&p, &spec, [0.0, 0.7]).unwrap()));
    }
    v
}

/// The bits of `x` with a zero's sign dropped.
fn bits(x: f64) -> u64 {
    if x == 0.0 {
        0
    } else {
        x.to_bits()
    }
}

fn assert_same(what: &str, a: &[f64], b: &[f64]) {
    assert_eq!(a.len(), b.len());
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert_eq!(
            bits(*x),
            bits(*y),
            "{what}[{i}]: compiled {x:e}, generic {y:e}"
        );
    }
}

/// A random state far from the trace point, torques, and on every fourth call `s` joint 1
/// driven by an acceleration.
fn random_state(
    rng: &mut Rng,
    n: usize,
    s: usize,
) -> (Vec<f64>, Vec<f64>, [f64; 2], [Option<f64>; 2]) {
    let (q, qd) = (rng.vec(n, 3.1, 0.05), rng.vec(n, 3.0, 2.0));
    let tau = [5.0 * rng.next(), 3.0 * rng.next()];
    let accel = if s % 4 == 3 {
        [Some(rng.next()), None]
    } else {
        [None; 2]
    };
    (q, qd, tau, accel)
}

/// A workspace with the kernel of `d` attached, its derivatives compiled.
fn compiled_workspace(d: &Dynamics) -> Workspace {
    let mut ws = d.workspace();
    let kernel = Kernel::new(d).unwrap();
    kernel.compile_derivatives().unwrap();
    d.attach_kernel(&mut ws, Arc::new(kernel)).unwrap();
    assert!(ws.is_compiled());
    ws
}

#[test]
fn compiled_terms_forward_dynamics_and_jacobian_equal_the_generic_code() {
    let mut rng = Rng(29);
    for (name, m) in models() {
        let d = &m.dynamics;
        let n = m.dof();
        let kernel = Kernel::new(d).unwrap();
        assert_eq!(
            kernel.info().derivatives,
            None,
            "{name}: derivatives compiled eagerly"
        );
        kernel.compile_derivatives().unwrap();
        let info = kernel.info();
        let derivatives = info.derivatives.expect("compiled derivatives");
        println!(
            "{name}: n = {n}, tape nodes: terms {}, derivatives {}; trace {:.1} + {:.1} ms, \
             compile {:.1} + {:.1} ms",
            info.terms.nodes,
            derivatives.nodes,
            1e3 * info.terms.trace_s,
            1e3 * derivatives.trace_s,
            1e3 * info.terms.compile_s,
            1e3 * derivatives.compile_s
        );
        let mut wc = d.workspace();
        d.attach_kernel(&mut wc, Arc::new(kernel)).unwrap();
        let mut wg = d.workspace();
        let (mut ac, mut ag) = (vec![0.0; n], vec![0.0; n]);
        let (mut jc, mut jg) = (DMatrix::zeros(2 * n, 2 * n), DMatrix::zeros(2 * n, 2 * n));
        let mut fused = 0;
        for s in 0..20 {
            let (q, qd, tau, accel) = random_state(&mut rng, n, s);
            let tc = d
                .forward_driven(&q, &qd, tau, accel, &mut wc, &mut ac)
                .unwrap();
            let tg = d
                .forward_driven(&q, &qd, tau, accel, &mut wg, &mut ag)
                .unwrap();
            // The free two-link arm takes the fused compiled route, the others the terms'.
            let free = accel == [None; 2] && !d.joint2_locked();
            assert_eq!(wc.is_fused(), free, "{name}");
            fused += usize::from(free);
            assert!(!wg.is_fused());
            // The factor of the forward call, through `solve_mass`.
            let (mut vc, mut vg) = (rng.vec(n, 1.0, 1.0), vec![0.0; n]);
            vg.copy_from_slice(&vc);
            d.solve_mass(&mut wc, &mut vc);
            d.solve_mass(&mut wg, &mut vg);
            assert_same(&format!("{name} M^-1 v"), &vc, &vg);
            d.terms_into(&q, &qd, &mut wc);
            d.terms_into(&q, &qd, &mut wg);
            assert_same(
                &format!("{name} M"),
                wc.terms.mass.as_slice(),
                wg.terms.mass.as_slice(),
            );
            for (part, c, g) in [
                ("coriolis", &wc.terms.coriolis, &wg.terms.coriolis),
                ("gravity", &wc.terms.gravity, &wg.terms.gravity),
                ("elastic", &wc.terms.elastic, &wg.terms.elastic),
                ("damping", &wc.terms.damping, &wg.terms.damping),
            ] {
                assert_same(&format!("{name} {part}"), c.as_slice(), g.as_slice());
            }
            assert_same(&format!("{name} qddot"), &ac, &ag);
            assert_same(&format!("{name} torques"), &tc, &tg);
            d.state_jacobian_driven(&q, &qd, tau, accel, &mut wc, &mut jc)
                .unwrap();
            d.state_jacobian_driven(&q, &qd, tau, accel, &mut wg, &mut jg)
                .unwrap();
            assert_same(&format!("{name} Jacobian"), jc.as_slice(), jg.as_slice());
            assert_eq!(wc.is_fused(), free);
            // And `solve_mass` after the Jacobian (the closed loop's torque derivatives).
            let (mut vc, mut vg) = (rng.vec(n, 1.0, 1.0), vec![0.0; n]);
            vg.copy_from_slice(&vc);
            d.solve_mass(&mut wc, &mut vc);
            d.solve_mass(&mut wg, &mut vg);
            assert_same(&format!("{name} M^-1 v after the Jacobian"), &vc, &vg);
            // The observer's energies, from the compiled terms.
            let (ec, eg) = (d.energy(&q, &qd, &mut wc), d.energy(&q, &qd, &mut wg));
            assert_same(
                &format!("{name} energy"),
                &[ec.kinetic, ec.gravity, ec.elastic],
                &[eg.kinetic, eg.gravity, eg.elastic],
            );
        }
        let one_link = d.joint2_locked();
        assert_eq!(fused, if one_link { 0 } else { 15 }, "{name}: fused calls");
    }
}

#[test]
fn the_interpreter_and_the_compiled_code_give_the_same_bits() {
    let p = presets::thesis();
    let spec = ModelSpec::new(ModelKind::Tftfel)
        .with_modes(2)
        .with_damping(0.02);
    let m = ArmModel::new(&p, &spec, [0.26, 0.26]).unwrap();
    let mut rng = Rng(5);
    // Both allocations, with Cranelift's IR verifier on (the runs compile without it).
    for (tape, allocation) in [
        (terms_tape(&m.dynamics), Allocation::Thorough),
        (derivatives_tape(&m.dynamics), Allocation::Fast),
    ] {
        let code = Compiled::verified(&tape, allocation).unwrap();
        let mut out = vec![0.0; tape.outputs().len()];
        for _ in 0..20 {
            let x = rng.vec(tape.inputs(), 3.0, 1.0);
            code.call(&x, &mut out);
            let want = tape.eval(&x);
            for (a, b) in out.iter().zip(&want) {
                assert_eq!(a.to_bits(), b.to_bits());
            }
        }
    }
}

#[test]
fn a_kernel_serves_only_its_own_model() {
    let p = presets::thesis();
    let a = ArmModel::new(&p, &ModelSpec::new(ModelKind::Tftfel), [0.26, 0.26]).unwrap();
    let b = ArmModel::new(&p, &ModelSpec::new(ModelKind::Tftfel), [0.5, 0.26]).unwrap();
    let mut other = p;
    other.payload.mass *= 2.0;
    let c = ArmModel::new(&other, &ModelSpec::new(ModelKind::Tftfel), [0.26, 0.26]).unwrap();
    let k = Arc::new(Kernel::new(&a.dynamics).unwrap());
    let mut ws = c.dynamics.workspace();
    let refused = c.dynamics.attach_kernel(&mut ws, k.clone());
    assert_eq!(refused, Err(KernelError::OtherModel));
    assert!(!ws.is_compiled());
    // The same model built again (another start pose does not change it) is accepted.
    assert!(b.dynamics == a.dynamics);
    b.dynamics.attach_kernel(&mut ws, k).unwrap();
    // Used with another model (here the heavier payload), the workspace falls back to the
    // generic code: the result is that model's.
    let n = a.dof();
    let (q, qd) = (vec![0.3; n], vec![0.2; n]);
    let (mut x, mut y) = (vec![0.0; n], vec![0.0; n]);
    c.dynamics
        .forward(&q, &qd, [1.0, 0.5], &mut ws, &mut x)
        .unwrap();
    let mut plain = c.dynamics.workspace();
    c.dynamics
        .forward(&q, &qd, [1.0, 0.5], &mut plain, &mut y)
        .unwrap();
    assert_same("other model", &x, &y);
}

#[test]
fn the_compiled_right_hand_side_and_jacobian_do_not_allocate() {
    let p = presets::thesis();
    let spec = ModelSpec::new(ModelKind::Tftfel).with_modes(2);
    let m = ArmModel::new(&p, &spec, [0.26, 0.26]).unwrap();
    let n = m.dof();
    let kernel = Arc::new(Kernel::new(&m.dynamics).unwrap());
    kernel.compile_derivatives().unwrap();
    let system = ArmSystem::new(&m.dynamics, &Passive).with_kernel(Some(kernel));
    assert!(system.is_compiled());
    let x: Vec<f64> = (0..2 * n).map(|i| 0.3 + 1e-4 * i as f64).collect();
    let mut dx = vec![0.0; 2 * n];
    let mut jac = DMatrix::zeros(2 * n, 2 * n);
    let count = |f: &mut dyn FnMut()| {
        f();
        let before = allocations();
        for _ in 0..10 {
            f();
        }
        allocations() - before
    };
    let rhs = count(&mut || system.rhs(0.4, &x, &mut dx));
    let jacobian = count(&mut || system.jacobian(0.4, &x, &mut jac));
    assert_eq!((rhs, jacobian), (0, 0), "allocations in 10 calls");
    let _ = compiled_workspace(&m.dynamics);
}

#[test]
fn the_derivatives_compile_after_the_generic_jacobians_that_pay_for_them_with_the_same_bits() {
    use flexarm_core::model::kernel::JACOBIANS_BEFORE_COMPILE;
    let m = fall_model().unwrap().0;
    let d = &m.dynamics;
    let n = m.dof();
    let kernel = Arc::new(Kernel::new(d).unwrap());
    // Two workspaces share the kernel and its count.
    let (mut wa, mut wb, mut wg) = (d.workspace(), d.workspace(), d.workspace());
    d.attach_kernel(&mut wa, kernel.clone()).unwrap();
    d.attach_kernel(&mut wb, kernel.clone()).unwrap();
    let mut rng = Rng(11);
    let (mut ja, mut jg) = (DMatrix::zeros(2 * n, 2 * n), DMatrix::zeros(2 * n, 2 * n));
    let mut qdd = vec![0.0; n];
    for call in 1..=JACOBIANS_BEFORE_COMPILE + 3 {
        let (q, qd) = (rng.vec(n, 3.1, 0.05), rng.vec(n, 3.0, 2.0));
        let tau = [5.0 * rng.next(), 3.0 * rng.next()];
        let ws = if call % 2 == 0 { &mut wa } else { &mut wb };
        d.state_jacobian(&q, &qd, tau, ws, &mut ja).unwrap();
        // The fused forward call stays in use, and its factor serves after the Jacobian.
        assert!(ws.is_fused());
        d.state_jacobian(&q, &qd, tau, &mut wg, &mut jg).unwrap();
        assert_same(&format!("Jacobian {call}"), ja.as_slice(), jg.as_slice());
        let compiled = kernel.info().derivatives.is_some();
        assert_eq!(
            compiled,
            call > JACOBIANS_BEFORE_COMPILE,
            "after {call} Jacobians"
        );
        let (mut va, mut vg) = (rng.vec(n, 1.0, 1.0), vec![0.0; n]);
        vg.copy_from_slice(&va);
        d.solve_mass(ws, &mut va);
        d.solve_mass(&mut wg, &mut vg);
        assert_same(&format!("M^-1 v after Jacobian {call}"), &va, &vg);
        d.forward(&q, &qd, tau, ws, &mut qdd).unwrap();
    }
}

#[test]
fn the_derivatives_compiled_again_thoroughly_give_the_same_bits_for_every_model() {
    let mut rng = Rng(37);
    for (name, m) in models() {
        let d = &m.dynamics;
        let n = m.dof();
        let kernel = Arc::new(Kernel::new(d).unwrap());
        kernel.compile_derivatives().unwrap();
        let fast = kernel.info().derivatives.expect("compiled derivatives");
        kernel.compile_derivatives_thoroughly().unwrap();
        let info = kernel.info();
        assert!(info.derivatives_thorough, "{name}");
        let thorough = info.derivatives.expect("compiled derivatives");
        assert_eq!(thorough.nodes, fast.nodes, "{name}: one tape");
        let (mut wc, mut wg) = (d.workspace(), d.workspace());
        d.attach_kernel(&mut wc, kernel).unwrap();
        let (mut jc, mut jg) = (DMatrix::zeros(2 * n, 2 * n), DMatrix::zeros(2 * n, 2 * n));
        for s in 0..8 {
            let (q, qd, tau, accel) = random_state(&mut rng, n, s);
            d.state_jacobian_driven(&q, &qd, tau, accel, &mut wc, &mut jc)
                .unwrap();
            d.state_jacobian_driven(&q, &qd, tau, accel, &mut wg, &mut jg)
                .unwrap();
            assert_same(
                &format!("{name} Jacobian {s}"),
                jc.as_slice(),
                jg.as_slice(),
            );
        }
    }
}

#[test]
fn the_derivatives_compile_again_thoroughly_after_the_jacobians_that_pay_for_it() {
    use flexarm_core::model::kernel::JACOBIANS_BEFORE_RECOMPILE;
    let m = fall_model().unwrap().0;
    let d = &m.dynamics;
    let n = m.dof();
    let kernel = Arc::new(Kernel::new(d).unwrap());
    kernel.compile_derivatives().unwrap();
    // Two workspaces share the kernel and its count; a third is generic.
    let (mut wa, mut wb, mut wg) = (d.workspace(), d.workspace(), d.workspace());
    d.attach_kernel(&mut wa, kernel.clone()).unwrap();
    d.attach_kernel(&mut wb, kernel.clone()).unwrap();
    let mut rng = Rng(17);
    let (q, qd) = (rng.vec(n, 3.1, 0.05), rng.vec(n, 3.0, 2.0));
    let tau = [5.0 * rng.next(), 3.0 * rng.next()];
    let (mut ja, mut jg) = (DMatrix::zeros(2 * n, 2 * n), DMatrix::zeros(2 * n, 2 * n));
    d.state_jacobian(&q, &qd, tau, &mut wg, &mut jg).unwrap();
    for call in 1..=JACOBIANS_BEFORE_RECOMPILE + 3 {
        let ws = if call % 2 == 0 { &mut wa } else { &mut wb };
        d.state_jacobian(&q, &qd, tau, ws, &mut ja).unwrap();
        let thorough = kernel.info().derivatives_thorough;
        assert_eq!(
            thorough,
            call > JACOBIANS_BEFORE_RECOMPILE,
            "after {call} Jacobians"
        );
        if call % 5000 == 0 || call + 3 >= JACOBIANS_BEFORE_RECOMPILE {
            assert_same(&format!("Jacobian {call}"), ja.as_slice(), jg.as_slice());
        }
    }
    // A workspace attached now starts with the thorough compile.
    let mut wc = d.workspace();
    d.attach_kernel(&mut wc, kernel).unwrap();
    d.state_jacobian(&q, &qd, tau, &mut wc, &mut ja).unwrap();
    assert_same("Jacobian of a new workspace", ja.as_slice(), jg.as_slice());
}
