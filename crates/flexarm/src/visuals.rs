//! The animation and the viewer of a run folder (`outputs.animation`, `outputs.viewer`).

use std::path::Path;

use crate::animation::{run_label, run_scene, write_animation, ANIMATION};
use crate::error::CliError;
use crate::run::Outcome;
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

/// Writes `plots/arm.gif` and `view.html` of outcome `o` into `dir`, as its scenario asks.
pub fn write_run_visuals(dir: &Path, o: &Outcome) -> Result<(), CliError> {
    let out = &o.prepared.loaded.scenario.outputs;
    if !out.animation && !out.viewer {
        return Ok(());
    }
    let model = &o.prepared.resolved.model;
    let scene = run_scene(model, &o.result);
    let label = run_label(model);
    if out.animation {
        write_animation(dir, &scene, &label)?;
    }
    if out.viewer {
        let title = format!("flexarm run: {label}");
        write_viewer(dir, &title, &scene, &o.result.samples)?;
    }
    Ok(())
}
