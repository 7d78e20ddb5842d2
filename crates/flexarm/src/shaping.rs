//! `trajectory.shaper`: the input shaper of a scenario, designed for given modes or for
//! the lowest lightly damped closed-loop modes of flexarm's own linear model at the goal.

use flexarm_core::linear::{self, ControllerFactory};
use flexarm_core::model::arm::ArmModel;
use flexarm_core::trajectory::shaper::{ImpulseSequence, ModeSpec, ShaperKind};
use serde::Serialize;

use crate::error::CliError;
use crate::scenario::TrajectorySection;

/// Damping ratio below which a closed-loop mode counts as lightly damped.
pub const LIGHT_DAMPING: f64 = 0.3;

/// One mode a shaper was designed for.
#[derive(Serialize, Clone, Debug, PartialEq)]
pub struct ShapedMode {
    /// Natural frequency (Hz).
    pub frequency_hz: f64,
    /// Damping ratio.
    pub damping_ratio: f64,
}

/// The shaper as `summary.json` reports it.
#[derive(Serialize, Clone, Debug, PartialEq)]
pub struct ShaperReport {
    /// zv, zvd, zvdd or ei.
    pub kind: String,
    /// Impulse amplitudes (sum 1).
    pub amplitudes: Vec<f64>,
    /// Impulse times (s).
    pub times_s: Vec<f64>,
    /// The modes it cancels.
    pub modes: Vec<ShapedMode>,
    /// `linear-model` (closed loop at the goal) or `given` (trajectory.shaper_frequency_hz).
    pub source: String,
    /// How much longer the move lasts (s).
    pub added_duration_s: f64,
    /// EI's tolerable vibration, for ei.
    pub vibration: Option<f64>,
}

fn bad(label: &str, key: &str, value: impl std::fmt::Display, allowed: &str) -> CliError {
    CliError::input(format!("{label}: {key} = {value}: {allowed}"))
}

/// The scenario's shaper, or None for `trajectory.shaper = "none"`. `make` builds the
/// scenario's controller holding given reference angles (for the linear model).
pub fn design(
    tr: &TrajectorySection,
    model: &ArmModel,
    make: &ControllerFactory,
    label: &str,
) -> Result<Option<(ImpulseSequence, ShaperReport)>, CliError> {
    let kind: ShaperKind = tr.shaper.parse().map_err(|_| {
        bad(
            label,
            "trajectory.shaper",
            format!("\"{}\"", tr.shaper),
            &format!("allowed are {}", ShaperKind::NAMES.join(", ")),
        )
    })?;
    if !(1..=6).contains(&tr.shaper_modes) {
        return Err(bad(
            label,
            "trajectory.shaper_modes",
            tr.shaper_modes,
            "must be an integer from 1 to 6",
        ));
    }
    let f = tr.shaper_frequency_hz;
    if !(f.is_finite() && f >= 0.0) {
        return Err(bad(
            label,
            "trajectory.shaper_frequency_hz",
            f,
            "must be > 0 (Hz), or 0 to take the modes from the linear model",
        ));
    }
    let z = tr.shaper_damping;
    if !(z.is_finite() && (0.0..1.0).contains(&z)) {
        return Err(bad(
            label,
            "trajectory.shaper_damping",
            z,
            "must be >= 0 and < 1 (damping ratio)",
        ));
    }
    let v = tr.shaper_vibration;
    if !(v.is_finite() && v > 0.0 && v < 1.0) {
        return Err(bad(
            label,
            "trajectory.shaper_vibration",
            v,
            "must be > 0 and < 1 (fraction of the unshaped vibration)",
        ));
    }
    if kind == ShaperKind::None {
        return Ok(None);
    }
    let (modes, source) = if f > 0.0 {
        (
            vec![ModeSpec {
                frequency_hz: f,
                damping: z,
            }],
            "given",
        )
    } else {
        let goal = tr.goal_deg.map(f64::to_radians);
        let lin = linear::closed_loop(model, goal, make).map_err(|e| {
            CliError::input(format!(
                "{label}: trajectory.shaper = \"{}\": the closed-loop linear model at the goal \
                 failed ({e}); give trajectory.shaper_frequency_hz instead",
                tr.shaper
            ))
        })?;
        let all = linear::modes(&lin);
        let light = linear::lightly_damped(&all, tr.shaper_modes as usize, LIGHT_DAMPING);
        if light.len() < tr.shaper_modes as usize {
            return Err(bad(
                label,
                "trajectory.shaper_modes",
                tr.shaper_modes,
                &format!(
                    "the closed-loop model at the goal has {} lightly damped mode(s) (damping \
                     ratio < {LIGHT_DAMPING}); ask for at most that many or give \
                     trajectory.shaper_frequency_hz",
                    light.len()
                ),
            ));
        }
        let modes = light
            .iter()
            .map(|m| ModeSpec {
                frequency_hz: m.frequency_hz,
                damping: m.damping_ratio,
            })
            .collect();
        (modes, "linear-model")
    };
    let mut seq = ImpulseSequence::identity();
    for m in &modes {
        let s = ImpulseSequence::design(kind, *m, v)
            .map_err(|e| CliError::input(format!("{label}: {e}")))?;
        seq = seq.convolve(&s);
    }
    let report = ShaperReport {
        kind: kind.name().into(),
        amplitudes: seq.amplitudes.clone(),
        times_s: seq.times.clone(),
        modes: modes
            .iter()
            .map(|m| ShapedMode {
                frequency_hz: m.frequency_hz,
                damping_ratio: m.damping,
            })
            .collect(),
        source: source.into(),
        added_duration_s: seq.duration(),
        vibration: (kind == ShaperKind::Ei).then_some(v),
    };
    Ok(Some((seq, report)))
}
