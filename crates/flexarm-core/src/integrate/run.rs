//! Input validation, diffsol problem setup and method dispatch for one run.

use std::ops::ControlFlow;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::Instant;

use diffsol::{NalgebraLU, OdeBuilder, OdeSolverMethod, OdeSolverProblem, OdeSolverState, Tableau};

use differential_equations::methods::{Adaptive, ExplicitRungeKutta as DeErk, Ordinary};
use differential_equations::methods::{ImplicitRungeKutta, Radau};
use differential_equations::tolerance::Tolerance;

use super::diffsol_driver::drive;
use super::drive::{Drive, OnStep, Sink};
use super::equations::{Equations, M};
use super::erk_driver::drive_de;
use super::method::Method;
use super::options::SolverOptions;
use super::radau_state::{RunDim, RunVec};
use super::solution::{panic_message, IntegrateError, RunReport, Status};
use super::stats::SolverStats;
use super::system::OdeSystem;

/// Relative size of the step-collapse threshold: a step below
/// `STEP_COLLAPSE * max(|t0|, |t_end|, t_end - t0)` ends the run.
pub const STEP_COLLAPSE: f64 = 1e-14;

/// Checks the inputs of a run.
pub(crate) fn validate<S: OdeSystem + ?Sized>(
    system: &S,
    x0: &[f64],
    t_out: &[f64],
    options: &SolverOptions,
) -> Result<(), IntegrateError> {
    options.validate()?;
    if t_out.len() < 2 {
        return Err(IntegrateError::TooFewOutputTimes { len: t_out.len() });
    }
    if let Some(index) = t_out.iter().position(|t| !t.is_finite()) {
        return Err(IntegrateError::NonFiniteTime { index });
    }
    if let Some(index) = (1..t_out.len()).find(|&i| t_out[i] <= t_out[i - 1]) {
        return Err(IntegrateError::TimesNotIncreasing { index });
    }
    let n = system.dim();
    if n == 0 {
        return Err(IntegrateError::EmptySystem);
    }
    if x0.len() != n {
        return Err(IntegrateError::StateLength {
            expected: n,
            got: x0.len(),
        });
    }
    if let Some(index) = x0.iter().position(|v| !v.is_finite()) {
        return Err(IntegrateError::NonFiniteInitialState { index });
    }
    Ok(())
}

/// Validates, sets up and runs one integration, streaming samples into `sink`
/// (`t_out[0]` with `x0` first) and, if given, handing every accepted step to `on_step`.
pub(crate) fn run<'o, S: OdeSystem + ?Sized>(
    system: &S,
    method: Method,
    x0: &[f64],
    t_out: &[f64],
    options: &SolverOptions,
    sink: &'o mut Sink<'o>,
    on_step: Option<&'o mut OnStep<'o>>,
) -> Result<RunReport, IntegrateError> {
    validate(system, x0, t_out, options)?;
    let start = Instant::now();
    let (t0, t_end) = (t_out[0], t_out[t_out.len() - 1]);
    let h_min = (STEP_COLLAPSE * t0.abs().max(t_end.abs()).max(t_end - t0)).max(f64::EPSILON);

    let mut report = RunReport {
        samples: 0,
        stats: SolverStats::default(),
        status: Status::Complete,
    };
    let finish = |mut report: RunReport| {
        report.stats.wall_time_s = start.elapsed().as_secs_f64();
        report
    };

    // the first sample is the initial state; f must be finite there
    report.samples = 1;
    if sink(t0, x0).is_break() {
        report.status = Status::Stopped { time: t0 };
        return Ok(finish(report));
    }
    let mut dx = vec![0.0; x0.len()];
    system.rhs(t0, x0, &mut dx);
    report.stats.rhs_evals = 1;
    if let Some(i) = dx.iter().position(|v| !v.is_finite()) {
        report.status = Status::Failed {
            time: t0,
            reason: format!("f(t0, x0) component {i} is non-finite"),
        };
        return Ok(finish(report));
    }

    let mut d = Drive {
        t_out,
        max_step: options.max_step,
        max_steps: options.max_steps,
        h_min,
        sink,
        on_step,
        next: 1,
        t_last: t0,
    };
    if let Some(solver) = DeMethod::of(method) {
        let outcome = catch_unwind(AssertUnwindSafe(|| solver.run(system, x0, options, &mut d)));
        return Ok(finish(absorb_outcome(report, outcome, &d)));
    }

    #[cfg(feature = "cvode")]
    if method == Method::Adams {
        let outcome = catch_unwind(AssertUnwindSafe(|| {
            super::cvode_driver::drive_cvode(system, x0, options, &mut d)
        }));
        return Ok(finish(absorb_outcome(report, outcome, &d)));
    }

    let mut problem = OdeBuilder::<M>::new()
        .t0(t0)
        .h0(1.0)
        .rtol(options.rtol)
        .atol([options.atol])
        .build_from_eqn(Equations::new(system, x0))
        .map_err(|e| IntegrateError::Setup(e.to_string()))?;
    problem.ode_options.min_timestep = h_min;
    problem.ode_options.max_number_timesteps = usize::MAX;

    let first_step = |h_est: f64| {
        let h = options.initial_step.unwrap_or(h_est);
        let h = if h.is_finite() && h > 0.0 {
            h
        } else {
            1e-6 * (t_end - t0)
        };
        h.min(options.max_step.unwrap_or(f64::INFINITY))
            .min(t_end - t0)
    };
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        dispatch(&problem, system, method, first_step, &mut d)
    }));
    let (status, diffsol_stats) = match outcome {
        Ok(Ok(pair)) => pair,
        Ok(Err(msg)) => (
            Status::Failed {
                time: d.t_last,
                reason: format!("solver setup failed: {msg}"),
            },
            None,
        ),
        Err(payload) => (
            Status::Failed {
                time: d.t_last,
                reason: format!(
                    "internal panic in the solver or the system: {}",
                    panic_message(payload.as_ref())
                ),
            },
            None,
        ),
    };
    report.samples = d.next;
    report.status = status;
    if let Some(s) = diffsol_stats {
        report.stats.absorb_diffsol(&s);
    }
    report.stats.rhs_evals += problem.eqn.counters.rhs.get();
    report.stats.jacobian_evals = problem.eqn.counters.jacobian.get();
    Ok(finish(report))
}

type DiffsolStats = diffsol::ode_solver::OdeSolverStatistics;

/// `report` (with the initial right-hand-side call counted) completed by the outcome of a
/// driver that returns its own counts; a caught panic is a failure at the last good time.
fn absorb_outcome(
    mut report: RunReport,
    outcome: std::thread::Result<(Status, SolverStats)>,
    d: &Drive<'_, '_>,
) -> RunReport {
    let (status, stats) = match outcome {
        Ok(pair) => pair,
        Err(payload) => (
            Status::Failed {
                time: d.t_last,
                reason: format!(
                    "internal panic in the solver or the system: {}",
                    panic_message(payload.as_ref())
                ),
            },
            SolverStats::default(),
        ),
    };
    report.samples = d.next;
    report.status = status;
    let rhs0 = report.stats.rhs_evals;
    report.stats = stats;
    report.stats.rhs_evals += rhs0;
    report
}

/// The methods from the `differential-equations` crate.
#[derive(Clone, Copy)]
enum DeMethod {
    Vern8,
    Vern9,
    Radau5,
}

impl DeMethod {
    fn of(method: Method) -> Option<Self> {
        match method {
            Method::Vern8 => Some(Self::Vern8),
            Method::Vern9 => Some(Self::Vern9),
            Method::Radau5 => Some(Self::Radau5),
            _ => None,
        }
    }

    /// Configures the crate's solver from `options` and runs the step loop.
    fn run<S: OdeSystem + ?Sized>(
        self,
        system: &S,
        x0: &[f64],
        options: &SolverOptions,
        d: &mut Drive<'_, '_>,
    ) -> (Status, SolverStats) {
        let (t0, t_end) = (d.t_out[0], d.t_out[d.t_out.len() - 1]);
        // h0 = 0 lets the crate estimate the first step (Hairer-Norsett-Wanner II.4)
        let h0 = options.initial_step.map_or(0.0, |h| {
            h.min(options.max_step.unwrap_or(f64::INFINITY))
                .min(t_end - t0)
        });
        let h_max = options.max_step.unwrap_or(f64::INFINITY);
        macro_rules! configure {
            ($solver:expr) => {
                $solver
                    .rtol(options.rtol)
                    .atol(options.atol)
                    .h0(h0)
                    .h_max(h_max)
                    .max_steps(usize::MAX)
            };
        }
        match self {
            Self::Vern8 => {
                let s =
                    configure!(DeErk::<Ordinary, Adaptive, f64, Vec<f64>, 8, 13, 21>::rkv878e());
                drive_de(s, system, x0.to_vec(), d)
            }
            Self::Vern9 => {
                let s =
                    configure!(DeErk::<Ordinary, Adaptive, f64, Vec<f64>, 9, 16, 21>::rkv988e());
                drive_de(s, system, x0.to_vec(), d)
            }
            Self::Radau5 => {
                // the solver's work vectors are sized by `RunVec::zeros()` (radau_state.rs),
                // and a scalar tolerance would be transformed once per component by the crate
                let n = x0.len();
                let _dim = RunDim::set(n);
                let s = ImplicitRungeKutta::<Ordinary, Radau, f64, RunVec, 5, 3, 3>::radau5()
                    .rtol(Tolerance::Vector(vec![options.rtol; n]))
                    .atol(Tolerance::Vector(vec![options.atol; n]))
                    .h0(h0)
                    .h_max(h_max)
                    .max_steps(usize::MAX);
                drive_de(s, system, RunVec(x0.to_vec()), d)
            }
        }
    }
}

/// Creates the solver for `method` (with the first step from `first_step(diffsol_estimate)`)
/// and runs the step loop.
fn dispatch<S: OdeSystem + ?Sized>(
    problem: &OdeSolverProblem<Equations<'_, S>>,
    system: &S,
    method: Method,
    first_step: impl Fn(f64) -> f64,
    d: &mut Drive<'_, '_>,
) -> Result<(Status, Option<DiffsolStats>), String> {
    let err = |e: diffsol::DiffsolError| e.to_string();
    macro_rules! go {
        ($solver:expr) => {{
            let mut solver = $solver.map_err(err)?;
            let status = drive(&mut solver, system, d);
            Ok((status, Some(solver.get_statistics().clone())))
        }};
    }
    match method {
        Method::Bdf => {
            let mut state = problem.bdf_state::<NalgebraLU<f64>>().map_err(err)?;
            *state.as_mut().h = first_step(state.as_ref().h);
            go!(problem.bdf_solver::<NalgebraLU<f64>>(state))
        }
        Method::Esdirk34 | Method::TrBdf2 => {
            let tableau = if method == Method::Esdirk34 {
                Tableau::<f64>::esdirk34()
            } else {
                Tableau::<f64>::tr_bdf2()
            };
            let mut state = problem
                .rk_state_and_consistent::<NalgebraLU<f64>>(&tableau)
                .map_err(err)?;
            *state.as_mut().h = first_step(state.as_ref().h);
            go!(problem.sdirk_solver::<NalgebraLU<f64>, _>(state, tableau))
        }
        Method::Tsit45 => {
            let tableau = Tableau::<f64>::tsit45();
            let mut state = problem.rk_state(&tableau).map_err(err)?;
            *state.as_mut().h = first_step(state.as_ref().h);
            go!(problem.explicit_rk_solver(state, tableau))
        }
        Method::Vern8 | Method::Vern9 | Method::Radau5 => {
            Err(format!("{method} is not a diffsol method"))
        }
        #[cfg(feature = "cvode")]
        Method::Adams => Err(format!("{method} is not a diffsol method")),
    }
}

/// `run` collecting every sample into vectors.
pub(crate) fn run_collect<S: OdeSystem + ?Sized>(
    system: &S,
    method: Method,
    x0: &[f64],
    t_out: &[f64],
    options: &SolverOptions,
) -> Result<super::Solution, IntegrateError> {
    let mut times = Vec::with_capacity(t_out.len());
    let mut states = Vec::with_capacity(t_out.len());
    let mut sink = |t: f64, x: &[f64]| {
        times.push(t);
        states.push(x.to_vec());
        ControlFlow::Continue(())
    };
    let report = run(system, method, x0, t_out, options, &mut sink, None)?;
    Ok(super::Solution {
        times,
        states,
        stats: report.stats,
        status: report.status,
    })
}
