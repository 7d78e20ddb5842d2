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

use super::diffsol_driver::Drive;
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
    let (t0, t_end) = (d.t_out[0], d.t_out[d.t_out.len() - 1]);
    let failed = |time: f64, reason: String| Status::Failed { time, reason };
    let status = 'run: {
        if let Err(e) = solver.init(&ode, t0, t_end, &x0) {
            break 'run failed(t0, format!("solver setup failed: {}", describe(&e)));
        }
        // the end is reached when what is left is below a few ulps of t_end
        let tiny = 4.0 * f64::EPSILON * t_end.abs().max(t_end - t0);
        loop {
            let t = solver.t();
            d.t_last = t;
            if stats.steps >= d.max_steps {
                break 'run failed(
                    t,
                    format!(
                        "maximum number of steps ({}) reached at t = {t} s before t_end = {t_end} s",
                        d.max_steps
                    ),
                );
            }
            if t + solver.h() > t_end {
                solver.set_h(t_end - t);
            }
            let h_try = solver.h();
            match solver.step(&ode) {
                Ok(e) => {
                    stats.jacobian_evals += e.jacobian;
                    stats.lu_factorizations += e.decompositions;
                    stats.newton_iterations += e.newton;
                }
                Err(e) => {
                    break 'run failed(t, format!("solver error at t = {t} s: {}", describe(&e)))
                }
            }
            if matches!(solver.status(), DeStatus::RejectedStep) {
                stats.error_test_failures += 1;
                // a non-finite stage (e.g. the RHS failed) gives a NaN error estimate, and the
                // crate's controller a NaN step: shrink by 4 and retry, as after a bad estimate
                let h_new = solver.h().abs();
                if h_new.is_nan() || h_new >= h_try.abs() {
                    solver.set_h(0.25 * h_try);
                }
                let h = solver.h();
                if h.is_nan() || h.abs() < d.h_min {
                    break 'run failed(
                        t,
                        format!(
                            "step size collapsed to {h:e} s (below {:e} s) at t = {t} s",
                            d.h_min
                        ),
                    );
                }
                continue;
            }
            let t_new = solver.t();
            if let Some(i) = solver.y().as_ref().iter().position(|v| !v.is_finite()) {
                // the crate accepts a step whose error estimate is NaN: undo it (restart from
                // the last good state) and retry with a quarter of the step, like a rejection
                let h_retry = 0.25 * h_try;
                if h_retry.abs() < d.h_min {
                    break 'run failed(
                        t,
                        format!("state component {i} became non-finite (NaN or infinity) in the step from t = {t} s to {t_new} s"),
                    );
                }
                let y_good = solver.y_prev().clone();
                if let Err(e) = solver.init(&ode, t, t_end, &y_good) {
                    break 'run failed(t, format!("solver restart failed: {}", describe(&e)));
                }
                solver.set_h(h_retry);
                stats.error_test_failures += 1;
                continue;
            }
            stats.steps += 1;
            if let Err(msg) = system.check(t_new, solver.y().as_ref()) {
                break 'run failed(
                    t_new,
                    format!("system check failed at t = {t_new} s: {msg}"),
                );
            }
            d.t_last = t_new;
            let at_end = t_end - t_new <= tiny;
            while d.next < d.t_out.len() && (d.t_out[d.next] <= t_new || at_end) {
                let ts = d.t_out[d.next];
                let flow = if ts >= t_new {
                    (d.sink)(ts, solver.y().as_ref())
                } else {
                    let x = match solver.interpolate(ts) {
                        Ok(x) => x,
                        Err(e) => {
                            break 'run failed(
                                t_new,
                                format!("interpolation at t = {ts} s failed: {}", describe(&e)),
                            )
                        }
                    };
                    if x.as_ref().iter().any(|v| !v.is_finite()) {
                        break 'run failed(
                            t_new,
                            format!("interpolated state at t = {ts} s is non-finite"),
                        );
                    }
                    (d.sink)(ts, x.as_ref())
                };
                d.next += 1;
                if flow.is_break() {
                    break 'run Status::Stopped { time: ts };
                }
            }
            if at_end || d.next >= d.t_out.len() {
                break 'run Status::Complete;
            }
            if let Some(f) = d.on_step.as_mut() {
                if f(stats.steps, t_new, 0).is_break() {
                    break 'run Status::Stopped { time: t_new };
                }
            }
            let h_next = solver.h();
            if h_next.is_nan() || h_next.abs() < d.h_min {
                break 'run failed(
                    t_new,
                    format!(
                        "step size collapsed to {h_next:e} s (below {:e} s) at t = {t_new} s",
                        d.h_min
                    ),
                );
            }
        }
    };
    stats.rejected_steps = stats.error_test_failures;
    stats.rhs_evals = ode.rhs.get();
    (status, stats)
}
