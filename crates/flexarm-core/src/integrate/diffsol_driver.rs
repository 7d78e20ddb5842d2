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

use diffsol::{
    NalgebraContext, OdeEquations, OdeSolverMethod, OdeSolverStopReason, Vector, VectorCommon,
};

use super::drive::{failed, Drive};
use super::equations::{M, V};
use super::solution::Status;
use super::system::OdeSystem;

/// Runs `solver` from its current state to `t_out.last()`.
pub(crate) fn drive<'a, Eqn, Sol, S>(solver: &mut Sol, system: &S, d: &mut Drive<'_, '_>) -> Status
where
    Eqn: OdeEquations<T = f64, V = V, M = M, C = NalgebraContext> + 'a,
    Sol: OdeSolverMethod<'a, Eqn>,
    S: OdeSystem + ?Sized,
{
    match steps(solver, system, d) {
        Ok(()) => Status::Complete,
        Err(status) => status,
    }
}

/// The loop of [`drive`]: `Ok` when the run is complete, otherwise how it ended.
fn steps<'a, Eqn, Sol, S>(solver: &mut Sol, system: &S, d: &mut Drive<'_, '_>) -> Result<(), Status>
where
    Eqn: OdeEquations<T = f64, V = V, M = M, C = NalgebraContext> + 'a,
    Sol: OdeSolverMethod<'a, Eqn>,
    S: OdeSystem + ?Sized,
{
    let Some(&t_end) = d.t_out.last() else {
        return Ok(());
    };
    let n = system.dim();
    let mut dense = V::zeros(n, NalgebraContext::default());
    let mut buf = vec![0.0; n];

    solver
        .set_stop_time(t_end)
        .map_err(|e| failed(d.t_last, format!("could not set the final stop time: {e}")))?;
    loop {
        let (t, h) = {
            let st = solver.state();
            (st.t, st.h)
        };
        d.check_step_count(solver.get_statistics().number_of_steps, t)?;
        if let Some(hmax) = d.max_step {
            // leave the last stretch to the final stop time (diffsol balances it there)
            if h > hmax && t + hmax < t_end - 2.0 * d.h_min {
                solver
                    .set_stop_time(t + hmax)
                    .map_err(|e| failed(t, format!("could not limit the step to max_step: {e}")))?;
            }
        }
        let reason = solver
            .step()
            .map_err(|e| failed(t, format!("solver error at t = {t} s: {e}")))?;
        let t_new = solver.state().t;
        let y = solver.state().y.inner().as_slice();
        d.accept(system, t, t_new, y)?;
        d.emit(t_new, false, y, &mut buf, |ts, out| {
            solver
                .interpolate_inplace(ts, &mut dense)
                .map_err(|e| e.to_string())?;
            out.copy_from_slice(dense.inner().as_slice());
            Ok(())
        })?;

        if matches!(reason, OdeSolverStopReason::TstopReached) {
            if t_new >= t_end || d.all_emitted() {
                return Ok(());
            }
            // a max_step stop was reached: re-arm the final stop time
            solver
                .set_stop_time(t_end)
                .map_err(|e| failed(t_new, format!("could not set the final stop time: {e}")))?;
        }
        let s = solver.get_statistics();
        d.observe_step(s.number_of_steps, t_new, s.number_of_linear_solver_setups)?;
        d.check_step_size(solver.state().h, t_new)?;
    }
}
