//! Command-line options that select and build a model (until scenario files land).

use clap::Args;
use flexarm_core::model::arm::ArmModel;
use flexarm_core::model::spec::{ModelKind, ModelSpec};
use flexarm_core::modes::ModeFamily;
use flexarm_core::params::presets;

use crate::error::CliError;

/// Which arm and which model.
#[derive(Args, Debug, Clone)]
pub struct ModelArgs {
    /// Parameter preset: thesis (shortened link 1, chapter 5) or thesis-original.
    #[arg(long, default_value = "thesis")]
    pub preset: String,
    /// Model: rr, tt, ttel, ttfel, tftfel.
    #[arg(long, default_value = "tftfel")]
    pub model: String,
    /// Assumed modes per bending field (1 to 6).
    #[arg(long, default_value_t = 1)]
    pub bending_modes: usize,
    /// Assumed modes per torsion field (1 to 6).
    #[arg(long, default_value_t = 1)]
    pub torsion_modes: usize,
    /// Mode-shape family: clamped-free or clamped-loaded.
    #[arg(long, default_value = "clamped-loaded")]
    pub family: String,
    /// Payload mass (kg); default: the preset's.
    #[arg(long, allow_negative_numbers = true)]
    pub payload_mass: Option<f64>,
    /// Put the payload CG at the end-effector origin (no eccentricity).
    #[arg(long)]
    pub centred: bool,
    /// Structural damping ratio of the elastic coordinates (dimensionless).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub damping_ratio: f64,
    /// Initial joint angles theta1, theta2 (degrees).
    #[arg(long, num_args = 2, allow_negative_numbers = true, default_values_t = [15.0, 15.0], value_names = ["THETA1_DEG", "THETA2_DEG"])]
    pub joints_deg: Vec<f64>,
}

/// Parses a mode-family name.
pub fn parse_family(s: &str) -> Result<ModeFamily, CliError> {
    match s {
        "clamped-free" => Ok(ModeFamily::ClampedFree),
        "clamped-loaded" => Ok(ModeFamily::ClampedLoaded),
        other => Err(CliError::input(format!(
            "--family = {other}: allowed are clamped-free, clamped-loaded"
        ))),
    }
}

impl ModelArgs {
    /// Builds the model these options describe.
    pub fn build(&self) -> Result<ArmModel, CliError> {
        let mut params = presets::by_name(&self.preset).ok_or_else(|| {
            CliError::input(format!(
                "--preset = {}: allowed are {}",
                self.preset,
                presets::NAMES.join(", ")
            ))
        })?;
        if let Some(m) = self.payload_mass {
            if !(m.is_finite() && m >= 0.0) {
                return Err(CliError::input(format!(
                    "--payload-mass = {m}: must be >= 0 (kg)"
                )));
            }
            params.payload = params.payload.with_mass(m);
        }
        for (flag, n) in [
            ("--bending-modes", self.bending_modes),
            ("--torsion-modes", self.torsion_modes),
        ] {
            if !(1..=flexarm_core::model::spec::MAX_MODES).contains(&n) {
                return Err(CliError::input(format!(
                    "{flag} = {n}: must be an integer from 1 to {}",
                    flexarm_core::model::spec::MAX_MODES
                )));
            }
        }
        if !(self.damping_ratio.is_finite() && self.damping_ratio >= 0.0) {
            return Err(CliError::input(format!(
                "--damping-ratio = {}: must be a finite number >= 0 (dimensionless)",
                self.damping_ratio
            )));
        }
        if self.joints_deg.len() != 2 || self.joints_deg.iter().any(|a| !a.is_finite()) {
            return Err(CliError::input(format!(
                "--joints-deg = {:?}: must be two finite angles (deg)",
                self.joints_deg
            )));
        }
        if self.centred {
            params.payload = params.payload.centred();
        }
        let kind: ModelKind =
            self.model
                .parse()
                .map_err(|e: flexarm_core::model::spec::UnknownModel| {
                    CliError::input(format!("--model: {e}"))
                })?;
        let spec = ModelSpec {
            kind,
            bending_modes: self.bending_modes,
            torsion_modes: self.torsion_modes,
            mode_family: parse_family(&self.family)?,
            damping_ratio: self.damping_ratio,
        };
        let joints = [
            self.joints_deg[0].to_radians(),
            self.joints_deg[1].to_radians(),
        ];
        ArmModel::new(&params, &spec, joints).map_err(|e| CliError::input(e.to_string()))
    }
}
