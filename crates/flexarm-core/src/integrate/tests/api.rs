//! Method names, the observer variant, the default Jacobian, negative and shifted times.

use std::cell::Cell;
use std::ops::ControlFlow;

use nalgebra::DMatrix;

use super::problems::{linspace, Oscillator, Robertson};
use crate::integrate::{
    finite_difference_jacobian, integrate, integrate_with, Method, OdeSystem, SolverOptions, Status,
};

#[test]
fn method_names_round_trip() {
    for (m, name) in Method::ALL.iter().zip(Method::NAMES) {
        assert_eq!(m.to_string(), name);
        assert_eq!(name.parse::<Method>().unwrap(), *m);
        assert_eq!(name.to_uppercase().parse::<Method>().unwrap(), *m);
    }
    let e = "euler".parse::<Method>().unwrap_err().to_string();
    assert!(
        e.contains("euler") && e.contains("bdf, esdirk34, trbdf2, rk"),
        "{e}"
    );
}

#[test]
fn observer_streams_and_can_stop() {
    let osc = Oscillator::undamped(10.0);
    let t = linspace(0.0, 1.0, 11);
    let mut seen = Vec::new();
    let report = integrate_with(
        &osc,
        Method::Esdirk34,
        &[1.0, 0.0],
        &t,
        &SolverOptions::default(),
        |t, x| {
            seen.push((t, x[0]));
            if seen.len() == 3 {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        },
    )
    .unwrap();
    assert_eq!(report.samples, 3);
    assert_eq!(report.status, Status::Stopped { time: 0.2 });
    assert_eq!(seen.len(), 3);
    assert!((seen[2].1 - (2.0f64).cos()).abs() < 1e-4);
}

#[test]
fn default_finite_difference_jacobian_matches_analytic() {
    let y = [0.9, 2.0e-5, 0.1];
    let mut exact = DMatrix::zeros(3, 3);
    Robertson.jacobian(0.0, &y, &mut exact);
    let mut fd = DMatrix::zeros(1, 1); // wrong shape is fixed up
    finite_difference_jacobian(&Robertson, 0.0, &y, &mut fd);
    for i in 0..3 {
        for j in 0..3 {
            // truncation error of the absolute step h = 1.5e-8 on y2 = 2e-5: 3e7 * h = 0.45
            let tol = 1e-6 * exact[(i, j)].abs().max(1.0) + 0.5;
            assert!(
                (fd[(i, j)] - exact[(i, j)]).abs() < tol,
                "({i},{j}) {} vs {}",
                fd[(i, j)],
                exact[(i, j)]
            );
        }
    }
}

/// The oscillator with no analytic Jacobian: the implicit methods use the default.
struct FdOscillator(Cell<usize>);

impl OdeSystem for FdOscillator {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        self.0.set(self.0.get() + 1);
        dx[0] = x[1];
        dx[1] = -100.0 * x[0];
    }
}

#[test]
fn finite_difference_default_works_and_counts_are_consistent() {
    let sys = FdOscillator(Cell::new(0));
    let t_end = 2.0 * std::f64::consts::PI / 10.0;
    let s = integrate(
        &sys,
        Method::Bdf,
        &[1.0, 0.0],
        &[0.0, t_end],
        &SolverOptions::default(),
    )
    .unwrap();
    assert!(s.status.is_complete());
    assert!((s.states[1][0] - 1.0).abs() < 1e-4);
    // every rhs call is either the solver's or one of the dim + 1 per FD Jacobian
    assert_eq!(sys.0.get(), s.stats.rhs_evals + 3 * s.stats.jacobian_evals);
}

#[test]
fn shifted_and_negative_start_times() {
    let osc = Oscillator::undamped(10.0);
    let t0 = -3.0;
    let t = linspace(t0, t0 + 0.5, 6);
    let s = integrate(
        &osc,
        Method::Tsit45,
        &[1.0, 0.0],
        &t,
        &SolverOptions::default(),
    )
    .unwrap();
    assert!(s.status.is_complete());
    let x = s.states.last().unwrap();
    assert!((x[0] - (10.0f64 * 0.5).cos()).abs() < 1e-4);
    assert_eq!(s.times, t);
}
