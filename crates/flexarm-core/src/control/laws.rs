//! The joint control laws (`docs/control.md`; thesis chapter 3 and figure 27).
//!
//! With `e = theta_ref - theta`, `ed = dtheta_ref - dtheta` per joint, the IJC part
//! `u_pd,i = Kp_i e_i + Kv_i ed_i` ([`super::ijc`]), and the rigid (RR) model's mass
//! matrix `M_rr`, Coriolis and centripetal torques `c_rr(theta, dtheta)` and gravity
//! torques `g_rr(theta)`, all at the *measured* joint state:
//!
//! | law | command u_i |
//! |---|---|
//! | `ijc` | `u_pd,i` |
//! | `ijc-gravity` | `u_pd,i + D_i(g_rr,i)` |
//! | `nonlinear` (fig. 27) | `u_pd,i + D_i(c_rr,i + g_rr,i)` |
//! | `computed-torque` | `T_i(tau)`, `tau = M_rr (theta''_ref + Kv ed + Kp e) + c_rr + g_rr` |
//! | `ffc` (Book) | `u_pd,i - sum_j K_ij x_j`, `x = [q_elastic, qdot_elastic]` |
//!
//! # Torque feedforward with the servo
//!
//! Unsaturated, the servo makes `tau = a v - c dtheta` (`a = N Kt / R`,
//! `c = N^2 (Kt Kb / R + b)`, [`super::servo`]). The IJC design counts the drive
//! damping `c` as part of the closed loop, so a torque `d` that the joint loop is to
//! cancel as a disturbance is added as `D(d) = d / a = R d / (N Kt)`: then
//! `tau = a u_pd - c dtheta + d`, the design loop plus exactly `d`. Computed torque
//! instead prescribes the whole joint torque, so it inverts the drive completely,
//! back-EMF and friction included:
//! `T(tau) = (tau + c dtheta) / a = R tau / (N Kt) + N (Kb + R b / Kt) dtheta`.
//! For the ideal actuator `D(d) = d` and `T(tau) = tau`.
//!
//! Computed-torque gains are accelerations: from a pole P, `Kp = P^2` (1/s^2) and
//! `Kv = 2 P` (1/s), so that the rigid error dynamics `e'' + Kv e' + Kp e = 0` have a
//! double pole at -P.

use super::ijc::{design_ijc, IjcDesign, IjcGains};
use super::servo::Servo;
use super::ControlError;
use crate::model::dynamics::Dynamics;
use crate::model::mass_bias::Terms;
use crate::model::scalar::Real;
use crate::trajectory::Reference;

/// Names of every law (`open-loop` and `none` are [`super::OpenLoop`], [`super::Passive`],
/// `prescribed` is [`super::Prescribed`]).
pub const LAW_NAMES: &[&str] = &[
    "ijc",
    "ijc-gravity",
    "nonlinear",
    "computed-torque",
    "ffc",
    "open-loop",
    "none",
    "prescribed",
];

/// Which law, before its gains are resolved.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum LawKind {
    /// Individual joint control.
    Ijc,
    /// IJC plus rigid gravity feedforward.
    IjcGravity,
    /// IJC plus rigid Coriolis, centripetal and gravity cancellation (thesis fig. 27).
    Nonlinear,
    /// Rigid-model inverse dynamics on the reference plus PD.
    ComputedTorque,
    /// IJC plus feedback of the elastic coordinates and rates. `gains[i]` is row i of
    /// the 2 x 2(n-2) matrix K: the first n-2 entries multiply q[2..n], the rest qdot[2..n]
    /// (units: command per m, rad, m/s or rad/s).
    Ffc {
        /// The rows of K.
        gains: [Vec<f64>; 2],
    },
}

impl LawKind {
    /// Names of the closed-loop laws (no `FromStr`: `ffc` carries its gains).
    pub const NAMES: &'static [&'static str] =
        &["ijc", "ijc-gravity", "nonlinear", "computed-torque", "ffc"];

    /// The law's name.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Ijc => "ijc",
            Self::IjcGravity => "ijc-gravity",
            Self::Nonlinear => "nonlinear",
            Self::ComputedTorque => "computed-torque",
            Self::Ffc { .. } => "ffc",
        }
    }
}

/// Where the PD gains come from.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum GainChoice {
    /// A double closed-loop pole at -P (rad/s), designed per [`super::ijc`]
    /// (IJC-based laws) or `Kp = P^2`, `Kv = 2 P` (computed torque).
    Pole(f64),
    /// Given gains (units of the law and actuator, see [`IjcGains`]; for computed torque
    /// accelerations: 1/s^2 and 1/s).
    Given(IjcGains),
}

impl GainChoice {
    /// Names of the choices, as `control.gains` spells them (no `FromStr`: each carries
    /// its pole or gains).
    pub const NAMES: &'static [&'static str] = &["pole", "given"];

    /// The choice's name.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Pole(_) => Self::NAMES[0],
            Self::Given(_) => Self::NAMES[1],
        }
    }
}

/// A law with its gains resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct Law {
    /// Which law.
    pub kind: LawKind,
    /// PD gains (for computed torque in acceleration units).
    pub gains: IjcGains,
    /// The pole-placement design, when the gains were designed.
    pub design: Option<IjcDesign>,
}

impl Law {
    /// Resolves `choice` for `kind` on the rigid model `rigid` at `joints` (rad) with
    /// drives `servos`; `dof` is the plant's number of coordinates (for `ffc`).
    pub fn resolve(
        kind: LawKind,
        choice: GainChoice,
        rigid: &Dynamics,
        joints: [f64; 2],
        servos: [Option<Servo>; 2],
        dof: usize,
    ) -> Result<Self, ControlError> {
        if let LawKind::Ffc { gains } = &kind {
            let want = 2 * dof.saturating_sub(2);
            for row in gains {
                if row.len() != want {
                    return Err(ControlError::setting(
                        "control.ffc_gains",
                        format!("a row of {} entries", row.len()),
                        &format!("each row needs 2(n-2) = {want} entries for this model"),
                    ));
                }
                if let Some(g) = row.iter().find(|g| !g.is_finite()) {
                    return Err(ControlError::setting(
                        "control.ffc_gains",
                        g,
                        "must be finite",
                    ));
                }
            }
        }
        let (gains, design) = match (choice, &kind) {
            (GainChoice::Given(g), _) => {
                g.validate()?;
                (g, None)
            }
            (GainChoice::Pole(p), LawKind::ComputedTorque) => {
                if !(p.is_finite() && p > 0.0) {
                    return Err(ControlError::setting(
                        "control.pole",
                        p,
                        "must be finite and > 0 (rad/s)",
                    ));
                }
                let g = IjcGains {
                    kp: [p * p; 2],
                    kv: [2.0 * p; 2],
                };
                (g, None)
            }
            (GainChoice::Pole(p), _) => {
                let d = design_ijc(rigid, joints, servos, p)?;
                (d.gains, Some(d))
            }
        };
        Ok(Self {
            kind,
            gains,
            design,
        })
    }

    /// Whether the law uses the rigid model's terms.
    pub(crate) fn uses_model(&self) -> bool {
        !matches!(self.kind, LawKind::Ijc | LawKind::Ffc { .. })
    }

    /// The joint-state part of the command (everything but the `ffc` elastic feedback),
    /// for any scalar (dual numbers give its exact derivative), with the rigid model's
    /// terms at (q, qdot) from the generic code.
    pub(crate) fn command<S: Real>(
        &self,
        rigid: &Dynamics,
        servos: &[Option<Servo>; 2],
        reference: &Reference,
        q: &[S; 2],
        qd: &[S; 2],
        terms: &mut Terms<S>,
    ) -> [S; 2] {
        if self.uses_model() {
            rigid.terms(q, qd, terms);
        }
        self.command_from_terms(servos, reference, q, qd, terms)
    }

    /// [`command`](Self::command) with the rigid model's terms at (q, qdot) given (read only
    /// by the laws that [use the model](Self::uses_model)).
    pub(crate) fn command_from_terms<S: Real>(
        &self,
        servos: &[Option<Servo>; 2],
        reference: &Reference,
        q: &[S; 2],
        qd: &[S; 2],
        terms: &Terms<S>,
    ) -> [S; 2] {
        let (th_r, dth_r, acc_r) = (&reference.angle, &reference.rate, &reference.acceleration);
        let e = [0, 1].map(|i| S::from(th_r[i]) - q[i]);
        let ed = [0, 1].map(|i| S::from(dth_r[i]) - qd[i]);
        let pd = [0, 1].map(|i| self.gains.apply(i, e[i], ed[i]));
        if !self.uses_model() {
            return pd;
        }
        let disturbance = |d: S, i: usize| match servos[i] {
            Some(s) => d * S::from(1.0 / s.torque_per_volt()),
            None => d,
        };
        match self.kind {
            LawKind::IjcGravity => [0, 1].map(|i| pd[i] + disturbance(terms.gravity[i], i)),
            LawKind::Nonlinear => {
                [0, 1].map(|i| pd[i] + disturbance(terms.coriolis[i] + terms.gravity[i], i))
            }
            _ => {
                // computed torque: pd holds Kp e + Kv ed as an acceleration
                let v = [0, 1].map(|i| S::from(acc_r[i]) + pd[i]);
                [0, 1].map(|i| {
                    let m = &terms.mass;
                    let tau =
                        m[(i, 0)] * v[0] + m[(i, 1)] * v[1] + terms.coriolis[i] + terms.gravity[i];
                    match servos[i] {
                        Some(s) => s.voltage_for(tau, qd[i]),
                        None => tau,
                    }
                })
            }
        }
    }

    /// The `ffc` elastic feedback `-K x`, x = [q[2..n], qdot[2..n]] (zero for other laws).
    pub(crate) fn elastic_feedback(&self, q: &[f64], qd: &[f64]) -> [f64; 2] {
        let LawKind::Ffc { gains } = &self.kind else {
            return [0.0; 2];
        };
        let ne = q.len().saturating_sub(2);
        let x = q.iter().skip(2).chain(qd.iter().skip(2).take(ne));
        let mut u = [0.0; 2];
        for i in 0..2 {
            u[i] = -gains[i]
                .iter()
                .zip(x.clone())
                .map(|(k, v)| k * v)
                .sum::<f64>();
        }
        u
    }

    /// Adds `d(-K x)/d[q, qdot]` times `scale[i]` into row i of `out` (2n columns).
    pub(crate) fn elastic_jacobian(&self, n: usize, scale: [f64; 2], out: &mut [Vec<f64>; 2]) {
        let LawKind::Ffc { gains } = &self.kind else {
            return;
        };
        let ne = n.saturating_sub(2);
        for i in 0..2 {
            for (j, k) in gains[i].iter().enumerate() {
                let col = if j < ne { 2 + j } else { n + 2 + (j - ne) };
                if let Some(c) = out[i].get_mut(col) {
                    *c -= k * scale[i];
                }
            }
        }
    }
}
