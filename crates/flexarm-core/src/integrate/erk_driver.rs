//! The step loop for the high-order explicit Runge-Kutta pair of the `differential-equations`
//! crate (Verner 8(7)), with the same output, statistics and failure semantics as the diffsol
//! loop (`diffsol_driver.rs`).
//!
//! * **Steps**: `OrdinaryNumericalMethod::step` makes one attempt; a rejected attempt leaves
//!   the state and shrinks `h`, and is counted in `rejected_steps`.
//! * **Output**: every requested time inside the step just taken is read from the method's
//!   own continuous extension (`Interpolation::interpolate`, order 8). The crate computes the
//!   8 extra stages of the extension on every accepted step; they are counted in `rhs_evals`.
//! * **Stop time**: the step is shortened to land exactly on the last output time.
//! * **Max step**: the crate's `h_max`.
//! * **Stiffness test**: the crate raises `Stiffness` after 100 rejected attempts in a row;
//!   that is a failure.
//! * **Failure**: a crate error, a step below `h_min`, a non-finite state, an
//!   `OdeSystem::check` error or `max_steps` reached end the loop with `Status::Failed`.

use std::cell::Cell;

use differential_equations::error::Error;
use differential_equations::interpolate::Interpolation;
use differential_equations::ode::{OrdinaryNumericalMethod, ODE};
use differential_equations::status::Status as DeStatus;

use super::diffsol_driver::Drive;
use super::solution::Status;
use super::stats::SolverStats;
use super::system::OdeSystem;

/// An [`OdeSystem`] seen by the crate, counting right-hand-side calls.
pub(crate) struct Counted<'s, S: OdeSystem + ?Sized> {
    system: &'s S,
    pub rhs: Cell<usize>,
}

impl<'s, S: OdeSystem + ?Sized> Counted<'s, S> {
    pub fn new(system: &'s S) -> Self {
        Self {
            system,
            rhs: Cell::new(0),
        }
    }
}

impl<S: OdeSystem + ?Sized> ODE<f64, Vec<f64>> for Counted<'_, S> {
    fn diff(&self, t: f64, y: &Vec<f64>, dydt: &mut Vec<f64>) {
        self.rhs.set(self.rhs.get() + 1);
        self.system.rhs(t, y, dydt);
    }
}

/// A crate error in words (its `Display` needs a displayable state).
fn describe(e: &Error<f64, Vec<f64>>) -> String {
    match e {
        Error::BadInput { msg } => format!("bad input: {msg}"),
        Error::MaxSteps { t, .. } => format!("step limit of the method reached at t = {t} s"),
        Error::StepSize { t, .. } => format!("step size became too small at t = {t} s"),
        Error::Stiffness { t, .. } => {
            format!("100 rejected steps in a row (stiffness) at t = {t} s")
        }
        other => format!("{other:?}"),
    }
}

/// Runs `solver` (configured with tolerances and `h_max`) from `(t_out[0], x0)` to the last
/// output time. Returns the status and the counts (no wall time).
pub(crate) fn drive_erk<S, M>(
    mut solver: M,
    system: &S,
    x0: &[f64],
    d: &mut Drive<'_, '_>,
) -> (Status, SolverStats)
where
    S: OdeSystem + ?Sized,
    M: OrdinaryNumericalMethod<f64, Vec<f64>> + Interpolation<f64, Vec<f64>>,
{
    let ode = Counted::new(system);
    let mut stats = SolverStats::default();
    let (t0, t_end) = (d.t_out[0], d.t_out[d.t_out.len() - 1]);
    let failed = |time: f64, reason: String| Status::Failed { time, reason };
    let status = 'run: {
        if let Err(e) = solver.init(&ode, t0, t_end, &x0.to_vec()) {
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
                Ok(_) => {}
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
            if let Some(i) = solver.y().iter().position(|v| !v.is_finite()) {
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
            let y = solver.y();
            if let Err(msg) = system.check(t_new, y) {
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
                    (d.sink)(ts, solver.y())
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
                    if x.iter().any(|v| !v.is_finite()) {
                        break 'run failed(
                            t_new,
                            format!("interpolated state at t = {ts} s is non-finite"),
                        );
                    }
                    (d.sink)(ts, &x)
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
