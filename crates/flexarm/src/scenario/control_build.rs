//! The one builder of controllers: from a scenario's `[control]` and `[trajectory]`
//! sections to a [`Controller`], with what the summary reports of it.

use flexarm_core::control::laws::LAW_NAMES;
use flexarm_core::control::{Actuator, GainChoice, IjcGains, JointController, LawKind};
use flexarm_core::model::arm::ArmModel;
use flexarm_core::sim::{Controller, OpenLoop, Passive, TorqueTable};
use flexarm_core::trajectory::{Move, Profile};

use super::{ControlSection, TrajectorySection};
use crate::error::CliError;

/// Controller kinds accepted by `control.kind`, as messages list them.
pub fn kinds() -> String {
    LAW_NAMES.join(", ")
}

/// A controller built from a scenario, with what the summary reports of it.
pub struct Built {
    /// The controller.
    pub controller: Box<dyn Controller>,
    /// The reference move, when the controller tracks one.
    pub reference: Option<Move>,
    /// Sample period of a digital controller (s).
    pub sample_period: Option<f64>,
    /// Designed or given gains (kp, kv per joint), for the summary.
    pub gains: Option<IjcGains>,
}

fn law(c: &ControlSection, n: usize, label: &str) -> Result<Option<LawKind>, CliError> {
    Ok(Some(match c.kind.as_str() {
        "ijc" => LawKind::Ijc,
        "ijc-gravity" => LawKind::IjcGravity,
        "nonlinear" => LawKind::Nonlinear,
        "computed-torque" => LawKind::ComputedTorque,
        "ffc" => {
            let g = &c.ffc_gains;
            let m = 2 * (n - 2);
            if m == 0 || g.len() != 2 * m || g.iter().any(|x| !x.is_finite()) {
                return Err(CliError::input(format!(
                    "{label}: control.ffc_gains = {g:?}: this model needs 2 rows of {m} finite numbers ({} in all; none for rr)",
                    2 * m
                )));
            }
            let (r1, r2) = g.split_at(m);
            LawKind::Ffc {
                gains: [r1.to_vec(), r2.to_vec()],
            }
        }
        "open-loop" | "none" => return Ok(None),
        other => {
            return Err(CliError::input(format!(
                "{label}: control.kind = \"{other}\": allowed are {}",
                kinds()
            )))
        }
    }))
}

/// Builds the controller of `c` tracking the move of `tr` on `model`; `table` is the
/// torque table, if `control.torque_table` names one. Errors name `label` and the key.
pub fn build(
    c: &ControlSection,
    tr: &TrajectorySection,
    model: &ArmModel,
    table: Option<&TorqueTable>,
    label: &str,
) -> Result<Built, CliError> {
    let bad = |m: String| CliError::input(format!("{label}: {m}"));
    let Some(kind) = law(c, model.dof(), label)? else {
        let controller: Box<dyn Controller> = match (c.kind.as_str(), table) {
            (_, Some(t)) => Box::new(OpenLoop(t.clone())),
            ("open-loop", None) => {
                return Err(bad(
                    "control.kind = \"open-loop\": needs control.torque_table = \"FILE.csv\""
                        .into(),
                ))
            }
            _ => Box::new(Passive),
        };
        return Ok(Built {
            controller,
            reference: None,
            sample_period: None,
            gains: None,
        });
    };
    if table.is_some() {
        return Err(bad(format!(
            "control.torque_table: only for control.kind = \"open-loop\" or \"none\", not \"{}\"",
            c.kind
        )));
    }
    let actuator: Actuator = c.actuator.parse().map_err(|_| {
        bad(format!(
            "control.actuator = \"{}\": allowed are {}",
            c.actuator,
            Actuator::NAMES.join(", ")
        ))
    })?;
    let gains = match c.gains.as_str() {
        "given" => {
            if c.kp.iter().chain(&c.kv).any(|x| !x.is_finite()) {
                return Err(bad(format!(
                    "control.kp = {:?}, control.kv = {:?}: gains must be finite numbers",
                    c.kp, c.kv
                )));
            }
            GainChoice::Given(IjcGains { kp: c.kp, kv: c.kv })
        }
        "pole" => {
            if !(c.pole.is_finite() && c.pole > 0.0) {
                return Err(bad(format!(
                    "control.pole = {}: must be finite and > 0 (rad/s)",
                    c.pole
                )));
            }
            GainChoice::Pole(c.pole)
        }
        other => {
            return Err(bad(format!(
                "control.gains = \"{other}\": allowed are {}",
                GainChoice::NAMES.join(", ")
            )))
        }
    };
    let profile: Profile = tr.profile.parse().map_err(|_| {
        bad(format!(
            "trajectory.profile = \"{}\": allowed are {}",
            tr.profile,
            Profile::NAMES.join(", ")
        ))
    })?;
    let rad = |a: [f64; 2]| a.map(f64::to_radians);
    let mv = Move::new(rad(tr.start_deg), rad(tr.goal_deg), tr.duration, profile)
        .map_err(|e| bad(e.to_string()))?;
    let mut jc = JointController::new(model, kind, gains, actuator, mv)
        .map_err(|e| bad(format!("control.kind = \"{}\": {e}", c.kind)))?;
    if c.sample_rate != 0.0 {
        let rate = c.sample_rate;
        if !(rate.is_finite() && rate > 0.0) {
            return Err(bad(format!(
                "control.sample_rate = {rate}: must be finite and >= 0 (Hz; 0 = continuous)"
            )));
        }
        jc = jc
            .with_sample_rate(rate)
            .map_err(|e| bad(format!("control.sample_rate = {rate}: {e}")))?;
    }
    let sample_period = jc.sample_period();
    let gains = Some(jc.law().gains);
    Ok(Built {
        controller: Box::new(jc),
        reference: Some(mv),
        sample_period,
        gains,
    })
}
