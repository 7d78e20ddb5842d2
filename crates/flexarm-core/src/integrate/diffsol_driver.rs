//! The step loop that drives a diffsol solver and samples its dense output.
//!
//! * **Steps**: `OdeSolverMethod::step` is called repeatedly; each call takes one internal,
//!   error-controlled step (rejected attempts are retried inside the call).
//! * **Output**: every requested time `t_out[i]` inside the step just taken is read from the
//!   solver's own interpolant (`interpolate_inplace`: the BDF history polynomial, the
//!   SDIRK/ERK continuous extensions), so output times never shorten steps.
//! * **Stop time**: the last output time is set with `set_stop_time`, so the solver lands on it
//!   exactly and never evaluates `f` beyond it.
//! * **Max step**: diffsol 0.19 has no maximum step size. Before a step whose size `h` would
//!   exceed `max_step`, the driver sets a temporary stop time at `t + max_step`; diffsol then
//!   rescales the step to land there (for BDF via its proper history rescaling, keeping the
//!   order), reports `TstopReached`, and the driver re-arms the final stop time.
//! * **Failure**: a diffsol error, a step below `h_min`, a non-finite state, an
//!   `OdeSystem::check` error or `max_steps` reached end the loop with `Status::Failed`.

use std::ops::ControlFlow;

use diffsol::{
    NalgebraContext, OdeEquations, OdeSolverMethod, OdeSolverStopReason, Vector, VectorCommon,
};

use super::equations::{M, V};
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

/// Runs `solver` from its current state to `t_out.last()`.
pub(crate) fn drive<'a, Eqn, Sol, S>(solver: &mut Sol, system: &S, d: &mut Drive<'_, '_>) -> Status
where
    Eqn: OdeEquations<T = f64, V = V, M = M, C = NalgebraContext> + 'a,
    Sol: OdeSolverMethod<'a, Eqn>,
    S: OdeSystem + ?Sized,
{
    let Some(&t_end) = d.t_out.last() else {
        return Status::Complete;
    };
    let n = system.dim();
    let mut buf = V::zeros(n, NalgebraContext::default());
    let failed = |time: f64, reason: String| Status::Failed { time, reason };

    if let Err(e) = solver.set_stop_time(t_end) {
        return failed(d.t_last, format!("could not set the final stop time: {e}"));
    }
    loop {
        let (t, h) = {
            let st = solver.state();
            (st.t, st.h)
        };
        d.t_last = t;
        if solver.get_statistics().number_of_steps >= d.max_steps {
            return failed(
                t,
                format!(
                    "maximum number of steps ({}) reached at t = {t} s before t_end = {t_end} s",
                    d.max_steps
                ),
            );
        }
        if let Some(hmax) = d.max_step {
            // leave the last stretch to the final stop time (diffsol balances it there)
            if h > hmax && t + hmax < t_end - 2.0 * d.h_min {
                if let Err(e) = solver.set_stop_time(t + hmax) {
                    return failed(t, format!("could not limit the step to max_step: {e}"));
                }
            }
        }
        let reason = match solver.step() {
            Ok(r) => r,
            Err(e) => return failed(t, format!("solver error at t = {t} s: {e}")),
        };
        let t_new = solver.state().t;
        let y = solver.state().y.inner().as_slice();
        if let Some(i) = y.iter().position(|v| !v.is_finite()) {
            return failed(
                t,
                format!("state component {i} became non-finite (NaN or infinity) in the step from t = {t} s to {t_new} s"),
            );
        }
        if let Err(msg) = system.check(t_new, y) {
            return failed(
                t_new,
                format!("system check failed at t = {t_new} s: {msg}"),
            );
        }
        d.t_last = t_new;

        // dense output for every requested time inside (t, t_new]
        while d.next < d.t_out.len() && d.t_out[d.next] <= t_new {
            let ts = d.t_out[d.next];
            let flow = if ts == t_new {
                (d.sink)(ts, solver.state().y.inner().as_slice())
            } else {
                if let Err(e) = solver.interpolate_inplace(ts, &mut buf) {
                    return failed(t_new, format!("interpolation at t = {ts} s failed: {e}"));
                }
                let x = buf.inner().as_slice();
                if x.iter().any(|v| !v.is_finite()) {
                    return failed(
                        t_new,
                        format!("interpolated state at t = {ts} s is non-finite"),
                    );
                }
                (d.sink)(ts, x)
            };
            d.next += 1;
            if flow.is_break() {
                return Status::Stopped { time: ts };
            }
        }

        if matches!(reason, OdeSolverStopReason::TstopReached) {
            if t_new >= t_end || d.next >= d.t_out.len() {
                return Status::Complete;
            }
            // a max_step stop was reached: re-arm the final stop time
            if let Err(e) = solver.set_stop_time(t_end) {
                return failed(t_new, format!("could not set the final stop time: {e}"));
            }
        }
        if let Some(f) = d.on_step.as_mut() {
            let s = solver.get_statistics();
            if f(s.number_of_steps, t_new, s.number_of_linear_solver_setups).is_break() {
                return Status::Stopped { time: t_new };
            }
        }

        let h_next = solver.state().h;
        if h_next.is_nan() || h_next.abs() < d.h_min {
            return failed(
                t_new,
                format!(
                    "step size collapsed to {h_next:e} s (below {:e} s) at t = {t_new} s",
                    d.h_min
                ),
            );
        }
    }
}
