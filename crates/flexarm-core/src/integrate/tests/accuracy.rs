//! Accuracy against the analytic oscillator, convergence in `rtol`, and dense output.

use super::problems::{linspace, Oscillator};
use crate::integrate::{integrate, Method, Solution, SolverOptions};

/// One period of the undamped oscillator from `x0 = [1, 0]`, sampled at `n` times.
fn one_period(osc: &Oscillator, m: Method, rtol: f64, n: usize) -> Solution {
    let t_end = 2.0 * std::f64::consts::PI / osc.w;
    let opts = SolverOptions::with_tolerances(rtol, rtol * 1e-2);
    let s = integrate(osc, m, &[1.0, 0.0], &linspace(0.0, t_end, n), &opts).unwrap();
    assert!(s.status.is_complete(), "{m}: {:?}", s.status);
    assert_eq!(s.times.len(), n);
    s
}

/// Largest amplitude-scaled error over the samples.
fn max_error(osc: &Oscillator, s: &Solution) -> f64 {
    s.times
        .iter()
        .zip(&s.states)
        .map(|(&t, x)| osc.scaled_error(t, x))
        .fold(0.0, f64::max)
}

#[test]
fn oscillator_matches_analytic_solution() {
    let rtol = 1e-6;
    for w in [10.0, 1000.0] {
        let osc = Oscillator::undamped(w);
        for m in Method::ALL {
            let s = one_period(&osc, m, rtol, 21);
            let err = max_error(&osc, &s);
            let e0 = osc.energy(&s.states[0]);
            let drift = (osc.energy(s.states.last().unwrap()) - e0) / e0;
            println!(
                "w = {w:6} {m:9} error {err:.2e}  energy drift {drift:+.2e}  {}",
                s.stats.counts_line()
            );
            assert!(err < 100.0 * rtol, "w = {w} {m}: error {err:e}");
            assert!(
                drift.abs() < 100.0 * rtol,
                "w = {w} {m}: energy drift {drift:e}"
            );
        }
    }
}

/// Ten periods of the `w = 10` oscillator; each method's error against the analytic solution
/// must fall with every halving of `rtol` (atol = rtol / 100) over 8 levels, 1e-4 .. 7.8e-7.
/// Variable-order BDF is only required to improve for every *two* halvings: its order switching
/// makes single halvings non-monotone (measured: 5.6e-5 -> 7.6e-5 at 3.1e-6 -> 1.6e-6).
#[test]
fn halving_rtol_reduces_the_error() {
    let osc = Oscillator::undamped(10.0);
    let t_end = 10.0 * 2.0 * std::f64::consts::PI / osc.w;
    for m in Method::ALL {
        let errs: Vec<f64> = (0..8)
            .map(|k| {
                let rtol = 1e-4 / 2f64.powi(k);
                let opts = SolverOptions::with_tolerances(rtol, rtol * 1e-2);
                let s = integrate(&osc, m, &[1.0, 0.0], &linspace(0.0, t_end, 21), &opts).unwrap();
                assert!(s.status.is_complete());
                max_error(&osc, &s)
            })
            .collect();
        println!("{m:9} errors {errs:?}");
        // CVODE's Adams (orders 1-12, `cvode` feature) switches order more than BDF and
        // improves over every three halvings (measured: 3.6e-5 -> 7.0e-5 at rtol 6.3e-6 ->
        // 3.1e-6, and 2.0e-5 -> 2.2e-5 at the last halving)
        let stride = match m {
            Method::Bdf => 2,
            m if m.is_cvode() => 3,
            _ => 1,
        };
        for k in stride..errs.len() {
            assert!(
                errs[k] < errs[k - stride],
                "{m}: error {:e} at level {k} not below {:e} at level {}",
                errs[k],
                errs[k - stride],
                k - stride
            );
        }
        assert!(errs[7] < errs[0] / 10.0, "{m}: {errs:?}");
    }
}

#[test]
fn dense_output_is_accurate_and_does_not_add_steps() {
    let osc = Oscillator::undamped(1000.0);
    let rtol = 1e-6;
    for m in Method::ALL {
        let coarse = one_period(&osc, m, rtol, 10);
        let fine = one_period(&osc, m, rtol, 1000);
        assert_eq!(
            coarse.stats.steps, fine.stats.steps,
            "{m}: steps changed with output count"
        );
        assert_eq!(
            coarse.stats.rhs_evals, fine.stats.rhs_evals,
            "{m}: work changed"
        );
        // 1000 samples fall between steps (far more samples than steps)
        assert!(fine.stats.steps < 1000, "{m}: {} steps", fine.stats.steps);
        let err = max_error(&osc, &fine);
        assert!(err < 100.0 * rtol, "{m}: interpolated error {err:e}");
    }
}
