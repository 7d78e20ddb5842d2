//! The probe behind `auto`: each candidate method integrates the first steps of the run,
//! and the one that advances simulated time fastest per unit of work is chosen.
//!
//! Work is counted, not timed, so the choice is deterministic (a rerun picks the same
//! method): `cost = rhs + jac_cost * jacobians + lu_cost * factorizations + step_cost * steps`
//! with the weights of [`ProbeCosts`] in units of one right-hand-side evaluation. Each
//! candidate runs twice from the initial state, to `k` and to `2k` accepted steps, and its
//! rate is the simulated time gained between the two over the work spent between them, so
//! the start-up of the step-size (and BDF order) control is left out. A candidate that
//! completes the whole span inside the probe is rated by its total work; one that fails is
//! dropped. Each result also says how far the longer run got ([`ProbeResult::reach`]), which
//! `sim::auto_method_probe` compares between an explicit and an L-stable candidate.

use super::method::Method;
use super::options::SolverOptions;
use super::run::run_collect;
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
}

/// What the probe measured for one candidate.
#[derive(Clone, Debug, PartialEq)]
pub struct ProbeResult {
    /// The candidate.
    pub method: Method,
    /// Simulated seconds per unit of work (RHS evaluations), or `None` if it failed.
    pub rate: Option<f64>,
    /// Simulated time (s) the longer probe run reached from `t0` (the whole span if it
    /// completed), or `None` if it failed.
    pub reach: Option<f64>,
}

impl ProbeCosts {
    /// Work of a run of `method` with statistics `s`.
    pub fn work(&self, method: Method, s: &SolverStats) -> f64 {
        let step = match method {
            Method::Bdf => self.step_bdf,
            Method::Esdirk34 | Method::TrBdf2 => self.step_sdirk,
            Method::Tsit45 | Method::Vern8 => self.step_explicit,
            // a multistep step with a Newton iteration, like diffsol's BDF
            #[cfg(feature = "cvode")]
            Method::Adams => self.step_bdf,
        };
        s.rhs_evals as f64
            + self.jacobian * s.jacobian_evals as f64
            + self.lu * s.lu_factorizations as f64
            + step * s.steps as f64
    }
}

/// Probes every method of `candidates` on `system` over `[t0, t_end]` with `k` and `2 k`
/// steps and returns the rates, in the order given.
pub fn probe<S: OdeSystem + ?Sized>(
    system: &S,
    candidates: &[Method],
    x0: &[f64],
    span: [f64; 2],
    options: &SolverOptions,
    k: usize,
    costs: &ProbeCosts,
) -> Vec<ProbeResult> {
    let reach = |m: Method, steps: usize| -> Option<(f64, f64, bool)> {
        let o = SolverOptions {
            max_steps: steps,
            ..options.clone()
        };
        let s = run_collect(system, m, x0, &span, &o).ok()?;
        let work = costs.work(m, &s.stats);
        match s.status {
            Status::Complete => Some((span[1], work, true)),
            Status::Failed { time, ref reason } if reason.contains("maximum number of steps") => {
                Some((time, work, false))
            }
            _ => None,
        }
    };
    candidates
        .iter()
        .map(|&method| {
            let mut reached = None;
            let rate = reach(method, k).and_then(|(t1, w1, done1)| {
                if done1 {
                    reached = Some(span[1] - span[0]);
                    return Some((span[1] - span[0]) / w1);
                }
                let (t2, w2, done2) = reach(method, 2 * k)?;
                reached = Some(t2 - span[0]);
                if done2 {
                    return Some((span[1] - span[0]) / w2);
                }
                (w2 > w1 && t2 > t1).then(|| (t2 - t1) / (w2 - w1))
            });
            ProbeResult {
                method,
                rate,
                reach: reached,
            }
        })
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
