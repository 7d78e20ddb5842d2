//! `simulation.method = "auto"`: which method a run uses, chosen by probing the candidates on
//! the run itself ([`auto_method_probe`]), with the spectral rule [`auto_method`] as fallback.
//!
//! The probe is a race over one common stretch of simulated time, in counted work (so the
//! choice is deterministic). Every probe run is a whole run (the run's output times and
//! observer, [`ProbeSink`]), so a probe run that completes is the run itself, and once one
//! has completed no other candidate is probed (a run that is done costs nothing more; any
//! other would). The first candidate ([`auto_candidates`]: `bdf`, cheap per step and the
//! usual winner, or `esdirk34` above the stiffness index [`AUTO_STIFF_FIRST`]) runs from t0
//! to [`AUTO_PROBE_STEPS`] accepted steps (the checkpoint, past the start-up of its
//! step-size and order control) and stops at twice as many; the time between is the window,
//! and its rate the simulated time per unit of work over it. A long run grows the window
//! ([`AUTO_PROBE_SHARE`]); on a short one ([`AUTO_SHORT_RUN`]) the first candidate runs on
//! to the end and is used. Every later candidate runs from t0 through the same window of time
//! and is dropped as soon as it is behind: when its work inside the window passes the best
//! candidate's work over it, or its work at a time passes [`AUTO_STARTUP_ALLOWANCE`] times
//! the best candidate's work at that time (at least [`AUTO_PACE_FLOOR`] of its work to the
//! window's end) or its whole work. One with a clear lead over the window ([`AUTO_RUN_ON`])
//! runs on to the end. The candidate with the highest rate is used; unless its probe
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

/// Above this [`stiffness_index`], `esdirk34` is probed first (it sets the window), `bdf` second.
/// The benchmark set has 19 to 186 where `bdf` wins and 445 to 1 407 where `esdirk34` does
/// (`examples/probe_cases.rs` prints it); the geometric middle of the gap, rounded.
pub const AUTO_STIFF_FIRST: f64 = 300.0;

/// When the first candidate's window rate predicts a whole run of at most this many times
/// its probe work so far, the run is short: probing the others costs two to three times the
/// first probe (the benchmark set), more than they can save, so the first candidate runs
/// on to the end and is used.
pub const AUTO_SHORT_RUN: f64 = 30.0;

/// The order `auto` probes [`AUTO_CANDIDATES`] in for a run from `q0` at `rtol`: as listed,
/// `esdirk34` first above [`AUTO_STIFF_FIRST`], `rk` first below [`AUTO_EXPLICIT_FIRST`].
pub fn auto_candidates(model: &ArmModel, q0: &[f64], rtol: f64) -> [Method; 3] {
    let [bdf, esdirk, rk] = AUTO_CANDIDATES;
    let index = stiffness_index(model, q0, rtol);
    if index > AUTO_STIFF_FIRST {
        [esdirk, bdf, rk]
    } else if index < AUTO_EXPLICIT_FIRST {
        [rk, bdf, esdirk]
    } else {
        [bdf, esdirk, rk]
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

/// The methods `auto` probes, in the order they are probed (the first sets the window).
pub const AUTO_CANDIDATES: [Method; 3] = [Method::Bdf, Method::Esdirk34, Method::Tsit45];

/// The probe's work weights for a model with `n` coordinates (state dimension 2n), in
/// right-hand-side evaluations.
///
/// * Jacobian: `13 + n / 2`. The exact state Jacobian (one dual pass of the inverse dynamics
///   per state column, one factorization of M) measured 16.2 and 19.6 RHS for TFTFEL with 1
///   and 3 modes per field (n = 6 and 14; criterion bench `dynamics`, one run).
/// * LU of the 2n x 2n Newton matrix: `(2n)^3 / 15000` (about `(2n)^3 / 3` flops against
///   about 5000 per RHS; 0.12 RHS at n = 6, matching the profile below).
/// * Per accepted step, the integrator's own work (everything but the RHS and the Jacobian):
///   0.27 RHS for diffsol's BDF, 0.84 for its ESDIRK34, 0.14 for the explicit methods. Measured
///   with `perf` on the fall (`examples/fall_run.rs`, TFTFEL 1 mode per field, rtol 1e-6):
///   the solver's share of the samples over the model's share, times the run's RHS count
///   (Jacobians counted at their weight), per step. The LU solves of the Newton iterations
///   are most of it for the implicit methods.
pub fn auto_probe_costs(n: usize) -> ProbeCosts {
    let m = 2.0 * n as f64;
    ProbeCosts {
        jacobian: 13.0 + 0.5 * n as f64,
        lu: m * m * m / 15_000.0,
        step_bdf: 0.27,
        step_sdirk: 0.84,
        step_explicit: 0.14,
    }
}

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
    for m in auto_candidates(model, &init.q, solver.rtol) {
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
        fastest(&results, Method::Esdirk34)
    };
    (method, start.elapsed().as_secs_f64(), results)
}
