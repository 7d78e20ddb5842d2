//! The plots a run writes into `plots/`: joint angles against the reference, tip
//! deflections and twists, end-effector deviation, torques and voltages.

use std::path::Path;

use flexarm_core::sim::Sample;

use crate::error::CliError;
use crate::plot::{line_charts, Chart, Series};

/// Plot files written, relative to the output folder.
pub const PLOTS: [&str; 4] = [
    "plots/joints.png",
    "plots/tips.png",
    "plots/end_effector.png",
    "plots/drives.png",
];

/// The series `(t, scale * f(sample))` of `samples`, non-finite values left out.
pub fn series(samples: &[Sample], label: &str, scale: f64, f: impl Fn(&Sample) -> f64) -> Series {
    Series::new(
        label,
        samples
            .iter()
            .map(|s| (s.t, scale * f(s)))
            .filter(|p| p.1.is_finite())
            .collect(),
    )
}

/// Draws the four plots of a run into `dir/plots/` as PNG and, with `svg`, also as SVG.
pub fn write_plots(dir: &Path, samples: &[Sample], svg: bool) -> Result<(), CliError> {
    let plots = dir.join("plots");
    std::fs::create_dir_all(&plots)
        .map_err(|e| CliError::failure(format!("{}: {e}", plots.display())))?;
    let deg = 180.0 / std::f64::consts::PI;
    let t = "time t (s)";
    let has_ref = samples.first().is_some_and(|s| s.theta_ref[0].is_finite());
    let mut joints = Chart::new("Joint angles", t, "angle (deg)")
        .with(series(samples, "theta1", deg, |s| s.theta[0]).color(0))
        .with(series(samples, "theta2", deg, |s| s.theta[1]).color(1));
    if has_ref {
        joints = joints
            .with(
                series(samples, "theta1 reference", deg, |s| s.theta_ref[0])
                    .color(0)
                    .dashed(true),
            )
            .with(
                series(samples, "theta2 reference", deg, |s| s.theta_ref[1])
                    .color(1)
                    .dashed(true),
            );
    }
    let error = Chart::new("Tracking error theta - theta_ref", t, "error (deg)")
        .with(series(samples, "joint 1", deg, |s| s.theta[0] - s.theta_ref[0]).color(0))
        .with(series(samples, "joint 2", deg, |s| s.theta[1] - s.theta_ref[1]).color(1));
    let mut first = vec![joints];
    if has_ref {
        first.push(error);
    }
    let cols = first.len();
    let draw = |name: &str, charts: &[Chart], columns: usize| {
        let size = (1600, 700 * charts.len().div_ceil(columns) as u32);
        let mut names = vec![name.to_string()];
        if svg {
            names.push(name.replace(".png", ".svg"));
        }
        for file in names {
            line_charts(dir.join(&file), size, "", charts, columns)
                .map_err(|e| CliError::failure(format!("{file}: {e}")))?;
        }
        Ok::<(), CliError>(())
    };
    draw(PLOTS[0], &first, cols)?;
    let tips = [
        Chart::new("Tip deflections", t, "deflection (mm)")
            .with(series(samples, "w1(l1)", 1e3, |s| s.w_tip[0]).color(0))
            .with(series(samples, "w2(l2)", 1e3, |s| s.w_tip[1]).color(1)),
        Chart::new("Tip twists", t, "twist (mrad)")
            .with(series(samples, "eta1(l1)", 1e3, |s| s.eta_tip[0]).color(2))
            .with(series(samples, "eta2(l2)", 1e3, |s| s.eta_tip[1]).color(3)),
    ];
    draw(PLOTS[1], &tips, 2)?;
    let ee = [Chart::new(
        "End-effector elastic deviation |pc - pc_rigid|",
        t,
        "deviation (mm)",
    )
    .with(series(samples, "deviation", 1e3, |s| s.ee_dev).color(0))];
    draw(PLOTS[2], &ee, 1)?;
    let mut drives = vec![Chart::new("Joint torques", t, "torque (N m)")
        .with(series(samples, "tau1", 1.0, |s| s.tau[0]).color(0))
        .with(series(samples, "tau2", 1.0, |s| s.tau[1]).color(1))];
    if samples.first().is_some_and(|s| s.voltage[0].is_finite()) {
        drives.push(
            Chart::new("Motor voltages", t, "voltage (V)")
                .with(series(samples, "v1", 1.0, |s| s.voltage[0]).color(0))
                .with(series(samples, "v2", 1.0, |s| s.voltage[1]).color(1)),
        );
    }
    let cols = drives.len();
    draw(PLOTS[3], &drives, cols)
}
