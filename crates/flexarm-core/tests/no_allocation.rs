//! The right-hand side allocates nothing: forward dynamics, the state Jacobian and
//! a closed-loop controller's torques, counted by a global allocator wrapper.
//!
//! Only the allocations of the thread under test count: the test harness's own threads
//! may allocate at any moment (reporting, timing) and would make the count flaky.

mod common;
use common::alloc_count::{allocations, Counting};

use flexarm_core::control::Controller;
use flexarm_core::control::{Actuator, GainChoice, JointController, LawKind};
use flexarm_core::integrate::OdeSystem;
use flexarm_core::model::arm::ArmModel;
use flexarm_core::model::spec::{ModelKind, ModelSpec};
use flexarm_core::params::presets;
use flexarm_core::sim::ArmSystem;
use flexarm_core::trajectory::{Move, Profile};
use nalgebra::DMatrix;

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_during(mut f: impl FnMut()) -> usize {
    f(); // warm up: first calls may size scratch space
    let before = allocations();
    for _ in 0..10 {
        f();
    }
    allocations() - before
}

#[test]
fn right_hand_side_and_jacobian_do_not_allocate() {
    let model = ArmModel::new(
        &presets::thesis(),
        &ModelSpec::new(ModelKind::Tftfel).with_modes(2),
        [0.26, 0.26],
    )
    .unwrap();
    let n = model.dof();
    let mv = Move::new([0.26, 0.26], [0.78, 0.78], 1.0, Profile::Ramp).unwrap();
    let ctl = JointController::new(
        &model,
        LawKind::Nonlinear,
        GainChoice::Pole(100.0),
        Actuator::Servo,
        mv,
    )
    .unwrap();
    let system = ArmSystem::new(&model.dynamics, &ctl);
    let x: Vec<f64> = (0..2 * n).map(|i| 0.3 + 1e-4 * i as f64).collect();
    let mut dx = vec![0.0; 2 * n];
    let mut jac = DMatrix::zeros(2 * n, 2 * n);
    let rhs = allocations_during(|| system.rhs(0.4, &x, &mut dx));
    let torques = allocations_during(|| {
        std::hint::black_box(ctl.torques(0.4, &x[..n], &x[n..]));
    });
    let jacobian = allocations_during(|| system.jacobian(0.4, &x, &mut jac));
    println!("allocations in 10 calls: rhs {rhs}, controller torques {torques}, state Jacobian {jacobian}");
    assert_eq!(rhs, 0, "the right-hand side allocated");
    assert_eq!(torques, 0, "the controller allocated");
    assert_eq!(jacobian, 0, "the state Jacobian allocated");
}
