//! The plots a run writes into `plots/`: joint angles against the reference, tip
//! deflections and twists, end-effector deviation, torques and voltages.

use std::path::Path;

use flexarm_core::sim::Sample;
use rayon::prelude::*;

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

/// Adds the series of joint or link 2 to `chart` only for a two-link arm (`links` = 2): with
/// one link, joint 2 is locked and link 2 has no length, so its curves would be flat zeros.
fn with_second(chart: Chart, links: usize, s: Series) -> Chart {
    if links > 1 {
        chart.with(s)
    } else {
        chart
    }
}

/// The charts of the four plots of [`PLOTS`], in that order, for an arm with `links` links
/// (1 or 2).
pub fn run_charts(samples: &[Sample], links: usize) -> [Vec<Chart>; 4] {
    let deg = 180.0 / std::f64::consts::PI;
    let t = "time t (s)";
    let two = |chart: Chart, s: Series| with_second(chart, links, s);
    let has_ref = samples.first().is_some_and(|s| s.theta_ref[0].is_finite());
    let mut joints = two(
        Chart::new("Joint angles", t, "angle (deg)")
            .with(series(samples, "theta1", deg, |s| s.theta[0]).color(0)),
        series(samples, "theta2", deg, |s| s.theta[1]).color(1),
    );
    if has_ref {
        joints = two(
            joints.with(
                series(samples, "theta1 reference", deg, |s| s.theta_ref[0])
                    .color(0)
                    .dashed(true),
            ),
            series(samples, "theta2 reference", deg, |s| s.theta_ref[1])
                .color(1)
                .dashed(true),
        );
    }
    let mut first = vec![joints];
    if has_ref {
        first.push(two(
            Chart::new("Tracking error theta - theta_ref", t, "error (deg)")
                .with(series(samples, "joint 1", deg, |s| s.theta[0] - s.theta_ref[0]).color(0)),
            series(samples, "joint 2", deg, |s| s.theta[1] - s.theta_ref[1]).color(1),
        ));
    }
    let tips = vec![
        two(
            Chart::new("Tip deflections", t, "deflection (mm)")
                .with(series(samples, "w1(l1)", 1e3, |s| s.w_tip[0]).color(0)),
            series(samples, "w2(l2)", 1e3, |s| s.w_tip[1]).color(1),
        ),
        two(
            Chart::new("Tip twists", t, "twist (mrad)")
                .with(series(samples, "eta1(l1)", 1e3, |s| s.eta_tip[0]).color(2)),
            series(samples, "eta2(l2)", 1e3, |s| s.eta_tip[1]).color(3),
        ),
    ];
    let ee = vec![Chart::new(
        "End-effector elastic deviation |pc - pc_rigid|",
        t,
        "deviation (mm)",
    )
    .with(series(samples, "deviation", 1e3, |s| s.ee_dev).color(0))];
    let mut drives = vec![two(
        Chart::new("Joint torques", t, "torque (N m)")
            .with(series(samples, "tau1", 1.0, |s| s.tau[0]).color(0)),
        series(samples, "tau2", 1.0, |s| s.tau[1]).color(1),
    )];
    if samples.first().is_some_and(|s| s.voltage[0].is_finite()) {
        drives.push(two(
            Chart::new("Motor voltages", t, "voltage (V)")
                .with(series(samples, "v1", 1.0, |s| s.voltage[0]).color(0)),
            series(samples, "v2", 1.0, |s| s.voltage[1]).color(1),
        ));
    }
    [first, tips, ee, drives]
}

/// Draws the four plots of a run of an arm with `links` links (1 or 2) into `dir/plots/` as
/// PNG and, with `svg`, also as SVG. Each file has its charts side by side. The files are
/// drawn in parallel (rayon); when several fail, the first in [`PLOTS`] order is reported.
pub fn write_plots(
    dir: &Path,
    samples: &[Sample],
    svg: bool,
    links: usize,
) -> Result<(), CliError> {
    let plots = dir.join("plots");
    std::fs::create_dir_all(&plots)
        .map_err(|e| CliError::failure(format!("{}: {e}", plots.display())))?;
    let mut jobs = Vec::new();
    for (name, charts) in PLOTS.iter().zip(run_charts(samples, links)) {
        if svg {
            jobs.push((name.to_string(), charts.clone()));
            jobs.push((name.replace(".png", ".svg"), charts));
        } else {
            jobs.push((name.to_string(), charts));
        }
    }
    let size = (1600, 700);
    jobs.into_par_iter()
        .map(|(file, charts)| {
            line_charts(dir.join(&file), size, "", &charts, charts.len())
                .map_err(|e| CliError::failure(format!("{file}: {e}")))
        })
        .collect::<Vec<_>>()
        .into_iter()
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(charts: &[Vec<Chart>; 4]) -> Vec<String> {
        charts
            .iter()
            .flatten()
            .flat_map(|c| c.series.iter().map(|s| s.label.clone()))
            .collect()
    }

    #[test]
    fn a_one_link_arm_draws_no_joint_2_or_link_2_curves() {
        let samples: Vec<Sample> = (0..3)
            .map(|i| Sample {
                t: i as f64,
                theta: [0.1, 0.2],
                dtheta: [0.0; 2],
                w_tip: [1e-3; 2],
                eta_tip: [1e-4; 2],
                ee: [0.0; 3],
                ee_dev: 1e-3,
                tau: [1.0; 2],
                theta_ref: [0.1; 2],
                dtheta_ref: [0.0; 2],
                voltage: [2.0; 2],
                motor_torque: [0.1; 2],
                saturated: [false; 2],
                energy: 1.0,
                u_tip: [0.0; 2],
            })
            .collect();
        let two = labels(&run_charts(&samples, 2));
        let one = labels(&run_charts(&samples, 1));
        for l in ["theta2", "w2(l2)", "eta2(l2)", "tau2"] {
            assert!(two.iter().any(|s| s == l), "{l} missing for two links");
            assert!(!one.iter().any(|s| s == l), "{l} drawn for one link");
        }
        // theta2, its reference, joint 2's error, w2, eta2, tau2, v2.
        assert_eq!(one.len() + 7, two.len());
        assert!(one.iter().any(|s| s == "theta1"));
    }
}
