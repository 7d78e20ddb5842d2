//! What every step loop shares: the output times and the sink, the step observer, and the
//! checks and messages that end a run, so that the diffsol, `differential-equations` and
//! CVODE loops report the same failures in the same words.
//!
//! A loop calls, after each accepted step from `t` to `t_new`: [`Drive::accept`] (finite
//! state, [`OdeSystem::check`]), [`Drive::emit`] (every output time inside the step, from the
//! solver's dense output), [`Drive::observe_step`] (the step observer) and
//! [`Drive::check_step_size`] (the next step's size); and [`Drive::check_step_count`] before
//! each step. Each returns `Err(status)` when the run ends there.

use std::ops::ControlFlow;

use super::solution::Status;
use super::system::OdeSystem;

/// Receives each output sample `(t, x)`; `Break` stops the run.
pub(crate) type Sink<'o> = dyn FnMut(f64, &[f64]) -> ControlFlow<()> + 'o;

/// Called after each accepted step that does not end the run, with the accepted steps so
/// far, the time reached (s) and the LU factorizations so far; `Break` stops the run
/// (`Status::Stopped`). `auto`'s probe reads its checkpoints through it.
pub(crate) type OnStep<'o> = dyn FnMut(usize, f64, usize) -> ControlFlow<()> + 'o;

/// What the step loop needs besides the solver.
pub(crate) struct Drive<'c, 'o> {
    /// Requested output times (s), strictly increasing; `t_out[0]` was already delivered.
    pub t_out: &'c [f64],
    /// Upper bound on the step size (s).
    pub max_step: Option<f64>,
    /// Maximum number of accepted steps.
    pub max_steps: usize,
    /// Step size (s) below which the run is declared failed (step-size collapse).
    pub h_min: f64,
    /// Where samples go.
    pub sink: &'o mut Sink<'o>,
    /// Step observer, if any.
    pub on_step: Option<&'o mut OnStep<'o>>,
    /// Index of the next output time to deliver.
    pub next: usize,
    /// Time (s) of the last accepted step, kept up to date for failure reports.
    pub t_last: f64,
}

/// A run that failed at `time` (s) for `reason`.
pub(crate) fn failed(time: f64, reason: String) -> Status {
    Status::Failed { time, reason }
}

impl Drive<'_, '_> {
    /// The last output time (s), where the run ends.
    pub fn t_end(&self) -> f64 {
        self.t_out.last().copied().unwrap_or(f64::NAN)
    }

    /// Before a step from `t` (s): fails when `steps` accepted steps reach `max_steps`.
    pub fn check_step_count(&mut self, steps: usize, t: f64) -> Result<(), Status> {
        self.t_last = t;
        if steps < self.max_steps {
            return Ok(());
        }
        Err(failed(
            t,
            format!(
                "maximum number of steps ({}) reached at t = {t} s before t_end = {} s",
                self.max_steps,
                self.t_end()
            ),
        ))
    }

    /// The step from `t` to `t_new` (s) was accepted with state `y`: fails on a non-finite
    /// component or a failed [`OdeSystem::check`], and records `t_new` as reached.
    pub fn accept<S: OdeSystem + ?Sized>(
        &mut self,
        system: &S,
        t: f64,
        t_new: f64,
        y: &[f64],
    ) -> Result<(), Status> {
        if let Some(i) = y.iter().position(|v| !v.is_finite()) {
            return Err(failed(t, non_finite_state(i, t, t_new)));
        }
        if let Err(msg) = system.check(t_new, y) {
            return Err(failed(
                t_new,
                format!("system check failed at t = {t_new} s: {msg}"),
            ));
        }
        self.t_last = t_new;
        Ok(())
    }

    /// Delivers every output time inside the step that ended at `t_new` (s) with state `y`,
    /// and every one left when `at_end`: `y` itself at `t_new` and after it, otherwise
    /// `dense(ts, buf)`, the solver's dense output written into `buf`. Fails when the dense
    /// output fails or is non-finite; a sink's `Break` ends the run as `Stopped`.
    pub fn emit(
        &mut self,
        t_new: f64,
        at_end: bool,
        y: &[f64],
        buf: &mut [f64],
        mut dense: impl FnMut(f64, &mut [f64]) -> Result<(), String>,
    ) -> Result<(), Status> {
        while self.next < self.t_out.len() && (self.t_out[self.next] <= t_new || at_end) {
            let ts = self.t_out[self.next];
            let x: &[f64] = if ts >= t_new {
                y
            } else {
                if let Err(e) = dense(ts, buf) {
                    return Err(failed(
                        t_new,
                        format!("interpolation at t = {ts} s failed: {e}"),
                    ));
                }
                if buf.iter().any(|v| !v.is_finite()) {
                    return Err(failed(
                        t_new,
                        format!("interpolated state at t = {ts} s is non-finite"),
                    ));
                }
                buf
            };
            self.next += 1;
            if (self.sink)(ts, x).is_break() {
                return Err(Status::Stopped { time: ts });
            }
        }
        Ok(())
    }

    /// Whether every output time was delivered.
    pub fn all_emitted(&self) -> bool {
        self.next >= self.t_out.len()
    }

    /// Hands the step observer `steps` accepted steps, the time `t_new` (s) and `lu`
    /// factorizations; its `Break` ends the run as `Stopped`.
    pub fn observe_step(&mut self, steps: usize, t_new: f64, lu: usize) -> Result<(), Status> {
        if let Some(f) = self.on_step.as_mut() {
            if f(steps, t_new, lu).is_break() {
                return Err(Status::Stopped { time: t_new });
            }
        }
        Ok(())
    }

    /// Fails when the next step size `h` (s) at `t` is NaN or below `h_min`.
    pub fn check_step_size(&self, h: f64, t: f64) -> Result<(), Status> {
        if h.is_nan() || h.abs() < self.h_min {
            return Err(failed(
                t,
                format!(
                    "step size collapsed to {h:e} s (below {:e} s) at t = {t} s",
                    self.h_min
                ),
            ));
        }
        Ok(())
    }
}

/// The reason of a step that made state component `i` non-finite.
pub(crate) fn non_finite_state(i: usize, t: f64, t_new: f64) -> String {
    format!(
        "state component {i} became non-finite (NaN or infinity) in the step from t = {t} s to {t_new} s"
    )
}
