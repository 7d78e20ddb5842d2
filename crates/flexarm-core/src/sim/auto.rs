//! `simulation.method = "auto"`: which method a run uses, chosen by probing the candidates on
//! the run itself ([`auto_method_probe`]), with the spectral rule [`auto_method`] as fallback.
//!
//! The probe is a race over one common stretch of simulated time, in counted work (so the
//! choice is deterministic). The first candidate of [`AUTO_CANDIDATES`] (`bdf`, cheap per
//! step and the usual winner) runs from t0 to [`AUTO_PROBE_STEPS`] accepted steps
//! (the checkpoint, past the start-up of its step-size and order control) and stops at twice
//! as many; the time between is the window, and its rate the simulated time per unit of
//! work over it. Every later candidate runs from t0 through the same window of time and is
//! dropped as soon as it is behind: when its work inside the window passes the best
//! candidate's work over it, or its whole work passes the best candidate's whole probe work
//! (a slow start-up costs as much as a slow window). A candidate that completes the run
//! inside its probe is rated by its total work and sets the window (the whole span) and the
//! budget for the rest. The candidate with the highest rate is used; the run itself starts
//! again from t0 (its probe is not continued: the probe runs see no output times and no
//! observer), so `auto` costs the probe's work plus the chosen method's own run.

use super::arm_system::{run_kernel, ArmSystem};
use super::initial::InitialState;
use crate::control::Controller;
use crate::integrate::{
    fastest, probe_one, Mark, Method, ProbeCosts, ProbeResult, ProbeWindow, SolverOptions,
};
use crate::model::arm::ArmModel;

/// The spectral rule `auto` falls back on when every probe fails: explicit Tsit45 when the fastest locked-joint mode does not limit
/// its step, ESDIRK34 otherwise. An explicit step is stable for about `h < 3 / omega_max`;
/// a fourth-order step that meets `rtol` on the joint motion (time scale about 1 s) is
/// about `h_acc = rtol^(1/4)` s, and an implicit step costs about five explicit ones,
/// so the explicit method wins while `omega_max < 15 / h_acc`.
pub fn auto_method(model: &ArmModel, q0: &[f64], rtol: f64) -> Method {
    let omega_max = model
        .dynamics
        .linearize_locked(q0)
        .map(|l| l.omega.iter().fold(0.0_f64, |a, w| a.max(w.abs())))
        .unwrap_or(f64::INFINITY);
    let h_acc = rtol.powf(0.25);
    if omega_max < 15.0 / h_acc {
        Method::Tsit45
    } else {
        Method::Esdirk34
    }
}

/// Accepted steps of the first candidate before its checkpoint (it stops at twice as many).
pub const AUTO_PROBE_STEPS: usize = 150;

/// The first candidate's window grows (doubling its step counts) while the probe run has
/// spent at most half of this share of the whole run's work its rate predicts.
pub const AUTO_PROBE_SHARE: f64 = 0.01;

/// A later candidate may spend this many times the best candidate's whole probe work before
/// it is dropped (when the best did not complete the run; its start-up is not rated but costs).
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

/// Probes every method of [`AUTO_CANDIDATES`] on the run from `init` over `[0, end_time]`
/// (s) with the run's solver options (same system, tolerances and span), as the module documentation describes; the results in the candidates' order
/// (a candidate dropped before its window ends has no rate). The controller is reset
/// before each probe run and after the last.
pub fn auto_probe<C: Controller + ?Sized>(
    model: &ArmModel,
    controller: &C,
    init: &InitialState,
    end_time: f64,
    solver: &SolverOptions,
) -> Vec<ProbeResult> {
    let system = ArmSystem::new(&model.dynamics, controller)
        .with_link1_torsion(model.link1_torsion.as_ref())
        .with_kernel(run_kernel(model));
    let x0: Vec<f64> = init.q.iter().chain(&init.qd).copied().collect();
    let costs = auto_probe_costs(model.dof());
    let span = [0.0, end_time];
    let mut results: Vec<ProbeResult> = Vec::with_capacity(AUTO_CANDIDATES.len());
    for &m in &AUTO_CANDIDATES {
        // the best so far sets the window and the budgets
        let best = results.iter().filter(|r| r.rate.is_some()).max_by(|a, b| {
            a.rate
                .partial_cmp(&b.rate)
                .unwrap_or(std::cmp::Ordering::Equal)
        });
        let window = match best.and_then(|b| b.window.map(|w| (b, w))) {
            Some((b, ([t1, t2], window_work))) => ProbeWindow {
                start: Mark::Time(t1),
                end: Mark::Time(t2),
                // a run that completed sets a hard bound; a window leaves room for start-up
                budget: if b.reach == Some(end_time) {
                    b.work
                } else {
                    AUTO_STARTUP_ALLOWANCE * b.work
                },
                window_budget: window_work,
                grow_share: 0.0,
            },
            None => ProbeWindow {
                grow_share: AUTO_PROBE_SHARE,
                ..ProbeWindow::steps(AUTO_PROBE_STEPS)
            },
        };
        controller.reset();
        results.push(probe_one(&system, m, &x0, span, solver, &window, &costs));
    }
    controller.reset();
    results
}

/// The `auto` choice for one run: the candidate of [`auto_probe`] with the highest rate;
/// deterministic. Falls back on [`auto_method`] if every probe fails. Returns the method,
/// the probe's wall time (s) and its results.
pub fn auto_method_probe<C: Controller + ?Sized>(
    model: &ArmModel,
    controller: &C,
    init: &InitialState,
    end_time: f64,
    solver: &SolverOptions,
) -> (Method, f64, Vec<ProbeResult>) {
    let start = std::time::Instant::now();
    let results = auto_probe(model, controller, init, end_time, solver);
    let method = if results.iter().all(|r| r.rate.is_none()) {
        auto_method(model, &init.q, solver.rtol)
    } else {
        fastest(&results, Method::Esdirk34)
    };
    (method, start.elapsed().as_secs_f64(), results)
}
