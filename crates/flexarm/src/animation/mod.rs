//! Seeing the arm move: the per-frame geometry of a run ([`scene`]), a fixed perspective
//! camera ([`camera`]), one frame drawn with plotters ([`render`], its text rasterised
//! once for all frames by [`text`]) and the looping
//! `plots/arm.gif` ([`gif_out`], encoded by the `gif` crate, a maintained pure-Rust
//! encoder, so no system tool is needed). The interactive `view.html` uses the same
//! scene ([`crate::viewer`]).

pub mod camera;
pub mod gif_out;
pub mod render;
pub mod scene;
pub mod text;

use std::path::Path;

use flexarm_core::model::arm::ArmModel;
use flexarm_core::sim::SimResult;

use crate::error::CliError;
pub use gif_out::{scene_fps, speed_for};
pub use scene::Scene;

/// Name of the animation in the output folder.
pub const ANIMATION: &str = "plots/arm.gif";

/// The scene of a run at the animation's frame rate.
pub fn run_scene(model: &ArmModel, result: &SimResult) -> Scene {
    let duration = match (result.samples.first(), result.samples.last()) {
        (Some(a), Some(b)) => b.t - a.t,
        _ => 0.0,
    };
    Scene::build(model, &result.samples, &result.states, scene_fps(duration))
}

/// One-line description of a run for the animation: model, payload and offset.
pub fn run_label(model: &ArmModel) -> String {
    let p = &model.params.payload;
    let e = p.offset;
    let off = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
    format!(
        "{}, {} kg payload {}",
        model.spec.kind.name().to_uppercase(),
        p.mass,
        if off > 0.0 {
            format!("{:.0} mm off-centre", 1e3 * off)
        } else {
            "centred".into()
        }
    )
}

/// Writes `dir/plots/arm.gif` for `scene` (written to a temporary name, then renamed).
pub fn write_animation(dir: &Path, scene: &Scene, label: &str) -> Result<(), CliError> {
    let path = dir.join(ANIMATION);
    let fail = |e: String| CliError::failure(format!("{}: {e}", path.display()));
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).map_err(|e| fail(e.to_string()))?;
    }
    let duration = scene.frames.len().saturating_sub(1) as f64 / scene.fps;
    let mut bytes = Vec::new();
    gif_out::write_gif(&mut bytes, scene, label, speed_for(duration)).map_err(fail)?;
    let tmp = path.with_extension("gif.partial");
    std::fs::write(&tmp, &bytes).map_err(|e| fail(e.to_string()))?;
    std::fs::rename(&tmp, &path).map_err(|e| fail(e.to_string()))
}
