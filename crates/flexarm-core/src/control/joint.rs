//! [`JointController`]: a law, the actuators, a reference and an optional
//! zero-order hold, as a [`Controller`] of the simulation.
//!
//! # Continuous control (default)
//!
//! The command is evaluated at every call from the measured state. The torque
//! Jacobian `d tau / d [q, qdot]` is exact: the law's joint-state part is
//! differentiated with dual numbers (through the rigid model's terms), the `ffc`
//! part is linear, and the drive contributes `d tau / d u` (zero where a limit is
//! active) and `d tau / d dtheta` (back-EMF and friction, see [`super::servo`]).
//!
//! # Digital control (zero-order hold at rate f)
//!
//! The command of sample k is computed at `t_k = k / f`, from the reference at
//! `t_k` and the state of the first evaluation with `t` in `[t_k, t_{k+1})`, and held
//! until `t_{k+1}`; the drive itself (back-EMF, limits) stays continuous. The
//! held commands of the last [`HOLD_SLOTS`] samples are cached (interior
//! mutability), so the integrator's repeated and rejected stage evaluations
//! within a sample see one command. The Jacobian is that of a *fixed* command:
//! only the drive's rate dependence remains.
//!
//! Limitation: the integrator does not stop at the sampling instants, so the state
//! used for sample k is that of the first evaluation after `t_k` (possibly a trial
//! stage of a step that is later rejected), and steps that straddle `t_k` see a
//! discontinuous right-hand side. Set the solver's `max_step` to the sample period
//! `1 / f` (see [`JointController::sample_period`]) so that every step spans at most
//! one switch; the held command is then taken at most one step after `t_k`.

use std::sync::{Arc, Mutex};

use num_dual::Dual64;

use super::driver::Controller;
use super::laws::{GainChoice, Law, LawKind};
use super::servo::{Actuator, ActuatorState, Servo};
use super::ControlError;
use crate::model::arm::ArmModel;
use crate::model::dynamics::{Dynamics, Workspace};
use crate::model::mass_bias::Terms;
use crate::model::Kernel;
use crate::trajectory::{Reference, ReferenceSource};

/// Number of held commands remembered by the zero-order hold.
pub const HOLD_SLOTS: usize = 16;

struct Scratch {
    /// The rigid model's workspace for the laws that use its terms, with its compiled
    /// kernel (made on the first command; the generic code serves where it cannot be made).
    rigid: Option<Workspace>,
    dual: Terms<Dual64>,
    held: [(i64, [f64; 2]); HOLD_SLOTS],
    next: usize,
}

/// Joint controller: law + actuator + reference (+ zero-order hold).
pub struct JointController<R: ReferenceSource> {
    law: Law,
    actuator: Actuator,
    servos: [Option<Servo>; 2],
    reference: R,
    rigid: Dynamics,
    period: Option<f64>,
    scratch: Mutex<Scratch>,
}

impl<R: ReferenceSource> JointController<R> {
    /// A continuous controller for `model` (its parameters give the rigid control model
    /// and the motors; gains are designed at `model.initial_joints`).
    pub fn new(
        model: &ArmModel,
        kind: LawKind,
        gains: GainChoice,
        actuator: Actuator,
        reference: R,
    ) -> Result<Self, ControlError> {
        let joints = model.initial_joints;
        let rigid =
            crate::model::rigid::rigid_dynamics_of_links(&model.params, joints, model.spec.links)?;
        let servos = match actuator {
            Actuator::Ideal => [None, None],
            Actuator::Servo => [
                Some(Servo::from_motor(&model.params.motor1)),
                Some(Servo::from_motor(&model.params.motor2)),
            ],
        };
        let law = Law::resolve(kind, gains, &rigid, joints, servos, model.dof())?;
        Ok(Self {
            law,
            actuator,
            servos,
            reference,
            rigid,
            period: None,
            scratch: Mutex::new(Scratch {
                rigid: None,
                dual: Terms::new(2),
                held: [(i64::MIN, [0.0; 2]); HOLD_SLOTS],
                next: 0,
            }),
        })
    }

    /// The same controller made digital: zero-order hold at `rate_hz` (Hz, finite, > 0).
    pub fn with_sample_rate(mut self, rate_hz: f64) -> Result<Self, ControlError> {
        if !(rate_hz.is_finite() && rate_hz > 0.0) {
            return Err(ControlError::setting(
                "control.sample_rate",
                rate_hz,
                "must be finite and > 0 (Hz)",
            ));
        }
        self.period = Some(1.0 / rate_hz);
        Ok(self)
    }

    /// The law with its resolved gains (and design, if designed).
    pub fn law(&self) -> &Law {
        &self.law
    }

    /// The actuator kind.
    pub fn actuator(&self) -> Actuator {
        self.actuator
    }

    /// The servo drives (`None` for the ideal actuator).
    pub fn servos(&self) -> [Option<Servo>; 2] {
        self.servos
    }

    /// The reference.
    pub fn reference(&self) -> &R {
        &self.reference
    }

    /// Sample period `1 / rate` (s) of the zero-order hold; `None` when continuous.
    /// Use it as the solver's `max_step`.
    pub fn sample_period(&self) -> Option<f64> {
        self.period
    }

    /// Drive outputs of both joints at (t, q, qdot): command, voltage, current,
    /// motor and joint torque, saturation.
    pub fn actuator_state(&self, t: f64, q: &[f64], qd: &[f64]) -> [ActuatorState; 2] {
        if q.len() < 2 || qd.len() < 2 {
            return [ActuatorState::ideal(f64::NAN); 2];
        }
        let u = self.command(&mut self.lock(), t, q, qd);
        [0, 1].map(|i| match self.servos[i] {
            Some(s) => ActuatorState::from_servo(u[i], &s.drive(u[i], qd[i])),
            None => ActuatorState::ideal(u[i]),
        })
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Scratch> {
        self.scratch.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// The continuous command at (t, q, qdot). A law that uses the rigid model takes its
    /// terms from the model's compiled kernel (the generic code's bits, unit test below).
    fn continuous(&self, s: &mut Scratch, t: f64, q: &[f64], qd: &[f64]) -> [f64; 2] {
        let r = self.reference.reference(t);
        let (q2, qd2) = ([q[0], q[1]], [qd[0], qd[1]]);
        let uses_model = self.law.uses_model();
        let ws = s.rigid.get_or_insert_with(|| {
            let mut ws = self.rigid.workspace();
            if uses_model {
                if let Ok(k) = Kernel::new(&self.rigid) {
                    // The kernel was traced from this very model.
                    let _ = self.rigid.attach_kernel(&mut ws, Arc::new(k));
                }
            }
            ws
        });
        if uses_model {
            self.rigid.terms_into(&q2, &qd2, ws);
        }
        let u = self
            .law
            .command_from_terms(&self.servos, &r, &q2, &qd2, &ws.terms);
        let f = self.law.elastic_feedback(q, qd);
        [u[0] + f[0], u[1] + f[1]]
    }

    /// The command in force at t: continuous, or held from the last sampling instant.
    fn command(&self, s: &mut Scratch, t: f64, q: &[f64], qd: &[f64]) -> [f64; 2] {
        let Some(period) = self.period else {
            return self.continuous(s, t, q, qd);
        };
        let kf = (t / period + 1e-9).floor();
        if !(kf.is_finite() && kf.abs() < 1e15) {
            return self.continuous(s, t, q, qd);
        }
        let k = kf as i64;
        if let Some((_, u)) = s.held.iter().find(|(j, _)| *j == k) {
            return *u;
        }
        let u = self.continuous(s, k as f64 * period, q, qd);
        let slot = s.next;
        s.held[slot] = (k, u);
        s.next = (slot + 1) % HOLD_SLOTS;
        u
    }
}

impl<R: ReferenceSource> Controller for JointController<R> {
    fn reset(&self) {
        let mut s = self.lock();
        s.held = [(i64::MIN, [0.0; 2]); HOLD_SLOTS];
        s.next = 0;
    }

    fn torques(&self, t: f64, q: &[f64], qd: &[f64]) -> [f64; 2] {
        if q.len() < 2 || qd.len() < 2 {
            return [f64::NAN; 2];
        }
        let u = self.command(&mut self.lock(), t, q, qd);
        [0, 1].map(|i| match self.servos[i] {
            Some(s) => s.drive(u[i], qd[i]).joint_torque,
            None => u[i],
        })
    }

    fn torque_jacobian(&self, t: f64, q: &[f64], qd: &[f64], out: &mut [Vec<f64>; 2]) -> bool {
        let n = q.len();
        if n < 2 || qd.len() != n {
            return false;
        }
        for row in out.iter_mut() {
            row.clear();
            row.resize(2 * n, 0.0);
        }
        let s = &mut *self.lock();
        let u = self.command(s, t, q, qd);
        // drive partials: d tau / d u and d tau / d dtheta per joint
        let mut dtau_du = [1.0; 2];
        for i in 0..2 {
            if let Some(sv) = self.servos[i] {
                let o = sv.drive(u[i], qd[i]);
                dtau_du[i] = o.dtau_dv;
                out[i][n + i] += o.dtau_drate;
            }
        }
        if self.period.is_some() {
            return true; // held command: only the drive depends on the state
        }
        let r = self.reference.reference(t);
        for dir in 0..4 {
            let seed = |k: usize| if k == dir { 1.0 } else { 0.0 };
            let qq = [0, 1].map(|i| Dual64::new(q[i], seed(i)));
            let qqd = [0, 1].map(|i| Dual64::new(qd[i], seed(2 + i)));
            let ud = self
                .law
                .command(&self.rigid, &self.servos, &r, &qq, &qqd, &mut s.dual);
            let col = if dir < 2 { dir } else { n + dir - 2 };
            for i in 0..2 {
                out[i][col] += dtau_du[i] * ud[i].eps;
            }
        }
        self.law.elastic_jacobian(n, dtau_du, out);
        true
    }

    fn name(&self) -> &str {
        self.law.kind.name()
    }

    fn reference_at(&self, t: f64) -> Option<Reference> {
        Some(self.reference.reference(t))
    }

    fn drives(&self, t: f64, q: &[f64], qd: &[f64]) -> Option<[ActuatorState; 2]> {
        Some(self.actuator_state(t, q, qd))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::spec::{ModelKind, ModelSpec};
    use crate::params::presets;
    use crate::trajectory::{Move, Profile};

    #[test]
    fn the_compiled_rigid_terms_give_the_generic_laws_bits() {
        let p = presets::thesis();
        for links in [2, 1] {
            let spec = ModelSpec::new(ModelKind::Tftfel).with_links(links);
            let model = ArmModel::new(&p, &spec, [0.26, 0.26]).unwrap();
            let ramp = Move::new([0.26; 2], [0.8; 2], 1.0, Profile::Ramp).unwrap();
            let kinds = [
                LawKind::IjcGravity,
                LawKind::Nonlinear,
                LawKind::ComputedTorque,
            ];
            for kind in kinds {
                for actuator in [Actuator::Servo, Actuator::Ideal] {
                    let c = JointController::new(
                        &model,
                        kind.clone(),
                        GainChoice::Pole(60.0),
                        actuator,
                        ramp,
                    )
                    .unwrap();
                    let mut generic = Terms::new(2);
                    for k in 0..12 {
                        let x = k as f64;
                        let t = 0.1 * x;
                        let q: Vec<f64> = (0..model.dof())
                            .map(|i| 0.3 + 0.7 * (x + i as f64).sin())
                            .collect();
                        let qd: Vec<f64> = (0..model.dof())
                            .map(|i| 2.0 * (1.3 * x - i as f64).cos())
                            .collect();
                        let compiled = c.continuous(&mut c.lock(), t, &q, &qd);
                        let u = c.law.command(
                            &c.rigid,
                            &c.servos,
                            &c.reference.reference(t),
                            &[q[0], q[1]],
                            &[qd[0], qd[1]],
                            &mut generic,
                        );
                        let f = c.law.elastic_feedback(&q, &qd);
                        let want = [u[0] + f[0], u[1] + f[1]];
                        assert_eq!(
                            compiled.map(f64::to_bits),
                            want.map(f64::to_bits),
                            "{kind:?} {actuator:?} {links} links at {t} s"
                        );
                    }
                    let s = c.lock();
                    let ws = s.rigid.as_ref().expect("the rigid workspace");
                    assert!(ws.is_compiled(), "{kind:?}: the rigid model's kernel");
                }
            }
        }
    }
}
