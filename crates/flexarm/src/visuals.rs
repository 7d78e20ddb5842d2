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
    if animates(outputs) {
        f.push(ANIMATION.to_string());
    }
    if outputs.viewer {
        f.push(VIEWER.to_string());
    }
    f
}

/// Whether the run writes `plots/arm.gif`: `outputs.animation`, and the plots folder it
/// lives in (`outputs.plots = false` writes no `plots/` at all).
fn animates(outputs: &OutputsSection) -> bool {
    outputs.animation && outputs.plots
}

/// Writes `plots/arm.gif` and `view.html` of the run `result` of `model` into `dir`, as
/// `out` asks.
pub fn write_run_visuals(
    dir: &Path,
    out: &OutputsSection,
    model: &ArmModel,
    result: &SimResult,
) -> Result<(), CliError> {
    if !animates(out) && !out.viewer {
        return Ok(());
    }
    let scene = run_scene(model, result);
    let label = run_label(model);
    if animates(out) {
        write_animation(dir, &scene, &label)?;
    }
    if out.viewer {
        let title = format!("flexarm run: {label}");
        write_viewer(dir, &title, &scene, &result.samples)?;
    }
    Ok(())
}
