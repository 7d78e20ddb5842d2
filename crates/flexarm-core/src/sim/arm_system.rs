//! The arm under a controller as a first-order system `x' = f(t, x)`, x = [q, qdot].

use std::cell::RefCell;
use std::sync::Arc;

use nalgebra::DMatrix;

use crate::control::Controller;
use crate::integrate::OdeSystem;
use crate::model::dynamics::{Dynamics, Workspace};
use crate::model::inertia::MAX_DOF;
use crate::model::kernel::Kernel;
use crate::model::torsion_table::TorsionTable;
use crate::model::ArmModel;
use crate::trajectory::Reference;

/// Scratch of one system (interior mutability: the integrator calls through `&self`).
struct Scratch {
    ws: Workspace,
    /// The state with prescribed joints replaced by their reference.
    q: Vec<f64>,
    qd: Vec<f64>,
    dtau: [Vec<f64>; 2],
    col: Vec<f64>,
    /// The latest right-hand-side failure (time, reason); cleared at every accepted step.
    failure: Option<(f64, String)>,
    /// With configuration-dependent link-1 torsion shapes: a copy of the dynamics whose
    /// link-1 torsion data are set from theta2 at every evaluation.
    varied: Option<Dynamics>,
}

/// The dynamics to evaluate at `theta2` (rad): `base`, or `varied` with link 1's torsion
/// Gram matrix and stiffness taken from `table` at theta2 (no allocation).
fn dynamics_at<'s>(
    base: &'s Dynamics,
    table: Option<&TorsionTable>,
    varied: &'s mut Option<Dynamics>,
    theta2: f64,
) -> &'s Dynamics {
    match (table, varied) {
        (Some(t), Some(v)) => {
            let node = t.at(theta2);
            v.mass.torsion_gram[0] = node.gram;
            v.elastic.torsion[0] = node.stiffness;
            v
        }
        _ => base,
    }
}

/// The closed (or open) loop: dynamics plus a controller.
pub struct ArmSystem<'a, C: Controller + ?Sized> {
    dynamics: &'a Dynamics,
    controller: &'a C,
    table: Option<&'a TorsionTable>,
    scratch: RefCell<Scratch>,
}

impl<'a, C: Controller + ?Sized> ArmSystem<'a, C> {
    /// Couples `dynamics` with `controller`.
    pub fn new(dynamics: &'a Dynamics, controller: &'a C) -> Self {
        let n = dynamics.dof();
        Self {
            dynamics,
            controller,
            table: None,
            scratch: RefCell::new(Scratch {
                ws: dynamics.workspace(),
                q: vec![0.0; n],
                qd: vec![0.0; n],
                dtau: [vec![0.0; 2 * n], vec![0.0; 2 * n]],
                col: vec![0.0; n],
                failure: None,
                varied: None,
            }),
        }
    }

    /// With link 1's torsion shapes following theta2 from `table`
    /// (`ArmModel::link1_torsion`; `None` keeps the fixed shapes). The derivatives of
    /// the shapes with respect to theta2 are neglected: not energy-conserving.
    pub fn with_link1_torsion(mut self, table: Option<&'a TorsionTable>) -> Self {
        self.table = table;
        self.scratch.get_mut().varied = table.map(|_| self.dynamics.clone());
        self
    }
}

/// The compiled kernel a run of `model` uses ([`Kernel::shared`]): none with link 1's
/// configuration-dependent torsion table (the model's mass data change with theta2, so the
/// generic code serves it), nor where the host's code generator fails (the run then uses
/// the generic code, with the same results).
pub fn run_kernel(model: &ArmModel) -> Option<Arc<Kernel>> {
    if model.link1_torsion.is_some() {
        return None;
    }
    Kernel::shared(&model.dynamics).ok()
}

impl<C: Controller + ?Sized> ArmSystem<'_, C> {
    /// With the model's compiled kernel (`None`: the generic code). The kernel must have
    /// been traced from this system's model; another one is ignored. With link 1's torsion
    /// table the evaluations use a varied copy of the model, which the kernel does not serve.
    pub fn with_kernel(mut self, kernel: Option<Arc<Kernel>>) -> Self {
        if let Some(k) = kernel {
            let ws = &mut self.scratch.get_mut().ws;
            if self.dynamics.attach_kernel(ws, k).is_err() {
                debug_assert!(false, "kernel of another model");
            }
        }
        self
    }

    /// Whether the right-hand side and the Jacobian use a compiled kernel.
    pub fn is_compiled(&self) -> bool {
        self.table.is_none() && self.scratch.borrow().ws.is_compiled()
    }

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

    /// `x = [q; qdot]` and `q' = qdot` (or the prescribed rate, whose row the Jacobian zeroes).
    fn second_order(&self) -> bool {
        true
    }

    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        let n = self.dynamics.dof();
        let (q, qd) = x.split_at(n);
        let s = &mut *self.scratch.borrow_mut();
        let mut qdd = [0.0; MAX_DOF];
        let d = dynamics_at(self.dynamics, self.table, &mut s.varied, q[1]);
        let result = match self.controller.prescribed(t) {
            None => {
                dx[..n].copy_from_slice(qd);
                let tau = self.controller.torques(t, q, qd);
                d.forward(q, qd, tau, &mut s.ws, &mut qdd)
            }
            Some(r) => {
                let accel = drive_state(d, &r, q, qd, &mut s.q, &mut s.qd);
                dx[..n].copy_from_slice(&s.qd);
                d.forward_driven(&s.q, &s.qd, [0.0; 2], accel, &mut s.ws, &mut qdd)
                    .map(|_| ())
            }
        };
        match result {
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
        let s = &mut *self.scratch.borrow_mut();
        let d = dynamics_at(self.dynamics, self.table, &mut s.varied, q[1]);
        if let Some(r) = self.controller.prescribed(t) {
            let accel = drive_state(d, &r, q, qd, &mut s.q, &mut s.qd);
            let ok = d.state_jacobian_driven(&s.q, &s.qd, [0.0; 2], accel, &mut s.ws, jac);
            if ok.is_err() {
                jac.fill(f64::NAN);
                return;
            }
            // A prescribed joint's state is a given function of time: no row, no column.
            for (j, a) in accel.iter().enumerate() {
                if a.is_some() && !(j == 1 && d.joint2_locked()) {
                    for k in [j, n + j] {
                        jac.row_mut(k).fill(0.0);
                        jac.column_mut(k).fill(0.0);
                    }
                }
            }
            return;
        }
        let tau = self.controller.torques(t, q, qd);
        if d.state_jacobian(q, qd, tau, &mut s.ws, jac).is_err() {
            jac.fill(f64::NAN);
            return;
        }
        if self.controller.torque_jacobian(t, q, qd, &mut s.dtau) {
            // d qddot / dx += M^-1 [dtau/dx; 0]
            for c in 0..2 * n {
                s.col.fill(0.0);
                s.col[0] = s.dtau[0][c];
                s.col[1] = s.dtau[1][c];
                d.solve_mass(&mut s.ws, &mut s.col);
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

/// Copies the state (q, qdot) into (`qs`, `qds`) with each prescribed joint replaced by
/// its reference angle and rate, and returns the joint accelerations to impose. A
/// one-link arm's locked joint 2 keeps its state (at rest at 0) whatever the reference.
pub(crate) fn drive_state(
    d: &Dynamics,
    r: &Reference,
    q: &[f64],
    qd: &[f64],
    qs: &mut [f64],
    qds: &mut [f64],
) -> [Option<f64>; 2] {
    qs.copy_from_slice(q);
    qds.copy_from_slice(qd);
    let mut accel = [None; 2];
    for (j, a) in accel.iter_mut().enumerate() {
        if j == 1 && d.joint2_locked() {
            *a = Some(0.0);
            continue;
        }
        qs[j] = r.angle[j];
        qds[j] = r.rate[j];
        *a = Some(r.acceleration[j]);
    }
    accel
}
