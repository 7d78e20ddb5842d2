//! Command-line options of `flexarm run`: integration, initial state, torques and output.

use std::path::PathBuf;

use clap::Args;
use flexarm_core::integrate::{SolverOptions, MIN_RTOL};
use flexarm_core::sim::{InitialFlex, MethodChoice, SimOptions};

use crate::error::CliError;

/// Largest number of output samples a run may request (memory guard).
pub const MAX_SAMPLES: f64 = 1e7;

/// How a run is integrated, where it starts, what drives it and where it is written.
#[derive(Args, Debug, Clone)]
pub struct SimArgs {
    /// Integration method: auto, bdf, esdirk34, trbdf2, rk (auto picks rk or esdirk34 from
    /// the stiffness).
    #[arg(long, default_value = "auto")]
    pub method: String,
    /// Relative tolerance (dimensionless), 1e-13 <= rtol < 1.
    #[arg(long, default_value_t = 1e-6, allow_negative_numbers = true)]
    pub rtol: f64,
    /// Absolute tolerance (units of the state: rad, m, rad/s, m/s), > 0.
    #[arg(long, default_value_t = 1e-8, allow_negative_numbers = true)]
    pub atol: f64,
    /// Largest step size (s); default: unlimited.
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub max_step: Option<f64>,
    /// Most accepted steps before the run is stopped as failed.
    #[arg(long, default_value_t = 100_000)]
    pub max_steps: usize,
    /// End time (s), > 0.
    #[arg(long, default_value_t = 2.0, allow_negative_numbers = true)]
    pub end_time: f64,
    /// Output sample interval (s), > 0 and <= end time.
    #[arg(long, default_value_t = 0.002, allow_negative_numbers = true)]
    pub output_dt: f64,
    /// Initial elastic state: static (equilibrium under gravity, joints held) or undeformed.
    /// The arm is released at rest.
    #[arg(long, default_value = "static")]
    pub initial: String,
    /// Open-loop joint torques from a CSV file `t,tau1,tau2` (s, N m, N m), linear between
    /// rows and zero outside them; default: no torques (passive).
    #[arg(long, value_name = "FILE.csv")]
    pub torque_table: Option<PathBuf>,
    /// Output folder (replaced when the run is written); default: flexarm-out/run.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print nothing but errors.
    #[arg(long)]
    pub quiet: bool,
}

impl SimArgs {
    /// Parses `--method`.
    pub fn method(&self) -> Result<MethodChoice, CliError> {
        self.method.parse().map_err(|_: String| {
            CliError::input(format!(
                "--method = {}: allowed are auto, bdf, esdirk34, trbdf2, rk",
                self.method
            ))
        })
    }

    /// Parses `--initial`.
    pub fn initial_flex(&self) -> Result<InitialFlex, CliError> {
        match self.initial.as_str() {
            "static" => Ok(InitialFlex::Static),
            "undeformed" => Ok(InitialFlex::Undeformed),
            other => Err(CliError::input(format!(
                "--initial = {other}: allowed are static, undeformed"
            ))),
        }
    }

    /// Checks and assembles the simulation options; errors name the flag.
    pub fn sim_options(&self) -> Result<SimOptions, CliError> {
        let method = self.method()?;
        let (t, dt) = (self.end_time, self.output_dt);
        if !(t.is_finite() && t > 0.0) {
            return Err(CliError::input(format!(
                "--end-time = {t}: must be > 0 (s)"
            )));
        }
        if !(dt.is_finite() && dt > 0.0 && dt <= t) {
            return Err(CliError::input(format!(
                "--output-dt = {dt}: must be > 0 and <= --end-time ({t} s)"
            )));
        }
        if t / dt > MAX_SAMPLES {
            return Err(CliError::input(format!(
                "--output-dt = {dt}: gives {:.3e} samples over --end-time {t} s; at most {MAX_SAMPLES:e} are allowed",
                t / dt
            )));
        }
        if !(self.rtol.is_finite() && (MIN_RTOL..1.0).contains(&self.rtol)) {
            return Err(CliError::input(format!(
                "--rtol = {}: must be >= {MIN_RTOL:e} and < 1 (dimensionless)",
                self.rtol
            )));
        }
        if !(self.atol.is_finite() && self.atol > 0.0) {
            return Err(CliError::input(format!(
                "--atol = {}: must be finite and > 0 (state units)",
                self.atol
            )));
        }
        if let Some(h) = self.max_step {
            if !(h.is_finite() && h > 0.0) {
                return Err(CliError::input(format!(
                    "--max-step = {h}: must be finite and > 0 (s)"
                )));
            }
        }
        if self.max_steps == 0 {
            return Err(CliError::input("--max-steps = 0: must be >= 1"));
        }
        let solver = SolverOptions {
            rtol: self.rtol,
            atol: self.atol,
            max_step: self.max_step,
            max_steps: self.max_steps,
            ..SolverOptions::default()
        };
        let opts = SimOptions {
            end_time: t,
            output_dt: dt,
            method,
            solver,
        };
        // Backstops: the core's own checks (should never fire after the ones above).
        opts.validate()
            .map_err(|e| CliError::input(format!("simulation options: {e}")))?;
        opts.solver
            .validate()
            .map_err(|e| CliError::input(format!("solver options: {e}")))?;
        Ok(opts)
    }
}
