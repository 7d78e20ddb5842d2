//! The probe behind `auto`: a candidate method integrates the first steps of the run, and
//! its rate, the simulated time it gains per unit of work, is measured.
//!
//! Work is counted, not timed, so the choice is deterministic (a rerun picks the same
//! method): `cost = rhs + jac_cost * jacobians + lu_cost * factorizations + step_cost * steps`
//! with the weights of [`ProbeCosts`] in units of one right-hand-side evaluation. Each
//! candidate runs once from the initial state with a checkpoint at `k` accepted steps and
//! stops at `2k`; its rate is the simulated time gained between the two over the work spent
//! between them, so the start-up of the step-size (and BDF order) control is left out. The
//! checkpoint reads the same counts as a run stopped at `k` steps (the solver does not know
//! it is observed), so the rate is the one of two runs of `k` and `2k` steps at two thirds of
//! their work. A candidate that completes the whole span inside the probe is rated by its
//! total work; one that fails is dropped, and so is one whose work passes the `budget` it was
//! given ([`ProbeResult::over_budget`]). Each result also says how far the run got
//! ([`ProbeResult::reach`]) and what the probe cost ([`ProbeResult::work`]).

use std::cell::Cell;
use std::ops::ControlFlow;

use nalgebra::DMatrix;

use super::method::Method;
use super::options::SolverOptions;
use super::run::run;
use super::solution::Status;
use super::stats::SolverStats;
use super::system::OdeSystem;

/// Weights of the probe's work count, in right-hand-side evaluations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProbeCosts {
    /// One call of `OdeSystem::jacobian`.
    pub jacobian: f64,
    /// One LU factorization of the Newton matrix.
    pub lu: f64,
    /// The integrator's own work per accepted step of `bdf` (history update, Newton solves).
    pub step_bdf: f64,
    /// The same for `esdirk34` and `trbdf2` (Newton iterations of every stage).
    pub step_sdirk: f64,
    /// The same for the explicit methods.
    pub step_explicit: f64,
    /// The same for `adams` (CVODE's own work per step: Nordsieck history, Newton solves);
    /// used in builds with the `cvode` feature only. Its Jacobians and LU setups are
    /// counted at `jacobian` and `lu`, as for `bdf`.
    pub step_adams: f64,
}

/// What the probe measured for one candidate.
#[derive(Clone, Debug, PartialEq)]
pub struct ProbeResult {
    /// The candidate.
    pub method: Method,
    /// Simulated seconds per unit of work (RHS evaluations), or `None` if it failed, passed
    /// its budget or was not run.
    pub rate: Option<f64>,
    /// Simulated time (s) the probe run reached from `t0` (the whole span if it completed),
    /// or `None` if it failed or was not run.
    pub reach: Option<f64>,
    /// Counted work of the probe run (RHS evaluations; 0 if it was not run).
    pub work: f64,
    /// Whether the run was stopped because its work passed the budget.
    pub over_budget: bool,
    /// The window the rate was measured on: its start and end times (s) and the work
    /// between them (RHS evaluations); `None` without a rate.
    pub window: Option<([f64; 2], f64)>,
    /// Counted work from t0 to the window's end (RHS evaluations; `work` unless the run went
    /// on past its window, see [`ProbeWindow::run_on`]).
    pub window_end_work: f64,
    /// Time (s) and counted work after every accepted step up to the window's end: the pace
    /// a later candidate is held to ([`ProbeWindow::pace`]).
    pub profile: Vec<(f64, f64)>,
    /// The run's statistics when the probe run completed the whole span: it was a whole run
    /// (same output times and sink as one), so its output is the run's own.
    pub run_stats: Option<SolverStats>,
}

impl ProbeCosts {
    /// Work of a run of `method` with statistics `s`.
    pub fn work(&self, method: Method, s: &SolverStats) -> f64 {
        let step = match method {
            Method::Bdf => self.step_bdf,
            Method::Esdirk34 | Method::TrBdf2 | Method::Radau5 => self.step_sdirk,
            Method::Tsit45 | Method::Vern8 | Method::Vern9 => self.step_explicit,
            #[cfg(feature = "cvode")]
            Method::Adams => self.step_adams,
        };
        s.rhs_evals as f64
            + self.jacobian * s.jacobian_evals as f64
            + self.lu * s.lu_factorizations as f64
            + step * s.steps as f64
    }
}

impl ProbeResult {
    /// The result of a candidate that was not run (its probe could not pay for itself).
    pub fn skipped(method: Method) -> Self {
        Self {
            method,
            rate: None,
            reach: None,
            work: 0.0,
            over_budget: true,
            window: None,
            window_end_work: 0.0,
            profile: Vec::new(),
            run_stats: None,
        }
    }
}

/// `system` with its right-hand-side and Jacobian calls counted, as `SolverStats` counts
/// them (calls made by the solver; not those inside a finite-difference Jacobian).
struct Counting<'s, S: OdeSystem + ?Sized> {
    inner: &'s S,
    rhs: Cell<usize>,
    jacobian: Cell<usize>,
}

impl<S: OdeSystem + ?Sized> OdeSystem for Counting<'_, S> {
    fn dim(&self) -> usize {
        self.inner.dim()
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.rhs.set(self.rhs.get() + 1);
        self.inner.rhs(t, x, dx);
    }
    fn jacobian(&self, t: f64, x: &[f64], jac: &mut DMatrix<f64>) {
        self.jacobian.set(self.jacobian.get() + 1);
        self.inner.jacobian(t, x, jac);
    }
    fn check(&self, t: f64, x: &[f64]) -> Result<(), String> {
        self.inner.check(t, x)
    }
    fn second_order(&self) -> bool {
        self.inner.second_order()
    }
}

/// Where a probe window starts or ends: after an accepted step count, or at the first
/// accepted step that reaches a time (s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Mark {
    /// The step with this many accepted steps.
    Steps(usize),
    /// The first step ending at or after this time (s); as a start, the step before it.
    Time(f64),
}

/// The window a probe run is rated on and what it may spend.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProbeWindow<'p> {
    /// The checkpoint.
    pub start: Mark,
    /// Where the run stops.
    pub end: Mark,
    /// Work (RHS evaluations) after which the run is dropped.
    pub budget: f64,
    /// Work inside the window (after the checkpoint) after which the run is dropped.
    pub window_budget: f64,
    /// With step marks: when the run reaches the window's end having spent at most half of
    /// `grow_share` times the work its rate there predicts for the whole span, the window
    /// moves on to the next doubling of the step count (`[2k, 4k]`, then `[4k, 8k]`, ...):
    /// a long run affords a longer look, and later steps are more like the run's own.
    /// 0 for a fixed window.
    pub grow_share: f64,
    /// At the window's end, when the work inside the window is at most `run_on` times
    /// `window_budget` (a clear lead), the run is not stopped but goes on to the end of the
    /// span, rated on the window: if it is chosen, its output is the run's own. 0: stop.
    pub run_on: f64,
    /// The leader's `(time, work)` after each of its steps ([`ProbeResult::profile`]); the
    /// run is dropped when its work at a time passes `pace_allowance` times the leader's
    /// work there (linear between the leader's steps; the leader's last pace beyond them).
    /// Empty: no pace.
    pub pace: &'p [(f64, f64)],
    /// See `pace`.
    pub pace_allowance: f64,
    /// With step marks: when the work the window's rate predicts for the whole span, or
    /// the run's mean pace since the start does (a window on a slow stretch, e.g. steps cut
    /// after a failed Newton iteration), is at most `run_on_short` times the work spent so
    /// far (a short run, where probing others costs more than it can save), the run goes
    /// on to the end, rated on the window. 0: never.
    pub run_on_short: f64,
    /// The leader's work taken at any time is at least this (RHS evaluations): a leader
    /// that starts cheap and slows later does not drop a candidate on its start-up.
    pub pace_floor: f64,
}

impl ProbeWindow<'static> {
    /// Checkpoint at `k` accepted steps, stop at `2 k`, no budget.
    pub fn steps(k: usize) -> Self {
        let k = k.max(1);
        Self {
            start: Mark::Steps(k),
            end: Mark::Steps(2 * k),
            budget: f64::INFINITY,
            window_budget: f64::INFINITY,
            grow_share: 0.0,
            run_on: 0.0,
            pace: &[],
            pace_allowance: f64::INFINITY,
            pace_floor: 0.0,
            run_on_short: 0.0,
        }
    }
}

/// Whether a run over `span` (s) whose window went from `(t1, w1)` to `(t, w)` (time, counted
/// work) is short: the whole span at the window's rate, or at the mean pace since the start
/// (the better guess when the window caught a slow stretch), costs at most `factor` times
/// the work `w` spent so far ([`ProbeWindow::run_on_short`]).
pub(crate) fn short_run(
    span: [f64; 2],
    (t1, w1): (f64, f64),
    (t, w): (f64, f64),
    factor: f64,
) -> bool {
    let len = span[1] - span[0];
    let at_window = window_prediction(len, (t1, w1), (t, w));
    let at_mean = len * w / (t - span[0]);
    at_window.min(at_mean) <= factor * w
}

/// The work (counted) of a run over `len` (s) at the rate of a window from `(t1, w1)` to
/// `(t, w)` (time, counted work).
fn window_prediction(len: f64, (t1, w1): (f64, f64), (t, w): (f64, f64)) -> f64 {
    len * (w - w1) / (t - t1)
}

/// The leader's work (RHS evaluations) at time `t` (s) from its `(time, work)` profile:
/// linear between its steps, at its mean pace past its last one; infinite without one.
fn pace_at(profile: &[(f64, f64)], t: f64) -> f64 {
    let Some(&(tl, wl)) = profile.last() else {
        return f64::INFINITY;
    };
    let i = profile.partition_point(|&(tp, _)| tp < t);
    if i == 0 {
        return profile[0].1;
    }
    if i == profile.len() {
        return if tl > 0.0 { wl * t / tl } else { wl };
    }
    let ((ta, wa), (tb, wb)) = (profile[i - 1], profile[i]);
    wa + (wb - wa) * (t - ta) / (tb - ta)
}

/// Probes `method` on `system` over `span = [t0, t_end]`: one run from `x0`, rated between
/// the window's checkpoint and its end, dropped as soon as its counted work passes a budget.
pub fn probe_one<S: OdeSystem + ?Sized>(
    system: &S,
    method: Method,
    x0: &[f64],
    span: [f64; 2],
    options: &SolverOptions,
    window: &ProbeWindow<'_>,
    costs: &ProbeCosts,
) -> ProbeResult {
    let mut sink = |_: f64, _: &[f64]| ControlFlow::Continue(());
    probe_one_into(system, method, x0, &span, options, window, costs, &mut sink)
}

/// [`probe_one`] as a whole run: output times `t_out` (the span is `t_out[0]` to its last)
/// and every sample handed to `sink`, exactly as `integrate_with` would, so that a probe run
/// that completes is the run itself ([`ProbeResult::run_stats`]).
#[allow(clippy::too_many_arguments)]
pub fn probe_one_into<S: OdeSystem + ?Sized>(
    system: &S,
    method: Method,
    x0: &[f64],
    t_out: &[f64],
    options: &SolverOptions,
    window: &ProbeWindow<'_>,
    costs: &ProbeCosts,
    sink: &mut dyn FnMut(f64, &[f64]) -> ControlFlow<()>,
) -> ProbeResult {
    let span = [
        t_out.first().copied().unwrap_or(0.0),
        t_out.last().copied().unwrap_or(0.0),
    ];
    let counted = Counting {
        inner: system,
        rhs: Cell::new(0),
        jacobian: Cell::new(0),
    };
    let work_at = |steps: usize, lu: usize| {
        let s = SolverStats {
            steps,
            rhs_evals: counted.rhs.get(),
            jacobian_evals: counted.jacobian.get(),
            lu_factorizations: lu,
            ..SolverStats::default()
        };
        costs.work(method, &s)
    };
    // (time, work) at the checkpoint and at the last step seen; once rated and running on,
    // the window's (t1, w1, t2, w2)
    let mut first: Option<(f64, f64)> = None;
    let mut last = (span[0], 1.0);
    let mut rated: Option<(f64, f64, f64, f64)> = None;
    let mut profile: Vec<(f64, f64)> = Vec::new();
    let mut over_budget = false;
    let mut end = window.end;
    let len = span[1] - span[0];
    let mut on_step = |steps: usize, t: f64, lu: usize| {
        if rated.is_some() {
            return ControlFlow::Continue(());
        }
        let w = work_at(steps, lu);
        let prev = last;
        last = (t, w);
        profile.push((t, w));
        if first.is_none() {
            match window.start {
                Mark::Steps(k) if steps >= k => first = Some((t, w)),
                Mark::Time(from) if t >= from => first = Some(prev),
                _ => {}
            }
        }
        let done = match end {
            Mark::Steps(n) => steps >= n,
            Mark::Time(to) => t >= to,
        };
        if let (true, Some((t1, w1))) = (done, first) {
            let predicted = window_prediction(len, (t1, w1), (t, w));
            match end {
                Mark::Steps(n) if t > t1 && 2.0 * (w - w1) <= window.grow_share * predicted => {
                    first = Some((t, w));
                    end = Mark::Steps(2 * n);
                }
                Mark::Steps(_)
                    if t > t1 && short_run(span, (t1, w1), (t, w), window.run_on_short) =>
                {
                    rated = Some((t1, w1, t, w));
                    return ControlFlow::Continue(());
                }
                _ if t > t1 && w - w1 <= window.run_on * window.window_budget => {
                    rated = Some((t1, w1, t, w));
                    return ControlFlow::Continue(());
                }
                _ => return ControlFlow::Break(()),
            }
        }
        let in_window = first.map_or(0.0, |(_, w1)| w - w1);
        if w > window.budget
            || in_window > window.window_budget
            || w > window.pace_allowance * pace_at(window.pace, t).max(window.pace_floor)
        {
            over_budget = true;
            return ControlFlow::Break(());
        }
        ControlFlow::Continue(())
    };
    let mut forward = |t: f64, x: &[f64]| sink(t, x);
    let report = run(
        &counted,
        method,
        x0,
        t_out,
        options,
        &mut forward,
        Some(&mut on_step),
    );
    let mut out = ProbeResult {
        method,
        rate: None,
        reach: None,
        work: 0.0,
        over_budget,
        window: None,
        window_end_work: 0.0,
        profile,
        run_stats: None,
    };
    let Ok(report) = report else {
        return out;
    };
    out.work = costs.work(method, &report.stats);
    out.window_end_work = out.work;
    let (t2, w2) = last;
    let mut rate_between = |(t1, w1): (f64, f64)| {
        if w2 > w1 && t2 > t1 {
            out.rate = Some((t2 - t1) / (w2 - w1));
            out.window = Some(([t1, t2], w2 - w1));
        }
    };
    match report.status {
        Status::Complete => {
            out.reach = Some(len);
            out.run_stats = Some(report.stats);
            match rated {
                Some((t1, w1, t2, w2)) => {
                    out.rate = Some((t2 - t1) / (w2 - w1));
                    out.window = Some(([t1, t2], w2 - w1));
                    out.window_end_work = w2;
                }
                None => {
                    out.rate = Some(len / out.work);
                    out.window = Some((span, out.work));
                }
            }
        }
        Status::Stopped { .. } => {
            out.reach = Some(t2 - span[0]);
            if !over_budget {
                first.map(&mut rate_between);
            }
        }
        // the caller's own step limit came first: rated up to where it got
        Status::Failed { ref reason, .. } if reason.contains("maximum number of steps") => {
            out.reach = Some(t2 - span[0]);
            first.map(&mut rate_between);
        }
        // rated on its window, it failed running on: the rate stands (the run fails alike)
        Status::Failed { .. } => {
            if let Some((t1, w1, t2, w2)) = rated {
                out.rate = Some((t2 - t1) / (w2 - w1));
                out.window = Some(([t1, t2], w2 - w1));
                out.window_end_work = w2;
            }
        }
    }
    out
}

/// Probes every method of `candidates` on `system` over `[t0, t_end]` with a checkpoint at
/// `k` steps and a stop at `2 k` (no budget) and returns the results, in the order given.
pub fn probe<S: OdeSystem + ?Sized>(
    system: &S,
    candidates: &[Method],
    x0: &[f64],
    span: [f64; 2],
    options: &SolverOptions,
    k: usize,
    costs: &ProbeCosts,
) -> Vec<ProbeResult> {
    candidates
        .iter()
        .map(|&m| probe_one(system, m, x0, span, options, &ProbeWindow::steps(k), costs))
        .collect()
}

/// The candidate with the highest rate, or `fallback` if every candidate failed.
pub fn fastest(results: &[ProbeResult], fallback: Method) -> Method {
    results
        .iter()
        .filter_map(|r| r.rate.map(|v| (r.method, v)))
        .fold(None, |best: Option<(Method, f64)>, (m, v)| match best {
            Some((_, bv)) if bv >= v => best,
            _ => Some((m, v)),
        })
        .map_or(fallback, |(m, _)| m)
}
