//! Command-line options of `flexarm run` that choose the controller, actuator and move.

use clap::Args;
use flexarm_core::control::{Actuator, GainChoice, IjcGains, JointController, LawKind};
use flexarm_core::model::arm::ArmModel;
use flexarm_core::sim::{Controller, OpenLoop, Passive, TorqueTable};
use flexarm_core::trajectory::{Move, Profile};

use crate::error::CliError;

/// Controller, actuator and reference move.
#[derive(Args, Debug, Clone)]
pub struct ControlArgs {
    /// Controller: none (passive), open-loop (needs --torque-table), ijc, ijc-gravity,
    /// nonlinear (thesis fig. 27), computed-torque, ffc (needs --ffc-gains).
    #[arg(long, default_value = "none")]
    pub controller: String,
    /// Actuator: servo (geared DC motor with voltage and torque limits) or ideal
    /// (the commanded joint torque is applied).
    #[arg(long, default_value = "servo")]
    pub actuator: String,
    /// Closed-loop pole P (rad/s): the gains put a double pole at -P of each rigid,
    /// decoupled joint at the initial configuration.
    #[arg(long, default_value_t = 100.0, allow_negative_numbers = true)]
    pub pole: f64,
    /// Given proportional gains of joint 1 and 2 instead of --pole (V/rad for the servo,
    /// N m/rad for the ideal actuator); needs --kv.
    #[arg(long, num_args = 2, value_names = ["KP1", "KP2"], allow_negative_numbers = true)]
    pub kp: Option<Vec<f64>>,
    /// Given rate gains of joint 1 and 2 (V s/rad or N m s/rad); needs --kp.
    #[arg(long, num_args = 2, value_names = ["KV1", "KV2"], allow_negative_numbers = true)]
    pub kv: Option<Vec<f64>>,
    /// FFC gains: 2 rows of 2(n-2) numbers, row 1 then row 2, each the elastic
    /// coordinates then their rates (command per m, rad, m/s or rad/s).
    #[arg(long, num_args = 1.., value_delimiter = ',', allow_negative_numbers = true)]
    pub ffc_gains: Option<Vec<f64>>,
    /// Reference profile: ramp (thesis, made rest-to-rest), bang-bang (thesis), quintic.
    #[arg(long, default_value = "ramp")]
    pub profile: String,
    /// Goal joint angles (deg); the move starts at the initial angles (--joints-deg).
    /// Default: hold the initial angles.
    #[arg(long, num_args = 2, value_names = ["GOAL1_DEG", "GOAL2_DEG"], allow_negative_numbers = true)]
    pub goal_deg: Option<Vec<f64>>,
    /// Duration of the move (s), > 0.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub duration: f64,
    /// Digital controller: zero-order hold at this rate (Hz); default continuous. The
    /// integrator's largest step is then limited to one sample period.
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    pub sample_rate: Option<f64>,
}

/// A controller chosen on the command line, with what the summary reports of it.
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

fn law(name: &str, ffc: Option<&Vec<f64>>, n: usize) -> Result<Option<LawKind>, CliError> {
    Ok(Some(match name {
        "ijc" => LawKind::Ijc,
        "ijc-gravity" => LawKind::IjcGravity,
        "nonlinear" => LawKind::Nonlinear,
        "computed-torque" => LawKind::ComputedTorque,
        "ffc" => {
            let g = ffc.ok_or_else(|| CliError::input("--controller = ffc: needs --ffc-gains"))?;
            let m = 2 * (n - 2);
            if g.len() != 2 * m || g.iter().any(|x| !x.is_finite()) {
                return Err(CliError::input(format!(
                    "--ffc-gains: {} values given; this model needs 2 rows of {m} finite numbers ({} in all)",
                    g.len(),
                    2 * m
                )));
            }
            LawKind::Ffc { gains: [g[..m].to_vec(), g[m..].to_vec()] }
        }
        "none" | "open-loop" => return Ok(None),
        other => {
            return Err(CliError::input(format!(
                "--controller = {other}: allowed are none, open-loop, ijc, ijc-gravity, nonlinear, computed-torque, ffc"
            )))
        }
    }))
}

impl ControlArgs {
    /// Builds the controller for `model`; `table` is the torque table, if one was given.
    pub fn build(&self, model: &ArmModel, table: Option<&TorqueTable>) -> Result<Built, CliError> {
        let kind = law(&self.controller, self.ffc_gains.as_ref(), model.dof())?;
        let Some(kind) = kind else {
            let controller: Box<dyn Controller> = match (self.controller.as_str(), table) {
                ("open-loop", Some(t)) | ("none", Some(t)) => Box::new(OpenLoop(t.clone())),
                ("open-loop", None) => {
                    return Err(CliError::input(
                        "--controller = open-loop: needs --torque-table FILE.csv",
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
            return Err(CliError::input(format!(
                "--torque-table: only for --controller open-loop (or none), not {}",
                self.controller
            )));
        }
        let actuator = match self.actuator.as_str() {
            "servo" => Actuator::Servo,
            "ideal" => Actuator::Ideal,
            other => {
                return Err(CliError::input(format!(
                    "--actuator = {other}: allowed are servo, ideal"
                )))
            }
        };
        let gains = match (&self.kp, &self.kv) {
            (Some(kp), Some(kv)) => {
                if kp.iter().chain(kv).any(|x| !x.is_finite()) {
                    return Err(CliError::input("--kp/--kv: gains must be finite numbers"));
                }
                GainChoice::Given(IjcGains {
                    kp: [kp[0], kp[1]],
                    kv: [kv[0], kv[1]],
                })
            }
            (None, None) => {
                if !(self.pole.is_finite() && self.pole > 0.0) {
                    return Err(CliError::input(format!(
                        "--pole = {}: must be > 0 (rad/s)",
                        self.pole
                    )));
                }
                GainChoice::Pole(self.pole)
            }
            _ => {
                return Err(CliError::input(
                    "--kp and --kv go together (two values each)",
                ))
            }
        };
        let profile: Profile = self
            .profile
            .parse()
            .map_err(|e| CliError::input(format!("--profile: {e}")))?;
        let start = model.initial_joints;
        let goal = match &self.goal_deg {
            Some(g) => [g[0].to_radians(), g[1].to_radians()],
            None => start,
        };
        let mv = Move::new(start, goal, self.duration, profile)
            .map_err(|e| CliError::input(format!("--duration/--goal-deg: {e}")))?;
        let mut jc = JointController::new(model, kind, gains, actuator, mv)
            .map_err(|e| CliError::input(format!("--controller = {}: {e}", self.controller)))?;
        if let Some(rate) = self.sample_rate {
            jc = jc
                .with_sample_rate(rate)
                .map_err(|e| CliError::input(format!("--sample-rate = {rate}: {e}")))?;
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
}
