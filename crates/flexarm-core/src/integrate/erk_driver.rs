//! The step loop for the methods of the `differential-equations` crate (the Verner pairs and
//! Radau IIA), with the same output, statistics and failure semantics as the diffsol loop
//! (`diffsol_driver.rs`).
//!
//! * **Steps**: `OrdinaryNumericalMethod::step` makes one attempt; a rejected attempt leaves
//!   the state and shrinks `h`, and is counted in `rejected_steps` (for Radau IIA this includes
//!   Newton failures: the crate does not tell them apart).
//! * **Counts**: RHS calls are counted in [`Counted`]; Jacobians, LU factorizations and Newton
//!   iterations are the sums of the `Evals` that every `step` returns.
//! * **Output**: every requested time inside the step just taken is read from the method's
//!   own continuous extension (`Interpolation::interpolate`: order 8 for the Verner pairs, the
//!   collocation polynomial for Radau IIA). The crate computes the extra stages of the Verner
//!   extensions on every accepted step; they are counted in `rhs_evals`.
//! * **Stop time**: the step is shortened to land exactly on the last output time.
//! * **Max step**: the crate's `h_max`.
//! * **Stiffness test**: the crate raises `Stiffness` after 100 rejected attempts in a row;
//!   that is a failure.
//! * **Failure**: a crate error, a step below `h_min`, a non-finite state, an
//!   `OdeSystem::check` error or `max_steps` reached end the loop with `Status::Failed`.

use std::cell::{Cell, RefCell, RefMut};

use nalgebra::DMatrix;

use differential_equations::error::Error;
use differential_equations::interpolate::Interpolation;
use differential_equations::ode::{OrdinaryNumericalMethod, ODE};
use differential_equations::status::Status as DeStatus;
use differential_equations::traits::State;

use super::drive::{failed, non_finite_state, Drive};
use super::solution::Status;
use super::stats::SolverStats;
use super::system::OdeSystem;

/// An [`OdeSystem`] seen by the crate, counting right-hand-side calls.
pub(crate) struct Counted<'s, S: OdeSystem + ?Sized> {
    system: &'s S,
    pub rhs: Cell<usize>,
    /// The system's Jacobian before it is copied into the crate's matrix (sized on first use).
    jacobian: RefCell<DMatrix<f64>>,
}

impl<'s, S: OdeSystem + ?Sized> Counted<'s, S> {
    pub fn new(system: &'s S) -> Self {
        Self {
            system,
            rhs: Cell::new(0),
            jacobian: RefCell::new(DMatrix::zeros(0, 0)),
        }
    }

    /// The wrapped system.
    pub fn system(&self) -> &'s S {
        self.system
    }

    /// Counts one right-hand-side call.
    pub fn count_rhs(&self) {
        self.rhs.set(self.rhs.get() + 1);
    }

    /// The `n x n` Jacobian buffer (allocated on the first call only).
    pub fn jacobian_buffer(&self, n: usize) -> RefMut<'_, DMatrix<f64>> {
        let mut m = self.jacobian.borrow_mut();
        if m.shape() != (n, n) {
            *m = DMatrix::zeros(n, n);
        }
        m
    }
}

impl<S: OdeSystem + ?Sized> ODE<f64, Vec<f64>> for Counted<'_, S> {
    fn diff(&self, t: f64, y: &Vec<f64>, dydt: &mut Vec<f64>) {
        self.count_rhs();
        self.system.rhs(t, y, dydt);
    }
}

/// A crate error in words (its `Display` needs a displayable state).
fn describe<Y: State<f64>>(e: &Error<f64, Y>) -> String {
    match e {
        Error::BadInput { msg } => format!("bad input: {msg}"),
        Error::MaxSteps { t, .. } => format!("step limit of the method reached at t = {t} s"),
        Error::StepSize { t, .. } => format!("step size became too small at t = {t} s"),
        Error::Stiffness { t, .. } => {
            format!("100 rejected steps in a row (stiffness) at t = {t} s")
        }
        Error::LinearAlgebra { t, msg, .. } => format!("linear algebra at t = {t} s: {msg}"),
        other => format!("{other:?}"),
    }
}

/// Runs `solver` (configured with tolerances and `h_max`) from `(t_out[0], x0)` to the last
/// output time. Returns the status and the counts (no wall time).
pub(crate) fn drive_de<S, Y, M>(
    mut solver: M,
    system: &S,
    x0: Y,
    d: &mut Drive<'_, '_>,
) -> (Status, SolverStats)
where
    S: OdeSystem + ?Sized,
    Y: State<f64> + AsRef<[f64]>,
    for<'s> Counted<'s, S>: ODE<f64, Y>,
    M: OrdinaryNumericalMethod<f64, Y> + Interpolation<f64, Y>,
{
    let ode = Counted::new(system);
    let mut stats = SolverStats::default();
    let status = match steps(&mut solver, &ode, x0, d, &mut stats) {
        Ok(()) => Status::Complete,
        Err(status) => status,
    };
    stats.rejected_steps = stats.error_test_failures;
    stats.rhs_evals = ode.rhs.get();
    (status, stats)
}

/// The loop of [`drive_de`]: `Ok` when the run is complete, otherwise how it ended.
fn steps<S, Y, M>(
    solver: &mut M,
    ode: &Counted<'_, S>,
    x0: Y,
    d: &mut Drive<'_, '_>,
    stats: &mut SolverStats,
) -> Result<(), Status>
where
    S: OdeSystem + ?Sized,
    Y: State<f64> + AsRef<[f64]>,
    for<'s> Counted<'s, S>: ODE<f64, Y>,
    M: OrdinaryNumericalMethod<f64, Y> + Interpolation<f64, Y>,
{
    let (t0, t_end) = (d.t_out[0], d.t_end());
    solver
        .init(ode, t0, t_end, &x0)
        .map_err(|e| failed(t0, format!("solver setup failed: {}", describe(&e))))?;
    // the accepted state, copied: the crate's dense output needs the solver mutably
    let (mut y, mut buf) = (x0.as_ref().to_vec(), x0.as_ref().to_vec());
    // the end is reached when what is left is below a few ulps of t_end
    let tiny = 4.0 * f64::EPSILON * t_end.abs().max(t_end - t0);
    loop {
        let t = solver.t();
        d.check_step_count(stats.steps, t)?;
        if t + solver.h() > t_end {
            solver.set_h(t_end - t);
        }
        let h_try = solver.h();
        let e = solver
            .step(ode)
            .map_err(|e| failed(t, format!("solver error at t = {t} s: {}", describe(&e))))?;
        stats.jacobian_evals += e.jacobian;
        stats.lu_factorizations += e.decompositions;
        stats.newton_iterations += e.newton;
        if matches!(solver.status(), DeStatus::RejectedStep) {
            stats.error_test_failures += 1;
            // a non-finite stage (e.g. the RHS failed) gives a NaN error estimate, and the
            // crate's controller a NaN step: shrink by 4 and retry, as after a bad estimate
            let h_new = solver.h().abs();
            if h_new.is_nan() || h_new >= h_try.abs() {
                solver.set_h(0.25 * h_try);
            }
            d.check_step_size(solver.h(), t)?;
            continue;
        }
        let t_new = solver.t();
        if let Some(i) = solver.y().as_ref().iter().position(|v| !v.is_finite()) {
            // the crate accepts a step whose error estimate is NaN: undo it (restart from
            // the last good state) and retry with a quarter of the step, like a rejection
            let h_retry = 0.25 * h_try;
            if h_retry.abs() < d.h_min {
                return Err(failed(t, non_finite_state(i, t, t_new)));
            }
            let y_good = solver.y_prev().clone();
            solver
                .init(ode, t, t_end, &y_good)
                .map_err(|e| failed(t, format!("solver restart failed: {}", describe(&e))))?;
            solver.set_h(h_retry);
            stats.error_test_failures += 1;
            continue;
        }
        stats.steps += 1;
        y.copy_from_slice(solver.y().as_ref());
        d.accept(ode.system, t, t_new, &y)?;
        let at_end = t_end - t_new <= tiny;
        d.emit(t_new, at_end, &y, &mut buf, |ts, out| {
            let x = solver.interpolate(ts).map_err(|e| describe(&e))?;
            out.copy_from_slice(x.as_ref());
            Ok(())
        })?;
        if at_end || d.all_emitted() {
            return Ok(());
        }
        d.observe_step(stats.steps, t_new, 0)?;
        d.check_step_size(solver.h(), t_new)?;
    }
}
