//! Time integration of `x' = f(t, x)` with diffsol's BDF, SDIRK and explicit Runge-Kutta
//! solvers and the high-order explicit pairs DOP853 and Verner 8(7) of `differential-equations`.
//!
//! A system implements [`OdeSystem`] (right-hand side, optional analytic Jacobian, optional
//! per-step check). [`integrate`] runs one [`Method`] from `t_out[0]` to the last output time
//! and returns the states at the requested times `t_out` (s), read from the solver's dense
//! output, with [`SolverStats`] and a [`Status`]. Bad input is an [`IntegrateError`];
//! numerical failure is `Ok(Solution)` with `Status::Failed` and the samples computed until
//! then. [`integrate_with`] streams the samples to an observer instead of collecting them.
//!
//! ```
//! use flexarm_core::integrate::{integrate, Method, OdeSystem, SolverOptions};
//!
//! struct Decay;
//! impl OdeSystem for Decay {
//!     fn dim(&self) -> usize { 1 }
//!     fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) { dx[0] = -x[0]; }
//! }
//! let sol = integrate(&Decay, Method::Esdirk34, &[1.0], &[0.0, 0.5, 1.0], &SolverOptions::default())
//!     .unwrap();
//! assert!(!sol.is_partial());
//! assert!((sol.states[2][0] - (-1.0f64).exp()).abs() < 1e-5);
//! ```
//!
//! See `docs/integrators.md` for the choice of diffsol, the methods' stability and the
//! measured costs.

#[cfg(feature = "cvode")]
mod cvode_context;
#[cfg(feature = "cvode")]
mod cvode_driver;
#[cfg(feature = "cvode")]
mod cvode_schur;
mod diffsol_driver;
mod drive;
mod equations;
mod erk_driver;
mod method;
mod options;
mod probe;
mod radau_state;
mod run;
mod solution;
mod stats;
mod system;

use std::ops::ControlFlow;

pub use method::{Method, ParseMethodError, CVODE_MISSING};
pub use options::{SolverOptions, MIN_RTOL};
pub use probe::{
    fastest, probe, probe_one, probe_one_into, Mark, ProbeCosts, ProbeResult, ProbeWindow,
};
pub use run::STEP_COLLAPSE;
pub use solution::{IntegrateError, RunReport, Solution, Status};
pub use stats::SolverStats;
pub use system::{finite_difference_jacobian, OdeSystem, FD_RELATIVE_STEP};

/// Integrates `system` with `method` from `t_out[0]` (where the state is `x0`) to the last
/// entry of `t_out` and returns the state at every requested time `t_out[i]` (s).
///
/// The samples come from the solver's own dense output (interpolation inside each step);
/// output times never shorten or add steps. `t_out` must be finite, strictly increasing and
/// have at least 2 entries; `x0` must be finite with length `system.dim()`; `options` must
/// pass [`SolverOptions::validate`]. Those violations are the only errors. A numerical failure
/// (step-size collapse below `STEP_COLLAPSE * max(|t0|, |t_end|, t_end - t0)`, a diffsol
/// error, a non-finite state, an `OdeSystem::check` error, `max_steps` exceeded, or a panic
/// inside the solver or the system) returns `Ok` with `Status::Failed` and the samples
/// reached before it.
pub fn integrate<S: OdeSystem + ?Sized>(
    system: &S,
    method: Method,
    x0: &[f64],
    t_out: &[f64],
    options: &SolverOptions,
) -> Result<Solution, IntegrateError> {
    run::run_collect(system, method, x0, t_out, options)
}

/// Like [`integrate`], but hands each sample `(t, x)` to `observer` as soon as it is computed
/// (starting with `(t_out[0], x0)`) instead of storing it. Returning `ControlFlow::Break(())`
/// ends the run with `Status::Stopped { time }`. The `x` slice is valid only during the call.
pub fn integrate_with<S, F>(
    system: &S,
    method: Method,
    x0: &[f64],
    t_out: &[f64],
    options: &SolverOptions,
    mut observer: F,
) -> Result<RunReport, IntegrateError>
where
    S: OdeSystem + ?Sized,
    F: FnMut(f64, &[f64]) -> ControlFlow<()>,
{
    run::run(system, method, x0, t_out, options, &mut observer, None)
}

#[cfg(test)]
mod tests;
