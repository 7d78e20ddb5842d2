//! CVODE's Adams method (`cvode` feature): the exact Jacobian and CVODE's counters, tolerance
//! proportionality, panics inside the callbacks (its counts are pinned in `snapshot.rs`).
//! The loops over `Method::ALL` in the other test files cover it too (accuracy, dense output,
//! failure semantics, `max_step`, `max_steps`).

use std::cell::Cell;

use nalgebra::DMatrix;

use super::problems::{linspace, Oscillator};
use crate::integrate::{integrate, Method, OdeSystem, SolverOptions, Status};

const CVODE: [Method; 1] = [Method::Adams];

/// The oscillator counting its own right-hand-side and Jacobian calls.
struct Counting {
    osc: Oscillator,
    rhs: Cell<usize>,
    jac: Cell<usize>,
}

impl OdeSystem for Counting {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.rhs.set(self.rhs.get() + 1);
        self.osc.rhs(t, x, dx);
    }
    fn jacobian(&self, t: f64, x: &[f64], jac: &mut DMatrix<f64>) {
        self.jac.set(self.jac.get() + 1);
        self.osc.jacobian(t, x, jac);
    }
}

#[test]
fn counters_agree_with_the_calls_and_the_exact_jacobian_is_used() {
    for m in CVODE {
        let sys = Counting {
            osc: Oscillator::undamped(10.0),
            rhs: Cell::new(0),
            jac: Cell::new(0),
        };
        let s = integrate(
            &sys,
            m,
            &[1.0, 0.0],
            &linspace(0.0, 1.0, 11),
            &SolverOptions::default(),
        )
        .unwrap();
        assert!(s.status.is_complete(), "{m}: {:?}", s.status);
        // run.rs checks f(t0, x0) once before CVODE starts
        assert_eq!(s.stats.rhs_evals, sys.rhs.get(), "{m}");
        assert_eq!(s.stats.jacobian_evals, sys.jac.get(), "{m}");
        assert!(s.stats.jacobian_evals > 0, "{m}: Newton without a Jacobian");
        assert!(s.stats.newton_iterations >= s.stats.steps, "{m}");
        assert!(s.stats.lu_factorizations >= s.stats.jacobian_evals, "{m}");
    }
}

/// One period of the `w = 10` oscillator at rtol 1e-5 .. 1e-10 (atol = rtol / 100): the
/// error follows the tolerance, within a factor 30 either way of `rtol`, and falls by at
/// least 100 over the five decades (measured: 1.5e-5, 2.9e-6, 4.3e-7, 9.0e-8, 1.1e-8,
/// 8.5e-10).
#[test]
fn the_error_is_proportional_to_the_tolerance() {
    let osc = Oscillator::undamped(10.0);
    let t = linspace(0.0, 2.0 * std::f64::consts::PI / osc.w, 21);
    for m in CVODE {
        let errs: Vec<(f64, f64)> = (5..=10)
            .map(|k| {
                let rtol = 10f64.powi(-k);
                let opts = SolverOptions::with_tolerances(rtol, rtol * 1e-2);
                let s = integrate(&osc, m, &[1.0, 0.0], &t, &opts).unwrap();
                assert!(s.status.is_complete(), "{m}: {:?}", s.status);
                let err = s
                    .times
                    .iter()
                    .zip(&s.states)
                    .map(|(&t, x)| osc.scaled_error(t, x))
                    .fold(0.0, f64::max);
                (rtol, err)
            })
            .collect();
        let shown: Vec<String> = errs
            .iter()
            .map(|(r, e)| format!("{r:.0e}: {e:.2e}"))
            .collect();
        println!("{m:9} rtol: error {}", shown.join(", "));
        for &(rtol, err) in &errs {
            let ratio = err / rtol;
            assert!((1.0 / 30.0..30.0).contains(&ratio), "{m}: {errs:?}");
        }
        assert!(errs[5].1 < errs[0].1 / 100.0, "{m}: {errs:?}");
    }
}

/// Panics once `t > 0.3` s, in the right-hand side or (with `in_jacobian`) in the Jacobian,
/// and records the time of the refused call.
struct PanicAfter {
    in_jacobian: bool,
    refused_at: Cell<f64>,
}

impl PanicAfter {
    fn refuse(&self, what: &str, t: f64) {
        if t > 0.3 {
            self.refused_at.set(t);
            panic!("{what} refused t = {t}");
        }
    }
}

impl OdeSystem for PanicAfter {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        if !self.in_jacobian {
            self.refuse("rhs", t);
        }
        Oscillator::undamped(10.0).rhs(t, x, dx);
    }
    fn jacobian(&self, t: f64, x: &[f64], jac: &mut DMatrix<f64>) {
        if self.in_jacobian {
            self.refuse("jacobian", t);
        }
        Oscillator::undamped(10.0).jacobian(t, x, jac);
    }
}

/// The panic is caught in the callback (it must not unwind through C) and ends the run at
/// the last accepted step before the refused call, with the samples up to there.
#[test]
fn a_panic_in_a_callback_is_a_failure_with_the_samples_so_far() {
    let t = linspace(0.0, 1.0, 11);
    for m in CVODE {
        for in_jacobian in [false, true] {
            let sys = PanicAfter {
                in_jacobian,
                refused_at: Cell::new(f64::NAN),
            };
            let s = integrate(&sys, m, &[1.0, 0.0], &t, &SolverOptions::default()).unwrap();
            let Status::Failed { time, reason } = &s.status else {
                panic!("{m}: expected failure, got {:?}", s.status)
            };
            let refused = sys.refused_at.get();
            println!("{m:9} jacobian {in_jacobian}: failed at {time}: {reason}");
            assert!(
                *time < refused,
                "{m}: failed at {time}, refused at {refused}"
            );
            assert!(
                reason.contains("internal panic") && reason.contains("refused"),
                "{m}: {reason}"
            );
            assert!(s.times.len() >= 3, "{m}: {:?}", s.times);
            assert!(s.times.iter().all(|ts| ts <= time));
            assert!(
                s.times.len() as f64 >= (time * 10.0).floor(),
                "{m}: {:?}",
                s.times
            );
            let e = Oscillator::undamped(10.0).scaled_error(s.times[2], &s.states[2]);
            assert!(e < 1e-4, "{m}: sample at 0.2 s off by {e:e}");
        }
    }
}

/// Returns NaN from its 50th right-hand-side call on: recoverable for CVODE every time, so
/// it retries at the same time with smaller steps until it gives up.
struct NanAfter {
    calls: Cell<usize>,
}

impl OdeSystem for NanAfter {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.calls.set(self.calls.get() + 1);
        Oscillator::undamped(10.0).rhs(t, x, dx);
        if self.calls.get() >= 50 {
            dx[1] = f64::NAN;
        }
    }
    fn jacobian(&self, t: f64, x: &[f64], jac: &mut DMatrix<f64>) {
        Oscillator::undamped(10.0).jacobian(t, x, jac);
    }
}

/// CVODE's own message reaches the failure reason through the error handler (SUNDIALS 6:
/// `CVodeSetErrHandlerFn`; 7: the handler pushed on the context), after the flag in words.
#[test]
fn cvode_own_message_is_in_the_failure_reason() {
    let t = linspace(0.0, 1.0, 11);
    for m in CVODE {
        let sys = NanAfter {
            calls: Cell::new(0),
        };
        let s = integrate(&sys, m, &[1.0, 0.0], &t, &SolverOptions::default()).unwrap();
        let Status::Failed { time, reason } = &s.status else {
            panic!("{m}: expected failure, got {:?}", s.status)
        };
        println!("{m}: failed at {time}: {reason}");
        assert!(*time > 0.0 && *time < 1.0, "{m}: failed at {time}");
        assert!(
            reason.contains("repeated recoverable right-hand-side failures")
                && reason.contains("repeated recoverable right-hand side function errors."),
            "{m}: {reason}"
        );
    }
}
