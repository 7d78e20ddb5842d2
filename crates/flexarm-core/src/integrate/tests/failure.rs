//! Failure semantics: blow-up, `check` errors, non-finite right-hand sides, step limits and
//! bad input. None of these may panic.

use std::cell::Cell;

use super::problems::{linspace, BlowUp, Decay, Oscillator};
use crate::integrate::{integrate, IntegrateError, Method, OdeSystem, SolverOptions, Status};

#[test]
fn blow_up_at_t1_fails_there_and_keeps_samples() {
    let t = linspace(0.0, 2.0, 21);
    for m in Method::ALL {
        let s = integrate(&BlowUp, m, &[1.0], &t, &SolverOptions::default()).unwrap();
        let Status::Failed { time, reason } = &s.status else {
            panic!("{m}: expected failure, got {:?}", s.status)
        };
        println!(
            "{m:9} failed at {time} ({reason}); {} samples",
            s.times.len()
        );
        assert!((time - 1.0).abs() < 1e-3, "{m}: failed at {time}");
        assert!(s.is_partial());
        assert!(s.times.len() >= 10, "{m}: samples before t = 1 lost");
        assert!(s.times.iter().all(|&ts| ts <= *time));
        // samples before the singularity are accurate: x(0.5) = 2
        assert!(
            (s.states[5][0] - 2.0).abs() < 2e-4,
            "{m}: x(0.5) = {}",
            s.states[5][0]
        );
    }
}

#[test]
fn check_error_stops_the_run() {
    let t = linspace(0.0, 1.0, 11);
    let opts = SolverOptions {
        max_step: Some(0.01),
        ..SolverOptions::default()
    };
    for m in Method::ALL {
        let s = integrate(&Decay::new(0.5), m, &[1.0], &t, &opts).unwrap();
        let Status::Failed { time, reason } = &s.status else {
            panic!("{m}: expected failure, got {:?}", s.status)
        };
        assert!(
            (0.5..0.5 + 0.01 + 1e-12).contains(time),
            "{m}: stopped at {time}"
        );
        assert!(reason.contains("mass matrix singular"), "{m}: {reason}");
        assert_eq!(s.times.last(), Some(&0.4), "{m}: samples {:?}", s.times);
        assert!((s.states[4][0] - (-0.4f64).exp()).abs() < 1e-5);
    }
}

/// Produces NaN once `t > 0.3` s.
struct NanAfter(Cell<usize>);

impl OdeSystem for NanAfter {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.0.set(self.0.get() + 1);
        let bad = if t > 0.3 { f64::NAN } else { 0.0 };
        dx[0] = x[1] + bad;
        dx[1] = -x[0];
    }
}

#[test]
fn non_finite_rhs_is_a_failure_not_a_panic() {
    let t = linspace(0.0, 1.0, 11);
    for m in Method::ALL {
        let s = integrate(
            &NanAfter(Cell::new(0)),
            m,
            &[1.0, 0.0],
            &t,
            &SolverOptions::default(),
        )
        .unwrap();
        let Status::Failed { time, reason } = &s.status else {
            panic!("{m}: expected failure, got {:?}", s.status)
        };
        println!("{m:9} failed at {time}: {reason}");
        assert!(*time <= 0.3 + 1e-9, "{m}: {time}");
        // samples up to the last accepted step before t = 0.3 are kept
        assert!((3..=4).contains(&s.times.len()), "{m}: {:?}", s.times);
    }
}

#[test]
fn non_finite_rhs_at_t0_fails_at_t0() {
    struct Bad;
    impl OdeSystem for Bad {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&self, _t: f64, _x: &[f64], dx: &mut [f64]) {
            dx[0] = f64::INFINITY;
        }
    }
    let s = integrate(
        &Bad,
        Method::Bdf,
        &[0.0],
        &[0.0, 1.0],
        &SolverOptions::default(),
    )
    .unwrap();
    assert!(matches!(s.status, Status::Failed { time, .. } if time == 0.0));
    assert_eq!(s.times, vec![0.0]);
}

#[test]
fn max_steps_exceeded_is_a_failure() {
    let osc = Oscillator::undamped(10.0);
    let opts = SolverOptions {
        max_steps: 20,
        ..SolverOptions::default()
    };
    for m in Method::ALL {
        let s = integrate(&osc, m, &[1.0, 0.0], &linspace(0.0, 10.0, 11), &opts).unwrap();
        let Status::Failed { reason, .. } = &s.status else {
            panic!("{m}: {:?}", s.status)
        };
        assert!(reason.contains("maximum number of steps (20)"), "{reason}");
        assert_eq!(s.stats.steps, 20);
    }
}

#[test]
fn max_step_is_honoured() {
    let t = linspace(0.0, 1.0, 3);
    for m in Method::ALL {
        let free = integrate(
            &Decay::new(f64::INFINITY),
            m,
            &[1.0],
            &t,
            &SolverOptions::default(),
        )
        .unwrap();
        let opts = SolverOptions {
            max_step: Some(0.01),
            ..SolverOptions::default()
        };
        let capped = integrate(&Decay::new(f64::INFINITY), m, &[1.0], &t, &opts).unwrap();
        assert!(capped.status.is_complete(), "{m}: {:?}", capped.status);
        println!(
            "{m:9} free {} steps, capped {} steps",
            free.stats.steps, capped.stats.steps
        );
        assert!(
            free.stats.steps < 100,
            "{m}: the cap must be what forces the steps"
        );
        assert!(
            capped.stats.steps >= 100,
            "{m}: {} steps",
            capped.stats.steps
        );
        let x1 = capped.states.last().unwrap()[0];
        assert!((x1 - (-1.0f64).exp()).abs() < 1e-5, "{m}: x(1) = {x1}");
    }
}

#[test]
fn bad_options_name_the_field() {
    let osc = Oscillator::undamped(1.0);
    let base = SolverOptions::default();
    let cases: Vec<(&str, SolverOptions)> = vec![
        (
            "rtol",
            SolverOptions {
                rtol: 0.0,
                ..base.clone()
            },
        ),
        (
            "rtol",
            SolverOptions {
                rtol: f64::NAN,
                ..base.clone()
            },
        ),
        (
            "rtol",
            SolverOptions {
                rtol: 1.0,
                ..base.clone()
            },
        ),
        (
            "atol",
            SolverOptions {
                atol: -1.0,
                ..base.clone()
            },
        ),
        (
            "atol",
            SolverOptions {
                atol: f64::INFINITY,
                ..base.clone()
            },
        ),
        (
            "max_step",
            SolverOptions {
                max_step: Some(0.0),
                ..base.clone()
            },
        ),
        (
            "initial_step",
            SolverOptions {
                initial_step: Some(f64::NAN),
                ..base.clone()
            },
        ),
        (
            "max_steps",
            SolverOptions {
                max_steps: 0,
                ..base.clone()
            },
        ),
    ];
    for (field, opts) in cases {
        let e = integrate(&osc, Method::Bdf, &[1.0, 0.0], &[0.0, 1.0], &opts).unwrap_err();
        assert!(
            matches!(&e, IntegrateError::InvalidOption { field: f, .. } if *f == field),
            "{e:?}"
        );
        let msg = e.to_string();
        assert!(msg.contains(field) && msg.contains("allowed"), "{msg}");
    }
}

#[test]
fn bad_times_and_states_are_errors() {
    let osc = Oscillator::undamped(1.0);
    let o = SolverOptions::default();
    let run = |x0: &[f64], t: &[f64]| integrate(&osc, Method::Tsit45, x0, t, &o).unwrap_err();
    assert_eq!(
        run(&[1.0, 0.0], &[0.0]),
        IntegrateError::TooFewOutputTimes { len: 1 }
    );
    assert_eq!(
        run(&[1.0, 0.0], &[0.0, 1.0, 1.0]),
        IntegrateError::TimesNotIncreasing { index: 2 }
    );
    assert_eq!(
        run(&[1.0, 0.0], &[0.0, f64::NAN]),
        IntegrateError::NonFiniteTime { index: 1 }
    );
    assert_eq!(
        run(&[1.0], &[0.0, 1.0]),
        IntegrateError::StateLength {
            expected: 2,
            got: 1
        }
    );
    assert_eq!(
        run(&[1.0, f64::NAN], &[0.0, 1.0]),
        IntegrateError::NonFiniteInitialState { index: 1 }
    );
}
