//! `simulation.method = "auto"`: which method a run uses, chosen by probing the candidates on
//! the run itself ([`auto_method_probe`]), with the spectral rule [`auto_method`] as fallback.
//!
//! The probe is a race over one common stretch of simulated time, in counted work (so the
//! choice is deterministic). Every probe run is a whole run (the run's output times and
//! observer, [`ProbeSink`]), so a probe run that completes is the run itself, and once one
//! has completed no other candidate is probed (a run that is done costs nothing more; any
//! other would). The first candidate ([`auto_candidates`]: `bdf`, cheap per step and the
//! usual winner, or `adams` in builds with the `cvode` feature, or `esdirk34` above the
//! stiffness index [`AUTO_STIFF_FIRST`], where only it and `bdf` race) runs from t0
//! to [`AUTO_PROBE_STEPS`] accepted steps (the checkpoint, past the start-up of its
//! step-size and order control) and stops at twice as many; the time between is the window,
//! and its rate the simulated time per unit of work over it. A long run grows the window
//! ([`AUTO_PROBE_SHARE`]); on a short one ([`AUTO_SHORT_RUN`]) the first candidate runs on
//! to the end and is used. Every later candidate runs from t0 through the same window of time
//! and is dropped as soon as it is behind: when its work inside the window passes the best
//! candidate's work over it, or its work at a time passes [`AUTO_STARTUP_ALLOWANCE`] times
//! the best candidate's work at that time (at least [`AUTO_PACE_FLOOR`] of its work to the
//! window's end) or its whole work. One with a clear lead over the window ([`AUTO_RUN_ON`])
//! runs on to the end. The candidate with the highest rate is used (the first unless another
//! is ahead by more than [`AUTO_SWITCH_MARGIN`]); unless its probe
//! completed, the run starts again from t0 (the probe is not continued), so `auto` costs the
//! probe's work plus, then, the chosen method's own run.

use std::ops::ControlFlow;

use super::arm_system::{run_kernel, ArmSystem};
use super::initial::InitialState;
use crate::control::Controller;
use crate::integrate::{
    fastest, probe_one_into, Mark, Method, ProbeCosts, ProbeResult, ProbeWindow, SolverOptions,
};
use crate::model::arm::ArmModel;

/// The spectral rule `auto` falls back on when every probe fails: explicit Tsit45 when the fastest locked-joint mode does not limit
/// its step, ESDIRK34 otherwise. An explicit step is stable for about `h < 3 / omega_max`;
/// a fourth-order step that meets `rtol` on the joint motion (time scale about 1 s) is
/// about `h_acc = rtol^(1/4)` s, and an implicit step costs about five explicit ones,
/// so the explicit method wins while `omega_max < 15 / h_acc`.
pub fn auto_method(model: &ArmModel, q0: &[f64], rtol: f64) -> Method {
    if stiffness_index(model, q0, rtol) < AUTO_EXPLICIT_FIRST {
        Method::Tsit45
    } else {
        Method::Esdirk34
    }
}

/// `omega_max h_acc`: the fastest locked-joint mode (rad/s) at `q0` times the step
/// `h_acc = rtol^(1/4)` (s) of a fourth-order method that meets `rtol` on the joint motion;
/// infinite if the linearization fails.
pub fn stiffness_index(model: &ArmModel, q0: &[f64], rtol: f64) -> f64 {
    let omega_max = model
        .dynamics
        .linearize_locked(q0)
        .map(|l| l.omega.iter().fold(0.0_f64, |a, w| a.max(w.abs())))
        .unwrap_or(f64::INFINITY);
    omega_max * rtol.powf(0.25)
}

/// Below this [`stiffness_index`] no mode limits an explicit step (see [`auto_method`]):
/// `rk` is probed first (a rigid arm: index 0). The benchmark set has none (18.6 and up).
pub const AUTO_EXPLICIT_FIRST: f64 = 15.0;

/// Above this [`stiffness_index`], `esdirk34` is probed first (it sets the window), `bdf`
/// second, and no other ([`auto_candidates`]).
/// The benchmark set has 19 to 186 where `bdf` wins and 445 to 1 407 where `esdirk34` does
/// (`examples/probe_cases.rs` prints it); the geometric middle of the gap, rounded.
pub const AUTO_STIFF_FIRST: f64 = 300.0;

/// When the first candidate's window rate, or its mean pace since t0, predicts a whole run
/// of at most this many times its probe work so far, the run is short: probing the others
/// costs two to three times the first probe (the benchmark set), more than they can save,
/// so the first candidate runs on to the end and is used. (The mean pace is the better
/// guess when the window caught a slow stretch: on the x1000 stiffness move, `esdirk34`'s
/// window after a failed Newton iteration predicted 77 x its probe work, its mean pace
/// 2.3 x; `integrate::tests::probe`.)
pub const AUTO_SHORT_RUN: f64 = 30.0;

/// The candidates `auto` probes for a run from `q0` at `rtol`, in the order probed (the
/// first sets the window), by the [`stiffness_index`]:
///
/// * above [`AUTO_STIFF_FIRST`]: `esdirk34`, `bdf`. An explicit step is held about 100 x
///   below the accurate one there, and `adams`'s stability region is as small: on the
///   benchmark set's three such runs `rk` costs 4 to 330 x and `adams` 1.5 to 100 x the
///   counted work of `esdirk34`, yet over the probe's first steps (before the stiffness has
///   built up) both can look ahead of it (the 3-mode move, `docs/integrators.md`).
/// * below [`AUTO_EXPLICIT_FIRST`]: `rk`, then (`cvode` feature) `adams`, `bdf`, `esdirk34`.
/// * between: (`cvode` feature) `adams`, then `bdf`, `esdirk34`, `rk`. `adams` was the
///   fastest method on the benchmark set's 10 runs there before the forward function was
///   fused; with it `rk` is faster on three short ones (open-loop torques, the centred move,
///   the x1 stiffness move: docs/integrators.md), which the weights do not yet see.
pub fn auto_candidates(model: &ArmModel, q0: &[f64], rtol: f64) -> &'static [Method] {
    use Method::{Bdf, Esdirk34, Tsit45};
    let index = stiffness_index(model, q0, rtol);
    if index > AUTO_STIFF_FIRST {
        return &[Esdirk34, Bdf];
    }
    #[cfg(feature = "cvode")]
    let (rigid, middle): (&[Method], &[Method]) = (
        &[Tsit45, Method::Adams, Bdf, Esdirk34],
        &[Method::Adams, Bdf, Esdirk34, Tsit45],
    );
    #[cfg(not(feature = "cvode"))]
    let (rigid, middle): (&[Method], &[Method]) =
        (&[Tsit45, Bdf, Esdirk34], &[Bdf, Esdirk34, Tsit45]);
    if index < AUTO_EXPLICIT_FIRST {
        rigid
    } else {
        middle
    }
}

/// Accepted steps of the first candidate before its checkpoint (it stops at twice as many).
pub const AUTO_PROBE_STEPS: usize = 150;

/// The first candidate's window grows (doubling its step counts) while the probe run has
/// spent at most half of this share of the whole run's work its rate predicts.
pub const AUTO_PROBE_SHARE: f64 = 0.01;

/// A later candidate may spend this many times the best candidate's work to its window's
/// end, and this many times the best's work at the same time ([`AUTO_PACE_FLOOR`]), before
/// it is dropped (its start-up is not rated but costs).
pub const AUTO_STARTUP_ALLOWANCE: f64 = 3.0;

/// How many methods `auto` may probe: 3, or 4 with the `cvode` feature (`adams`).
pub const AUTO_CANDIDATE_COUNT: usize = if cfg!(feature = "cvode") { 4 } else { 3 };

/// The methods `auto` may probe ([`auto_candidates`] picks and orders them per run): `bdf`,
/// `esdirk34`, `rk`, and `adams` in builds with the `cvode` feature, so that `auto` can pick
/// differently there.
pub const AUTO_CANDIDATES: [Method; AUTO_CANDIDATE_COUNT] = [
    Method::Bdf,
    Method::Esdirk34,
    Method::Tsit45,
    #[cfg(feature = "cvode")]
    Method::Adams,
];

/// The probe's work weights for a model with `n` coordinates (state dimension 2n), in
/// right-hand-side evaluations. Measured by `examples/probe_weights.rs` (one command, see
/// docs/integrators.md; it prints these constants), on the 13 cases of the benchmark set
/// with the compiled kernels (the fused forward function, the Jacobian solved in its tape),
/// thread CPU time, median of 5; the mean of two runs at load average 1.4 to 2.5:
///
/// * Jacobian: `11.6 + 0.52 n`. The state Jacobian timed directly on the run's states (400
///   per case) over the RHS timed the same way: 13.4 to 17.3 RHS at n = 6 on the moves (the
///   controlled ones at the top), 18.4 at n = 14; a line fitted by least squares.
/// * LU setup of the 2n x 2n Newton matrix: `1.33 + (2n)^3 / 20400`: `I - h J` formed and
///   LU-factorised (nalgebra), timed the same way: 1.2 to 1.5 RHS at n = 6 on the moves, 2.35 at n = 14.
/// * Per accepted step, the integrator's own work (everything but the RHS, the Jacobians and
///   the LU setups: history update, Newton solves, error norms, dense output): 1.63 RHS for
///   diffsol's BDF, 4.07 for its ESDIRK34 (used for the other implicit Runge-Kutta methods
///   too), 0.76 for `rk` (used for the other explicit methods), 1.92 for CVODE's Adams. Each
///   candidate's whole run timed; what is left after its RHS, Jacobians and LU setups at the
///   weights above, per step, fitted by least squares over the cases (relative residuals).
///   With the weights of each run the counted work of every one of the 52 runs is within
///   1.29 x and 1.40 x of its measured time in RHS units (the weights measured before the
///   forward function was fused: 1.45 x and 1.59 x). The RHS is cheaper than when those were
///   measured (0.38 to 0.43 us at n = 6 against 0.48 to 0.56), so in its units a Jacobian and
///   a step are dearer.
pub fn auto_probe_costs(n: usize) -> ProbeCosts {
    let m = 2.0 * n as f64;
    ProbeCosts {
        jacobian: 11.6 + 0.52 * n as f64,
        lu: 1.33 + m * m * m / 20_400.0,
        step_bdf: 1.63,
        step_sdirk: 4.07,
        step_explicit: 0.76,
        step_adams: 1.92,
    }
}

/// A later candidate is used instead of the first (the one that set the window) only when
/// its rate is more than this factor above the first's: on a near tie the first, the one
/// the order of [`auto_candidates`] expects to win, is kept, so that the pick does not flip
/// with the uncertainty of the weights ([`auto_probe_costs`]; two runs of
/// `examples/probe_weights.rs` minutes apart differ by 6 % on `bdf`'s step weight and 30 %
/// on `rk`'s). On the benchmark set in the default build, `rk` leads `bdf` over the window
/// by 1.3 to 4.9 % on three runs, where it costs 0.96 to 1.09 x `bdf` over the whole run
/// (`bdf` kept), and by 6.8 and 9.7 % on two, where it costs 0.81 and 0.97 x (`rk` used).
pub const AUTO_SWITCH_MARGIN: f64 = 1.05;

/// A later candidate is dropped when its work at a time passes [`AUTO_STARTUP_ALLOWANCE`]
/// times the best candidate's work at that time, or that times this share of the best
/// candidate's work to its window's end, whichever is more.
pub const AUTO_PACE_FLOOR: f64 = 0.3;

/// A later candidate that is ahead at the window's end with at most this share of the best
/// candidate's work over the window (a lead of 2 x or more) is not stopped but runs on to
/// the end: if it is chosen its probe is the run.
pub const AUTO_RUN_ON: f64 = 0.5;

/// Where the samples of `auto`'s probe runs go: every probe run is a whole run (output
/// times and sink of the run), so one that completes and is chosen need not run again.
pub trait ProbeSink {
    /// One output sample of the current probe run; as the sink of `integrate_with`.
    fn sample(&mut self, t: f64, x: &[f64]) -> ControlFlow<()>;
    /// The current probe run ended with `result`; the next one starts from t0.
    fn finished(&mut self, result: &ProbeResult);
}

impl ProbeSink for () {
    fn sample(&mut self, _: f64, _: &[f64]) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
    fn finished(&mut self, _: &ProbeResult) {}
}

/// Probes the methods of [`AUTO_CANDIDATES`] on the run from `init` over `[0, end_time]`
/// (s) with the run's solver options (same system, tolerances and span), as the module
/// documentation describes; the results in the order probed ([`auto_candidates`]; a
/// candidate dropped before its window ends, or not run, has no rate). The controller is
/// reset before each probe run and after the last.
pub fn auto_probe<C: Controller + ?Sized>(
    model: &ArmModel,
    controller: &C,
    init: &InitialState,
    end_time: f64,
    solver: &SolverOptions,
) -> Vec<ProbeResult> {
    auto_probe_into(model, controller, init, &[0.0, end_time], solver, &mut ())
}

/// [`auto_probe`] with the run's output times `t_out` (from 0 s) and its samples handed to
/// `sink` (see [`ProbeSink`]).
pub fn auto_probe_into<C: Controller + ?Sized>(
    model: &ArmModel,
    controller: &C,
    init: &InitialState,
    t_out: &[f64],
    solver: &SolverOptions,
    sink: &mut dyn ProbeSink,
) -> Vec<ProbeResult> {
    let system = ArmSystem::new(&model.dynamics, controller)
        .with_link1_torsion(model.link1_torsion.as_ref())
        .with_kernel(run_kernel(model));
    let x0: Vec<f64> = init.q.iter().chain(&init.qd).copied().collect();
    let costs = auto_probe_costs(model.dof());
    let mut results: Vec<ProbeResult> = Vec::with_capacity(AUTO_CANDIDATES.len());
    for &m in auto_candidates(model, &init.q, solver.rtol) {
        // a probe that completed the run is the run: any other costs more than nothing
        if results.iter().any(|r| r.run_stats.is_some()) {
            results.push(ProbeResult::skipped(m));
            continue;
        }
        // the best so far sets the window and the budgets
        let best = results.iter().filter(|r| r.rate.is_some()).max_by(|a, b| {
            a.rate
                .partial_cmp(&b.rate)
                .unwrap_or(std::cmp::Ordering::Equal)
        });
        let window = match best.and_then(|b| b.window.map(|w| (b, w))) {
            // (a best candidate that completed the run ended the probing above)
            Some((b, ([t1, t2], window_work))) => ProbeWindow {
                start: Mark::Time(t1),
                end: Mark::Time(t2),
                budget: AUTO_STARTUP_ALLOWANCE * b.window_end_work,
                window_budget: window_work,
                grow_share: 0.0,
                run_on: AUTO_RUN_ON,
                pace: &b.profile,
                pace_allowance: AUTO_STARTUP_ALLOWANCE,
                pace_floor: AUTO_PACE_FLOOR * b.window_end_work,
                run_on_short: 0.0,
            },
            None => ProbeWindow {
                grow_share: AUTO_PROBE_SHARE,
                run_on_short: AUTO_SHORT_RUN,
                ..ProbeWindow::steps(AUTO_PROBE_STEPS)
            },
        };
        controller.reset();
        let mut forward = |t: f64, x: &[f64]| sink.sample(t, x);
        let r = probe_one_into(
            &system,
            m,
            &x0,
            t_out,
            solver,
            &window,
            &costs,
            &mut forward,
        );
        sink.finished(&r);
        results.push(r);
    }
    controller.reset();
    results
}

/// The `auto` choice for one run: the candidate of [`auto_probe`] whose probe completed the
/// run, else the one with the highest rate; deterministic. Falls back on [`auto_method`] if every probe fails. Returns the method,
/// the probe's wall time (s) and its results.
pub fn auto_method_probe<C: Controller + ?Sized>(
    model: &ArmModel,
    controller: &C,
    init: &InitialState,
    end_time: f64,
    solver: &SolverOptions,
) -> (Method, f64, Vec<ProbeResult>) {
    auto_method_probe_into(model, controller, init, &[0.0, end_time], solver, &mut ())
}

/// [`auto_method_probe`] with the run's output times and a sink ([`auto_probe_into`]).
pub fn auto_method_probe_into<C: Controller + ?Sized>(
    model: &ArmModel,
    controller: &C,
    init: &InitialState,
    t_out: &[f64],
    solver: &SolverOptions,
    sink: &mut dyn ProbeSink,
) -> (Method, f64, Vec<ProbeResult>) {
    let start = std::time::Instant::now();
    let results = auto_probe_into(model, controller, init, t_out, solver, sink);
    let method = if let Some(done) = results.iter().find(|r| r.run_stats.is_some()) {
        done.method
    } else if results.iter().all(|r| r.rate.is_none()) {
        auto_method(model, &init.q, solver.rtol)
    } else {
        let best = fastest(&results, Method::Esdirk34);
        let rate = |m: Method| results.iter().find(|r| r.method == m).and_then(|r| r.rate);
        match (results.first(), rate(best)) {
            (Some(first), Some(b)) if first.rate.is_some_and(|f| b <= AUTO_SWITCH_MARGIN * f) => {
                first.method
            }
            _ => best,
        }
    };
    (method, start.elapsed().as_secs_f64(), results)
}
