//! The arm under a controller as a first-order system `x' = f(t, x)`, x = [q, qdot].

use std::cell::RefCell;

use nalgebra::DMatrix;

use crate::control::Controller;
use crate::integrate::OdeSystem;
use crate::model::dynamics::{Dynamics, Workspace};
use crate::model::inertia::MAX_DOF;

/// Scratch of one system (interior mutability: the integrator calls through `&self`).
struct Scratch {
    ws: Workspace,
    dtau: [Vec<f64>; 2],
    col: Vec<f64>,
    /// The latest right-hand-side failure (time, reason); cleared at every accepted step.
    failure: Option<(f64, String)>,
}

/// The closed (or open) loop: dynamics plus a controller.
pub struct ArmSystem<'a, C: Controller + ?Sized> {
    dynamics: &'a Dynamics,
    controller: &'a C,
    scratch: RefCell<Scratch>,
}

impl<'a, C: Controller + ?Sized> ArmSystem<'a, C> {
    /// Couples `dynamics` with `controller`.
    pub fn new(dynamics: &'a Dynamics, controller: &'a C) -> Self {
        let n = dynamics.dof();
        Self {
            dynamics,
            controller,
            scratch: RefCell::new(Scratch {
                ws: dynamics.workspace(),
                dtau: [vec![0.0; 2 * n], vec![0.0; 2 * n]],
                col: vec![0.0; n],
                failure: None,
            }),
        }
    }
}

impl<C: Controller + ?Sized> ArmSystem<'_, C> {
    /// The last failure of the equations of motion since the last accepted step:
    /// time (s) of the evaluation and the reason.
    pub fn last_failure(&self) -> Option<(f64, String)> {
        self.scratch.borrow().failure.clone()
    }
}

impl<C: Controller + ?Sized> OdeSystem for ArmSystem<'_, C> {
    fn dim(&self) -> usize {
        2 * self.dynamics.dof()
    }

    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        let n = self.dynamics.dof();
        let (q, qd) = x.split_at(n);
        dx[..n].copy_from_slice(qd);
        let tau = self.controller.torques(t, q, qd);
        let mut s = self.scratch.borrow_mut();
        let mut qdd = [0.0; MAX_DOF];
        match self.dynamics.forward(q, qd, tau, &mut s.ws, &mut qdd) {
            Ok(()) => dx[n..].copy_from_slice(&qdd[..n]),
            Err(e) => {
                s.failure = Some((t, e.to_string()));
                dx[n..].fill(f64::NAN);
            }
        }
    }

    fn jacobian(&self, t: f64, x: &[f64], jac: &mut DMatrix<f64>) {
        let n = self.dynamics.dof();
        let (q, qd) = x.split_at(n);
        let tau = self.controller.torques(t, q, qd);
        let s = &mut *self.scratch.borrow_mut();
        if self
            .dynamics
            .state_jacobian(q, qd, tau, &mut s.ws, jac)
            .is_err()
        {
            jac.fill(f64::NAN);
            return;
        }
        if self.controller.torque_jacobian(t, q, qd, &mut s.dtau) {
            // d qddot / dx += M^-1 [dtau/dx; 0]
            for c in 0..2 * n {
                s.col.fill(0.0);
                s.col[0] = s.dtau[0][c];
                s.col[1] = s.dtau[1][c];
                self.dynamics.solve_mass(&mut s.ws, &mut s.col);
                for r in 0..n {
                    jac[(n + r, c)] += s.col[r];
                }
            }
        }
    }

    /// A right-hand-side failure inside a step the solver then rejected is not a
    /// failure of the run: the solver retries with a smaller step. So an accepted
    /// step clears it; if the run does fail, [`ArmSystem::last_failure`] says why.
    fn check(&self, _t: f64, _x: &[f64]) -> Result<(), String> {
        self.scratch.borrow_mut().failure = None;
        Ok(())
    }
}
