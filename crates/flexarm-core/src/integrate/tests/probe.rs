//! The probe behind `auto`: its checkpoint, budgets, run-on and pace.
use std::ops::ControlFlow;

use crate::integrate::{
    integrate, probe_one, probe_one_into, Method, OdeSystem, ProbeCosts, ProbeWindow,
    SolverOptions, Status,
};

/// A stiff linear pair: a slow decay and a fast one (rates 1/s and 1e4/s).
struct TwoRates;
impl OdeSystem for TwoRates {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = -x[0] + (3.0 * t).sin();
        dx[1] = -1e4 * (x[1] - x[0]);
    }
}

fn costs() -> ProbeCosts {
    ProbeCosts {
        jacobian: 3.0,
        lu: 0.1,
        step_bdf: 0.27,
        step_sdirk: 0.84,
        step_explicit: 0.14,
        step_adams: 1.0,
    }
}

/// Where a run stopped at `steps` accepted steps got, and its counted work.
fn stopped_at(m: Method, steps: usize) -> (f64, f64) {
    let o = SolverOptions {
        max_steps: steps,
        ..SolverOptions::default()
    };
    let s = integrate(&TwoRates, m, &[1.0, 0.0], &[0.0, 50.0], &o).unwrap();
    let Status::Failed { time, .. } = s.status else {
        panic!("{m}: expected the step limit, got {:?}", s.status);
    };
    (time, costs().work(m, &s.stats))
}

#[test]
fn the_checkpoint_reads_the_counts_of_runs_stopped_at_k_and_2k() {
    for m in [Method::Bdf, Method::Esdirk34, Method::Tsit45, Method::Vern8] {
        let ((t1, w1), (t2, w2)) = (stopped_at(m, 40), stopped_at(m, 80));
        let r = probe_one(
            &TwoRates,
            m,
            &[1.0, 0.0],
            [0.0, 50.0],
            &SolverOptions::default(),
            &ProbeWindow::steps(40),
            &costs(),
        );
        assert_eq!(r.rate, Some((t2 - t1) / (w2 - w1)), "{m}");
        assert_eq!(r.reach, Some(t2), "{m}");
        assert_eq!(r.work, w2, "{m}");
    }
}

#[test]
fn a_run_over_its_budget_is_dropped_and_a_complete_one_rated_by_its_total_work() {
    let o = SolverOptions::default();
    let w = ProbeWindow {
        budget: 100.0,
        ..ProbeWindow::steps(40)
    };
    let r = probe_one(
        &TwoRates,
        Method::Tsit45,
        &[1.0, 0.0],
        [0.0, 50.0],
        &o,
        &w,
        &costs(),
    );
    assert!(r.over_budget && r.rate.is_none(), "{r:?}");
    assert!(
        r.work > 100.0 && r.work < 120.0,
        "stops at the first step past it: {r:?}"
    );
    let w = ProbeWindow::steps(400);
    let short = probe_one(
        &TwoRates,
        Method::Bdf,
        &[1.0, 0.0],
        [0.0, 1e-3],
        &o,
        &w,
        &costs(),
    );
    assert_eq!(short.reach, Some(1e-3));
    assert_eq!(short.rate, Some(1e-3 / short.work));
}

#[test]
fn a_run_on_probe_is_the_whole_run_rated_on_its_window_and_a_pace_drops_early() {
    let o = SolverOptions::default();
    let x0 = [1.0, 0.0];
    let t_out: Vec<f64> = (0..=50).map(f64::from).collect();
    let rated = probe_one(
        &TwoRates,
        Method::Bdf,
        &x0,
        [0.0, 50.0],
        &o,
        &ProbeWindow::steps(40),
        &costs(),
    );
    let mut seen = Vec::new();
    let mut sink = |t: f64, x: &[f64]| {
        seen.push((t, x.to_vec()));
        ControlFlow::Continue(())
    };
    let w = ProbeWindow {
        run_on_short: f64::INFINITY,
        ..ProbeWindow::steps(40)
    };
    let r = probe_one_into(
        &TwoRates,
        Method::Bdf,
        &x0,
        &t_out,
        &o,
        &w,
        &costs(),
        &mut sink,
    );
    let whole = integrate(&TwoRates, Method::Bdf, &x0, &t_out, &o).unwrap();
    let stats = r.run_stats.clone().expect("completed");
    assert_eq!(
        (stats.steps, stats.rhs_evals),
        (whole.stats.steps, whole.stats.rhs_evals)
    );
    assert_eq!(seen.len(), t_out.len());
    for ((t, x), (tw, xw)) in seen.iter().zip(whole.times.iter().zip(&whole.states)) {
        assert_eq!((t, x), (tw, xw), "the probe's samples are the run's");
    }
    // rated on the same window as a probe that stopped there
    assert_eq!((r.rate, r.window), (rated.rate, rated.window));
    assert_eq!(r.window_end_work, rated.work);
    assert_eq!(r.work, costs().work(Method::Bdf, &whole.stats));
    // a leader ten times as fast drops it within the first steps
    let pace: Vec<(f64, f64)> = rated.profile.iter().map(|&(t, w)| (10.0 * t, w)).collect();
    let w = ProbeWindow {
        pace: &pace,
        pace_allowance: 1.0,
        ..ProbeWindow::steps(40)
    };
    let dropped = probe_one(&TwoRates, Method::Bdf, &x0, [0.0, 50.0], &o, &w, &costs());
    assert!(dropped.over_budget && dropped.rate.is_none(), "{dropped:?}");
    assert!(dropped.profile.len() < 40, "{}", dropped.profile.len());
}

/// The short-run rule on the numbers of the x1000 stiffness move's `esdirk34` probe
/// (`examples/probe_cases.rs`): its window caught the slow stretch after a failed Newton
/// iteration at 0.63 s (1 292 work for 8.6 ms), which predicts 2.3e5 for the 1.5-s run,
/// 77 x the probe's work; at its mean pace since t0 (2 918 work for 0.64 s) the run is
/// 6 800, 2.3 x. The run is short on the second guess, and neither guess makes a long run
/// short: the fall's `adams` window (555 work for 15.6 ms, 1 101 in all at 26.9 ms of 2 s).
#[test]
fn a_window_on_a_slow_stretch_does_not_make_a_short_run_long() {
    use crate::integrate::probe::short_run;
    let (first, now) = ((0.6315, 2918.0 - 1292.0), (0.6401, 2918.0));
    assert!(short_run([0.0, 1.5], first, now, 30.0));
    assert!(!short_run([0.0, 1.5], first, now, 2.0));
    let (first, now) = ((0.01131, 1101.0 - 555.0), (0.02690, 1101.0));
    assert!(!short_run([0.0, 2.0], first, now, 30.0));
}
