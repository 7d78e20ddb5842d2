//! Eigenvalues of the state Jacobian at the horizontal (diagnostics).
use flexarm_core::model::arm::ArmModel;
use flexarm_core::model::spec::{ModelKind, ModelSpec};
use flexarm_core::params::presets;
use nalgebra::DMatrix;
fn main() {
    let model = ArmModel::new(
        &presets::thesis(),
        &ModelSpec::new(ModelKind::Tftfel),
        [0.0, 0.0],
    )
    .unwrap();
    let n = model.dof();
    let q = model.undeformed();
    let mut ws = model.dynamics.workspace();
    let mut j = DMatrix::zeros(2 * n, 2 * n);
    model
        .dynamics
        .state_jacobian(&q, &vec![0.0; n], [0.0; 2], &mut ws, &mut j)
        .unwrap();
    let ev = j.complex_eigenvalues();
    let mut v: Vec<f64> = ev.iter().map(|c| c.norm()).collect();
    v.sort_by(f64::total_cmp);
    println!("|lambda| of the state Jacobian: {v:?}");
    println!(
        "locked: {:?}",
        model.dynamics.linearize_locked(&q).unwrap().omega
    );
    println!(
        "M diag: {:?}",
        (0..n).map(|i| ws.terms.mass[(i, i)]).collect::<Vec<_>>()
    );
}
