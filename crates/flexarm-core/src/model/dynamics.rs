//! Forward dynamics, energies and the state Jacobian of the arm.
//!
//! [`Dynamics`] is immutable model data; all scratch lives in a [`Workspace`]
//! created once per simulation, so evaluating the right-hand side never
//! allocates.

use std::fmt;

use nalgebra::{Cholesky, DMatrix, DVector, Dyn};
use num_dual::Dual64;

use super::attached::{buffer_lengths, Attached, Derivatives};
use super::inertia::{ElasticData, MassData};
use super::inverse_dynamics::inverse_dynamics_at;
use super::kinematics::Geometry;
use super::mass_bias::{evaluate, evaluate_forces, Terms};
use super::scalar::Real;

/// The equations of motion `M(q) qddot + h(q, qdot) = Q` of one model.
#[derive(Clone, Debug, PartialEq)]
pub struct Dynamics {
    /// Kinematic geometry.
    pub geometry: Geometry,
    /// Inertial modal data.
    pub mass: MassData,
    /// Stiffness and damping data.
    pub elastic: ElasticData,
    /// Gravitational acceleration g (m/s^2), acting along -Z.
    pub gravity: f64,
}

/// Scratch space for [`Dynamics`] evaluations (allocated once).
#[derive(Clone, Debug)]
pub struct Workspace {
    /// Terms at the last evaluation (f64) by the generic code, [`Dynamics::terms_into`] or a
    /// forward call with a joint driven or locked (see [`is_fused`](Self::is_fused)).
    pub terms: Terms<f64>,
    dual: Terms<Dual64>,
    q_dual: Vec<Dual64>,
    qd_dual: Vec<Dual64>,
    qdd_dual: Vec<Dual64>,
    r_dual: Vec<Dual64>,
    pub(super) chol: Option<Cholesky<f64, Dyn>>,
    spare: DMatrix<f64>,
    /// Whether the last forward call was the compiled one of the free arm (`model::kernel`).
    pub(super) fused: bool,
    /// Whether the factor of that call is still in `ky` rather than in `chol`.
    pub(super) factor_pending: bool,
    pub(super) rhs: DVector<f64>,
    /// Joints whose acceleration was given at the last forward evaluation.
    pub(super) locked: [bool; 2],
    /// The compiled kernel, if one is attached ([`Dynamics::attach_kernel`]).
    pub(super) kernel: Option<Attached>,
    /// Input and output buffers of the kernel.
    pub(super) kx: Vec<f64>,
    pub(super) ky: Vec<f64>,
}

impl Workspace {
    /// Whether a compiled kernel is attached (used with the model it was attached for).
    pub fn is_compiled(&self) -> bool {
        self.kernel.is_some()
    }

    /// Whether the last forward call was the compiled one of the free arm (no joint driven
    /// or locked; false again after [`Dynamics::terms_into`]), which leaves
    /// [`terms`](Self::terms) as they were ([`Dynamics::terms_into`] fills them).
    pub fn is_fused(&self) -> bool {
        self.fused
    }

    /// The n x n storage of the factor (the previous one's, no allocation).
    pub(super) fn factor_storage(&mut self) -> DMatrix<f64> {
        match self.chol.take() {
            Some(ch) => ch.unpack_dirty(),
            None => std::mem::replace(&mut self.spare, DMatrix::zeros(0, 0)),
        }
    }
}

/// A failure of the equations of motion.
#[derive(Clone, Debug, PartialEq)]
pub enum DynamicsError {
    /// The mass matrix is not positive definite (or not finite) at this configuration.
    SingularMass,
    /// A state component is NaN or infinite.
    NonFinite,
}

impl fmt::Display for DynamicsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::SingularMass => f.write_str("mass matrix is singular or not positive definite"),
            Self::NonFinite => f.write_str("state is not finite"),
        }
    }
}

impl std::error::Error for DynamicsError {}

/// Total energy split into its parts (J).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Energy {
    /// Kinetic energy T.
    pub kinetic: f64,
    /// Gravitational potential energy (zero at Z = 0).
    pub gravity: f64,
    /// Elastic strain energy.
    pub elastic: f64,
}

impl Energy {
    /// T + V (J).
    pub fn total(&self) -> f64 {
        self.kinetic + self.gravity + self.elastic
    }
}

impl Dynamics {
    /// Number of generalized coordinates.
    pub fn dof(&self) -> usize {
        self.geometry.layout.dof()
    }

    /// A workspace sized for this model.
    pub fn workspace(&self) -> Workspace {
        let n = self.dof();
        let (nx, ny) = buffer_lengths(n);
        Workspace {
            terms: Terms::new(n),
            dual: Terms::new(n),
            q_dual: vec![Dual64::from(0.0); n],
            qd_dual: vec![Dual64::from(0.0); n],
            qdd_dual: vec![Dual64::from(0.0); n],
            r_dual: vec![Dual64::from(0.0); n],
            chol: None,
            spare: DMatrix::zeros(n, n),
            fused: false,
            factor_pending: false,
            rhs: DVector::zeros(n),
            locked: [false; 2],
            kernel: None,
            kx: vec![0.0; nx],
            ky: vec![0.0; ny],
        }
    }

    /// Evaluates M and every part of h at (q, qdot) into a [`Terms`] of any scalar type.
    pub fn terms<S: Real>(&self, q: &[S], qd: &[S], out: &mut Terms<S>) {
        evaluate(
            &self.geometry,
            &self.mass,
            &self.elastic,
            self.gravity,
            q,
            qd,
            out,
        );
    }

    /// Forward dynamics: `qddot = M^-1 (Q - h)`, Q = [tau1, tau2, 0, ..] (N m). With one
    /// link joint 2 is locked (its torque is ignored), see [`forward_driven`](Self::forward_driven).
    pub fn forward(
        &self,
        q: &[f64],
        qd: &[f64],
        tau: [f64; 2],
        ws: &mut Workspace,
        qdd: &mut [f64],
    ) -> Result<(), DynamicsError> {
        self.forward_driven(q, qd, tau, [None; 2], ws, qdd)
            .map(|_| ())
    }

    /// Solves `M x = v` in place with the mass matrix of the last [`forward`](Self::forward)
    /// or [`state_jacobian`](Self::state_jacobian) call (a locked joint's entry is 0).
    pub fn solve_mass(&self, ws: &mut Workspace, v: &mut [f64]) {
        let n = self.dof();
        ws.rhs.as_mut_slice().copy_from_slice(&v[..n]);
        lock_rows(ws);
        solve(ws);
        v[..n].copy_from_slice(ws.rhs.as_slice());
    }

    /// Cholesky factorization of the mass matrix in `ws.terms`, reusing the
    /// previous factor's storage (no allocation).
    /// The rows and columns of the joints in `ws.locked` are replaced by those of the
    /// identity, so that the factor solves the partition `M_ee x_e = v_e`, `x_j = v_j`.
    pub(super) fn factorize(&self, ws: &mut Workspace) -> Result<(), DynamicsError> {
        ws.factor_pending = false;
        let mut m = ws.factor_storage();
        m.copy_from(&ws.terms.mass);
        for j in 0..2 {
            if ws.locked[j] {
                m.row_mut(j).fill(0.0);
                m.column_mut(j).fill(0.0);
                m[(j, j)] = 1.0;
            }
        }
        ws.chol = Cholesky::new(m);
        if ws.chol.is_none() {
            ws.spare = DMatrix::zeros(self.dof(), self.dof());
            return Err(DynamicsError::SingularMass);
        }
        Ok(())
    }

    /// Energy at (q, qdot), split into kinetic, gravity and elastic parts (J). M and K q come
    /// from [`terms_into`](Self::terms_into): compiled when `ws` has a kernel attached, with
    /// the generic code's bits.
    pub fn energy(&self, q: &[f64], qd: &[f64], ws: &mut Workspace) -> Energy {
        self.terms_into(q, qd, ws);
        let (kinetic, elastic) = kinetic_and_strain(q, qd, &ws.terms);
        Energy {
            kinetic,
            gravity: self.gravity_potential(q),
            elastic,
        }
    }

    /// Total energy T + V for any scalar type (for exact time derivatives along a motion).
    pub fn total_energy<S: Real>(&self, q: &[S], qd: &[S], terms: &mut Terms<S>) -> S {
        self.terms(q, qd, terms);
        let (t, e) = kinetic_and_strain(q, qd, terms);
        t + e + self.gravity_potential(q)
    }

    /// Gravitational potential `g * sum(mass * height)` (J), heights Z from the joint-1 axis.
    pub fn gravity_potential<S: Real>(&self, q: &[S]) -> S {
        let p = self.geometry.pose(q);
        let md = &self.mass;
        let mut v = S::zero();
        for l in 0..2 {
            for a in 0..self.geometry.object_count(l) {
                v += p.objects[l][a].z * md.link_gram[l][0][a];
            }
        }
        v += p.tips[0].z * md.housing_mass + p.payload.z * md.payload_mass;
        v * self.gravity
    }

    /// Jacobian of the state equations `x' = [qdot, qddot(q, qdot)]` with respect to
    /// x = [q, qdot] at fixed joint torques, exact (forward-mode AD); `jac` is 2n x 2n.
    ///
    /// With `r(q, qdot, qddot) = M qddot + h` ([`inverse_dynamics`](super::inverse_dynamics::inverse_dynamics)) and `r = Q` fixed,
    /// `d qddot/dx = -M^-1 dr/dx` at `qddot = qddot(x)`: one dual pass of the O(n) inverse
    /// dynamics per column and one factorization of M for all of them (the qdot columns share
    /// one pose and pose Jacobian).
    pub fn state_jacobian(
        &self,
        q: &[f64],
        qd: &[f64],
        tau: [f64; 2],
        ws: &mut Workspace,
        jac: &mut DMatrix<f64>,
    ) -> Result<(), DynamicsError> {
        self.state_jacobian_driven(q, qd, tau, [None; 2], ws, jac)
    }

    /// [`state_jacobian`](Self::state_jacobian) with the joints of `accel` following the
    /// given accelerations (rad/s^2, [`forward_driven`](Self::forward_driven)): their
    /// acceleration rows are zero.
    pub fn state_jacobian_driven(
        &self,
        q: &[f64],
        qd: &[f64],
        tau: [f64; 2],
        accel: [Option<f64>; 2],
        ws: &mut Workspace,
        jac: &mut DMatrix<f64>,
    ) -> Result<(), DynamicsError> {
        let n = self.dof();
        let mut qdd = [0.0; super::inertia::MAX_DOF];
        self.forward_driven(q, qd, tau, accel, ws, &mut qdd)?;
        jac.fill(0.0);
        for i in 0..n {
            jac[(i, n + i)] = 1.0;
            ws.qdd_dual[i] = Dual64::from(qdd[i]);
        }
        // dr/dx column by column: from the compiled derivatives when a kernel is attached,
        // otherwise one dual pass of the inverse dynamics per column.
        let compiled = self.derivatives_in(q, qd, &qdd, ws);
        if let Derivatives::Solved(at) = compiled {
            for dir in 0..2 * n {
                for r in 0..n {
                    jac[(n + r, dir)] = ws.ky[at + dir * n + r];
                }
            }
            return Ok(());
        }
        for dir in 0..2 * n {
            if compiled == Derivatives::Raw {
                for r in 0..n {
                    ws.rhs[r] = -ws.ky[dir * n + r];
                }
            } else {
                self.dual_column(q, qd, dir, ws);
            }
            lock_rows(ws);
            solve(ws);
            for r in 0..n {
                jac[(n + r, dir)] = ws.rhs[r];
            }
        }
        Ok(())
    }

    /// `-dr/dx_dir` into `ws.rhs` by one dual pass of the inverse dynamics at
    /// `qddot = ws.qdd_dual`, seeded in state direction `dir`.
    fn dual_column(&self, q: &[f64], qd: &[f64], dir: usize, ws: &mut Workspace) {
        let n = self.dof();
        for i in 0..n {
            ws.q_dual[i] = Dual64::new(q[i], if dir == i { 1.0 } else { 0.0 });
            ws.qd_dual[i] = Dual64::new(qd[i], if dir == n + i { 1.0 } else { 0.0 });
        }
        // The qdot columns all have q without derivative part: the pose and its
        // columns of the first of them serve the others.
        inverse_dynamics_at(
            &self.geometry,
            &self.mass,
            &self.elastic,
            self.gravity,
            &ws.q_dual,
            &ws.qd_dual,
            &ws.qdd_dual,
            &mut ws.dual,
            &mut ws.r_dual,
            dir > n,
        );
        for r in 0..n {
            ws.rhs[r] = -ws.r_dual[r].eps;
        }
    }

    /// The same Jacobian as [`state_jacobian`](Self::state_jacobian) by an independent route:
    /// one dual pass of M and h per column, `d qddot = M^-1 (-dh - dM qddot)` (O(n^2) per
    /// column; kept as the cross-check of the fast path).
    pub fn state_jacobian_from_mass(
        &self,
        q: &[f64],
        qd: &[f64],
        tau: [f64; 2],
        ws: &mut Workspace,
        jac: &mut DMatrix<f64>,
    ) -> Result<(), DynamicsError> {
        let n = self.dof();
        let mut qdd = [0.0; super::inertia::MAX_DOF];
        self.forward(q, qd, tau, ws, &mut qdd)?;
        jac.fill(0.0);
        for i in 0..n {
            jac[(i, n + i)] = 1.0;
        }
        for dir in 0..2 * n {
            for i in 0..n {
                ws.q_dual[i] = Dual64::new(q[i], if dir == i { 1.0 } else { 0.0 });
                ws.qd_dual[i] = Dual64::new(qd[i], if dir == n + i { 1.0 } else { 0.0 });
            }
            let (qs, qds) = (
                std::mem::take(&mut ws.q_dual),
                std::mem::take(&mut ws.qd_dual),
            );
            let (g, md, ed) = (&self.geometry, &self.mass, &self.elastic);
            if dir < n {
                evaluate(g, md, ed, self.gravity, &qs, &qds, &mut ws.dual);
            } else {
                evaluate_forces(g, md, ed, self.gravity, &qs, &qds, &mut ws.dual);
            }
            ws.q_dual = qs;
            ws.qd_dual = qds;
            // d(qddot) = M^-1 (-dh - dM qddot)
            for r in 0..n {
                let t = &ws.dual;
                let mut v =
                    -(t.coriolis[r].eps + t.gravity[r].eps + t.elastic[r].eps + t.damping[r].eps);
                if dir < n {
                    for k in 0..n {
                        v -= t.mass[(r, k)].eps * qdd[k];
                    }
                }
                ws.rhs[r] = v;
            }
            lock_rows(ws);
            solve(ws);
            for r in 0..n {
                jac[(n + r, dir)] = ws.rhs[r];
            }
        }
        Ok(())
    }
}

/// A locked joint's acceleration does not change with the state: zero right-hand side.
fn lock_rows(ws: &mut Workspace) {
    for j in 0..2 {
        if ws.locked[j] {
            ws.rhs[j] = 0.0;
        }
    }
}

/// Solves `M x = ws.rhs` in place with the current factor.
pub(super) fn solve(ws: &mut Workspace) {
    ws.take_factor();
    if let Some(ch) = &ws.chol {
        ch.solve_mut(&mut ws.rhs);
    }
}

/// Kinetic energy `1/2 qdot^T M qdot` and strain energy `1/2 q^T K q` (J) from the terms at
/// (q, qdot).
fn kinetic_and_strain<S: Real>(q: &[S], qd: &[S], terms: &Terms<S>) -> (S, S) {
    let n = terms.dof();
    let half = S::from(0.5);
    let (mut t, mut e) = (S::zero(), S::zero());
    for i in 0..n {
        let mut mv = S::zero();
        for k in 0..n {
            mv += terms.mass[(i, k)] * qd[k];
        }
        t += mv * qd[i];
        e += terms.elastic[i] * q[i];
    }
    (t * half, e * half)
}
