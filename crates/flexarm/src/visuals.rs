//! The animation and the viewer of a run folder (`outputs.animation`, `outputs.viewer`).

use std::path::Path;

use flexarm_core::model::ArmModel;
use flexarm_core::sim::SimResult;

use crate::animation::{run_label, run_scene, write_animation, ANIMATION};
use crate::error::CliError;
use crate::scenario::OutputsSection;
use crate::viewer::{write_viewer, VIEWER};

/// The files `outputs` asks for, relative to the run folder.
pub fn files(outputs: &OutputsSection) -> Vec<String> {
    let mut f = Vec::new();
    if outputs.animation {
        f.push(ANIMATION.to_string());
    }
    if outputs.viewer {
        f.push(VIEWER.to_string());
    }
    f
}

/// Writes `plots/arm.gif` and `view.html` of the run `result` of `model` into `dir`, as
/// `out` asks.
pub fn write_run_visuals(
    dir: &Path,
    out: &OutputsSection,
    model: &ArmModel,
    result: &SimResult,
) -> Result<(), CliError> {
    if !out.animation && !out.viewer {
        return Ok(());
    }
    let scene = run_scene(model, result);
    let label = run_label(model);
    if out.animation {
        write_animation(dir, &scene, &label)?;
    }
    if out.viewer {
        let title = format!("flexarm run: {label}");
        write_viewer(dir, &title, &scene, &result.samples)?;
    }
    Ok(())
}
