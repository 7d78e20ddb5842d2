//! The models the compiled kernel's costs and thresholds are measured on
//! (`model::kernel::JACOBIANS_BEFORE_COMPILE`, `JACOBIANS_BEFORE_RECOMPILE`).

use crate::benchmark::fall::fall_model;
use crate::model::arm::{ArmModel, BuildError};
use crate::model::spec::{ModelKind, ModelSpec};
use crate::params::presets;

/// The fall's model, and the thesis arm's TFTFEL with 1 and 3 modes per field (built at
/// joint angles of 0.26 rad, as in the benches), each with its name.
pub fn kernel_models() -> Result<Vec<(String, ArmModel)>, BuildError> {
    let p = presets::thesis();
    let mut v = vec![("fall".to_string(), fall_model()?.0)];
    for modes in [1, 3] {
        let spec = ModelSpec::new(ModelKind::Tftfel).with_modes(modes);
        v.push((
            format!("TFTFEL {modes} mode(s) per field"),
            ArmModel::new(&p, &spec, [0.26, 0.26])?,
        ));
    }
    Ok(v)
}
