//! Test problems with their reference solutions.

use std::cell::Cell;

use nalgebra::DMatrix;

use crate::integrate::OdeSystem;

/// Damped harmonic oscillator `q'' = -w^2 q - 2 zeta w q'`, `x = [q, q']`, `w` in rad/s.
pub struct Oscillator {
    pub w: f64,
    pub zeta: f64,
}

impl Oscillator {
    pub fn undamped(w: f64) -> Self {
        Self { w, zeta: 0.0 }
    }

    /// Exact state at `t` (s) for the undamped oscillator from `x0 = [1, 0]`.
    pub fn exact(&self, t: f64) -> [f64; 2] {
        [(self.w * t).cos(), -self.w * (self.w * t).sin()]
    }

    /// Energy per unit mass `(q'^2 + w^2 q^2) / 2` (J/kg for q in m).
    pub fn energy(&self, x: &[f64]) -> f64 {
        0.5 * (x[1] * x[1] + self.w * self.w * x[0] * x[0])
    }

    /// Error of `x` against [`Self::exact`], relative to the amplitudes (1 and `w`).
    pub fn scaled_error(&self, t: f64, x: &[f64]) -> f64 {
        let e = self.exact(t);
        ((x[0] - e[0]).abs()).max((x[1] - e[1]).abs() / self.w)
    }
}

impl OdeSystem for Oscillator {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = -self.w * self.w * x[0] - 2.0 * self.zeta * self.w * x[1];
    }
    fn jacobian(&self, _t: f64, _x: &[f64], jac: &mut DMatrix<f64>) {
        jac[(0, 0)] = 0.0;
        jac[(0, 1)] = 1.0;
        jac[(1, 0)] = -self.w * self.w;
        jac[(1, 1)] = -2.0 * self.zeta * self.w;
    }
}

/// Two modes like the arm's: a slow joint mode (`w_slow` rad/s) driving a fast, lightly
/// damped structural mode (`w_fast` rad/s, damping ratio `zeta`) whose quasi-static
/// deflection is `0.01 q_slow`. `x = [q_slow, q_fast, q_slow', q_fast']`.
pub struct TwoModes {
    pub w_slow: f64,
    pub w_fast: f64,
    pub zeta: f64,
}

impl OdeSystem for TwoModes {
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[2];
        dx[1] = x[3];
        dx[2] = -self.w_slow * self.w_slow * x[0];
        let wf2 = self.w_fast * self.w_fast;
        dx[3] = -wf2 * (x[1] - 0.01 * x[0]) - 2.0 * self.zeta * self.w_fast * x[3];
    }
    fn jacobian(&self, _t: f64, _x: &[f64], jac: &mut DMatrix<f64>) {
        jac.fill(0.0);
        jac[(0, 2)] = 1.0;
        jac[(1, 3)] = 1.0;
        jac[(2, 0)] = -self.w_slow * self.w_slow;
        jac[(3, 0)] = 0.01 * self.w_fast * self.w_fast;
        jac[(3, 1)] = -self.w_fast * self.w_fast;
        jac[(3, 3)] = -2.0 * self.zeta * self.w_fast;
    }
}

/// Robertson's chemical kinetics (Robertson 1966), stiff:
/// `y1' = -0.04 y1 + 1e4 y2 y3`, `y2' = 0.04 y1 - 1e4 y2 y3 - 3e7 y2^2`, `y3' = 3e7 y2^2`,
/// `y(0) = (1, 0, 0)`.
pub struct Robertson;

impl Robertson {
    /// Reference solution at `t = 40`, from Hairer & Wanner, *Solving Ordinary Differential
    /// Equations II* (2nd ed., Springer 1996), Section IV.1 (about 10 correct digits).
    pub const Y40: [f64; 3] = [
        0.715_827_068_719_3,
        0.918_553_476_452_9e-5,
        0.284_163_745_746_2,
    ];
}

impl OdeSystem for Robertson {
    fn dim(&self) -> usize {
        3
    }
    fn rhs(&self, _t: f64, y: &[f64], d: &mut [f64]) {
        d[0] = -0.04 * y[0] + 1.0e4 * y[1] * y[2];
        d[1] = 0.04 * y[0] - 1.0e4 * y[1] * y[2] - 3.0e7 * y[1] * y[1];
        d[2] = 3.0e7 * y[1] * y[1];
    }
    fn jacobian(&self, _t: f64, y: &[f64], j: &mut DMatrix<f64>) {
        j[(0, 0)] = -0.04;
        j[(0, 1)] = 1.0e4 * y[2];
        j[(0, 2)] = 1.0e4 * y[1];
        j[(1, 0)] = 0.04;
        j[(1, 1)] = -1.0e4 * y[2] - 6.0e7 * y[1];
        j[(1, 2)] = -1.0e4 * y[1];
        j[(2, 0)] = 0.0;
        j[(2, 1)] = 6.0e7 * y[1];
        j[(2, 2)] = 0.0;
    }
}

/// `x' = x^2`, `x(0) = 1`: exact solution `1 / (1 - t)` blows up at `t = 1` s.
/// Uses the default finite-difference Jacobian.
pub struct BlowUp;

impl OdeSystem for BlowUp {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[0] * x[0];
    }
}

/// `x' = -x` (exact `exp(-t)`), whose `check` rejects every state at `t >= fail_at` (s).
/// Counts its `rhs` calls in a `Cell` (scratch behind `&self`).
pub struct Decay {
    pub fail_at: f64,
    pub calls: Cell<usize>,
}

impl Decay {
    pub fn new(fail_at: f64) -> Self {
        Self {
            fail_at,
            calls: Cell::new(0),
        }
    }
}

impl OdeSystem for Decay {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        self.calls.set(self.calls.get() + 1);
        dx[0] = -x[0];
    }
    fn check(&self, t: f64, _x: &[f64]) -> Result<(), String> {
        if t >= self.fail_at {
            Err(format!("mass matrix singular at t = {t}"))
        } else {
            Ok(())
        }
    }
}

/// Evenly spaced times `t0, .., t1` (`n` points, s).
pub fn linspace(t0: f64, t1: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| t0 + (t1 - t0) * i as f64 / (n - 1) as f64)
        .collect()
}
