//! Forward dynamics with joints driven by a given acceleration (contract section 8).
//!
//! A prescribed joint (a kinematic drive) and the locked joint 2 of a one-link arm
//! follow a given acceleration `a_j` instead of a torque: its equation is dropped and
//! the others carry the acceleration, `M_ee qddot_e = Q_e - h_e - M_ej a_j`. The torque
//! the drive needs is then `tau_j = M_j. qddot + h_j`. The partition is solved with the
//! full mass matrix whose locked rows and columns are replaced by the identity's, so the
//! one factorization (and the state Jacobian built on it) serves every case.

use super::dynamics::{solve, Dynamics, DynamicsError, Workspace};

impl Dynamics {
    /// Whether joint 2 is locked at rest whatever the controller asks (one-link arms).
    pub fn joint2_locked(&self) -> bool {
        self.geometry.links == 1
    }

    /// Forward dynamics with joint `j` torque-driven by `tau[j]` (N m) where `accel[j]` is
    /// `None`, and following the acceleration `accel[j]` (rad/s^2) where it is given (with
    /// one link joint 2 always follows 0). Writes qddot into `qdd` and returns the joint
    /// torques: the given ones, and for the driven joints the torque their drive needs (N m).
    pub fn forward_driven(
        &self,
        q: &[f64],
        qd: &[f64],
        tau: [f64; 2],
        accel: [Option<f64>; 2],
        ws: &mut Workspace,
        qdd: &mut [f64],
    ) -> Result<[f64; 2], DynamicsError> {
        if q.iter().chain(qd).any(|x| !x.is_finite()) {
            return Err(DynamicsError::NonFinite);
        }
        let mut accel = accel;
        if self.joint2_locked() {
            accel[1] = Some(0.0);
        }
        let free = accel.iter().all(Option::is_none);
        if self.forward_compiled(q, qd, tau, free, ws, qdd) {
            return Ok(tau);
        }
        ws.terms.bias_into(&mut ws.rhs);
        ws.rhs.neg_mut();
        let n = self.dof();
        for (j, a) in accel.iter().enumerate() {
            ws.locked[j] = a.is_some();
            match a {
                None => ws.rhs[j] += tau[j],
                Some(a) if *a != 0.0 => {
                    for i in 0..n {
                        ws.rhs[i] -= ws.terms.mass[(i, j)] * a;
                    }
                }
                Some(_) => {}
            }
        }
        for (j, a) in accel.iter().enumerate() {
            if let Some(a) = a {
                ws.rhs[j] = *a;
            }
        }
        self.factorize(ws)?;
        solve(ws);
        qdd[..n].copy_from_slice(ws.rhs.as_slice());
        let mut out = tau;
        for (j, a) in accel.iter().enumerate() {
            if a.is_some() {
                let t = &ws.terms;
                let inertial: f64 = (0..n).map(|k| t.mass[(j, k)] * qdd[k]).sum();
                out[j] = inertial + t.coriolis[j] + t.gravity[j] + t.elastic[j] + t.damping[j];
            }
        }
        Ok(out)
    }
}
