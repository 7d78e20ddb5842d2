//! The CVODE methods on the arm (`cvode` feature): the fall benchmark against a tight `rk`
//! reference, the half-size Newton solves of a second-order system against SUNDIALS' dense
//! solver, and a step loop that allocates nothing per step.
#![cfg(feature = "cvode")]

mod common;
use common::alloc_count::{allocations, Counting};

use flexarm_core::benchmark::fall::{fall_model, fall_options};
use flexarm_core::control::Passive;
use flexarm_core::integrate::{integrate, Method, OdeSystem, SolverOptions};
use flexarm_core::sim::{simulate, ArmSystem, MethodChoice, SimResult};

#[global_allocator]
static GLOBAL: Counting = Counting;

fn fall(m: Method, rtol: f64, atol: f64) -> SimResult {
    let (model, init) = fall_model().unwrap();
    let opts = fall_options(MethodChoice::Fixed(m), rtol, atol);
    simulate(&model, &Passive, &init, &opts).unwrap()
}

/// Joint angles of `adams` on the fall (2 s, every structural mode ringing
/// undamped) within 100 x rtol (rad) of `rk` at rtol 1e-13, at rtol 1e-6 and 1e-10.
#[test]
fn the_fall_agrees_with_a_tight_rk_reference() {
    let reference = fall(Method::Tsit45, 1e-13, 1e-15);
    assert!(reference.status.is_complete());
    let m = Method::Adams;
    for (rtol, atol) in [(1e-6, 1e-9), (1e-10, 1e-12)] {
        let r = fall(m, rtol, atol);
        assert!(r.status.is_complete(), "{m} {rtol:e}: {:?}", r.status);
        assert_eq!(r.samples.len(), reference.samples.len());
        let err = r
            .samples
            .iter()
            .zip(&reference.samples)
            .flat_map(|(s, q)| (0..2).map(move |i| (s.theta[i] - q.theta[i]).abs()))
            .fold(0.0_f64, f64::max);
        println!(
            "rtol {rtol:.0e} {m:9} joint error {err:.2e} rad  {}",
            r.stats.counts_line()
        );
        assert!(
            err < 100.0 * rtol,
            "{m} rtol {rtol:e}: joint error {err:e} rad"
        );
    }
}

/// `system` as a general first-order system: the `adams` driver then uses SUNDIALS' dense
/// linear solver instead of the half-size Schur complement.
struct General<'s, S: OdeSystem>(&'s S);

impl<S: OdeSystem> OdeSystem for General<'_, S> {
    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.0.rhs(t, x, dx);
    }
    fn jacobian(&self, t: f64, x: &[f64], jac: &mut nalgebra::DMatrix<f64>) {
        self.0.jacobian(t, x, jac);
    }
}

/// The fall by `adams` with the Schur-complement Newton solves (the arm is a second-order
/// system) and with SUNDIALS' dense LU: the same solution within a small multiple of the
/// tolerance, and counts within 10 % (the solves differ only in round-off, which moves
/// CVODE's step-size choices: 1 to 4 % apart with the world-axes link objects, 5.8 % at
/// rtol 1e-6 with the body-axes ones, the same equations in another round-off).
#[test]
fn the_half_size_newton_solves_give_the_dense_solvers_run() {
    let (model, init) = fall_model().unwrap();
    let system = ArmSystem::new(&model.dynamics, &Passive);
    assert!(system.second_order());
    let x0: Vec<f64> = init.q.iter().chain(&init.qd).copied().collect();
    let times: Vec<f64> = (0..=100).map(|i| 0.02 * i as f64).collect();
    for (rtol, atol) in [(1e-6, 1e-9), (1e-10, 1e-12)] {
        let opts = SolverOptions::with_tolerances(rtol, atol);
        let schur = integrate(&system, Method::Adams, &x0, &times, &opts).unwrap();
        let dense = integrate(&General(&system), Method::Adams, &x0, &times, &opts).unwrap();
        assert!(schur.status.is_complete() && dense.status.is_complete());
        let mut worst = 0.0_f64;
        for (a, b) in schur.states.iter().zip(&dense.states) {
            for i in 0..2 {
                worst = worst.max((a[i] - b[i]).abs());
            }
        }
        let (s, d) = (&schur.stats, &dense.stats);
        println!(
            "rtol {rtol:.0e}: joint angles {worst:.2e} rad apart; schur {}; dense {}",
            s.counts_line(),
            d.counts_line()
        );
        assert!(worst < 20.0 * rtol, "rtol {rtol:e}: {worst:e} rad");
        let near = |a: usize, b: usize| (a as f64 - b as f64).abs() <= 0.10 * b as f64;
        assert!(near(s.steps, d.steps) && near(s.rhs_evals, d.rhs_evals));
    }
}

/// `x'' = -x`, the right-hand side and Jacobian allocation-free; as a second-order system
/// (`Unit(true)`, the Schur-complement solves) or a general one.
struct Unit(bool);

impl OdeSystem for Unit {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = -x[0];
    }
    fn jacobian(&self, _t: f64, _x: &[f64], jac: &mut nalgebra::DMatrix<f64>) {
        jac.copy_from_slice(&[0.0, -1.0, 1.0, 0.0]);
    }
    fn second_order(&self) -> bool {
        self.0
    }
}

/// The driver allocates (in Rust) only at setup: a run of 10 x the steps, with the same two
/// output times, makes the same number of allocations, with either linear solver.
#[test]
fn the_step_loop_does_not_allocate() {
    let m = Method::Adams;
    for second_order in [false, true] {
        let count = |t_end: f64| {
            let before = allocations();
            let s = integrate(
                &Unit(second_order),
                m,
                &[1.0, 0.0],
                &[0.0, t_end],
                &SolverOptions::default(),
            )
            .unwrap();
            assert!(s.status.is_complete(), "{m}: {:?}", s.status);
            (allocations() - before, s.stats.steps)
        };
        let (short, short_steps) = count(10.0);
        let (long, long_steps) = count(100.0);
        println!(
            "{m} (second order {second_order}): {short} allocations for {short_steps} steps, \
             {long} for {long_steps}"
        );
        assert!(long_steps > 5 * short_steps, "{m}");
        assert_eq!(short, long, "{m}: allocations grow with the steps");
    }
}
