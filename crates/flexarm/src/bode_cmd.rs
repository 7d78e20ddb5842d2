//! `flexarm bode`: magnitude and phase of the linear model's frequency response on a log
//! grid, as CSV and a Bode plot with the modes marked.

use std::path::PathBuf;

use clap::Args;
use flexarm_core::linear;

use crate::error::CliError;
use crate::linear_cmd::{linearize, loop_kind, pose, write_atomic, LinearArgs};
use crate::plot::{line_charts, Chart, Scale, Series};
use crate::scenario;

/// `flexarm bode` arguments.
#[derive(Args, Debug)]
pub struct BodeArgs {
    #[command(flatten)]
    pub linear: LinearArgs,
    /// Input: tau1, tau2 (open, torque), v1, v2 (open, voltage), theta1_ref, theta2_ref (closed).
    #[arg(long, value_name = "INPUT", default_value = "tau1")]
    pub from: String,
    /// Output: theta1, theta2, w1_tip, w2_tip, eta1_tip, eta2_tip, ee_dev_y, ee_dev_z, or
    /// ee (both deviations).
    #[arg(long, value_name = "OUTPUT", default_value = "w2_tip")]
    pub to: String,
    /// Lowest and highest frequency (Hz).
    #[arg(long, value_name = "F_MIN,F_MAX", default_value = "0.1,1000")]
    pub range_hz: String,
    /// Grid points.
    #[arg(long, default_value_t = 800)]
    pub points: usize,
    /// Output folder (bode.csv, bode.png).
    #[arg(long, value_name = "DIR", default_value = "flexarm-out/bode")]
    pub out: PathBuf,
}

/// Runs `flexarm bode`.
pub fn run(args: &BodeArgs) -> Result<(), CliError> {
    let a = &args.linear;
    let kind = loop_kind(&a.loop_kind, &a.inputs)?;
    let range: Vec<Option<f64>> = args
        .range_hz
        .split(',')
        .map(|x| x.trim().parse().ok())
        .collect();
    let (f0, f1) = match range.as_slice() {
        [Some(x), Some(y)] if *x > 0.0 && y > x && y.is_finite() => (*x, *y),
        _ => {
            return Err(CliError::input(format!(
                "--range-hz = {}: must be F_MIN,F_MAX with 0 < F_MIN < F_MAX (Hz)",
                args.range_hz
            )))
        }
    };
    if !(2..=100_000).contains(&args.points) {
        return Err(CliError::input(format!(
            "--points = {}: allowed 2 to 100000",
            args.points
        )));
    }
    let l = scenario::load(a.scenario.as_deref(), &a.sets)?;
    let joints = pose(a, &l)?;
    let model = scenario::build_model(&l)?;
    let lin = linearize(&l, &model, joints, kind)?;
    let input = lin.input_index(&args.from).ok_or_else(|| {
        let names: Vec<&str> = lin.inputs.iter().map(|s| s.name.as_str()).collect();
        CliError::input(format!(
            "--from = {}: allowed for this loop are {}",
            args.from,
            if names.is_empty() {
                "none (locked has no input)".into()
            } else {
                names.join(", ")
            }
        ))
    })?;
    let outputs: Vec<usize> = if args.to == "ee" {
        vec![6, 7]
    } else {
        vec![lin.output_index(&args.to).ok_or_else(|| {
            let names: Vec<&str> = lin.outputs.iter().map(|s| s.name.as_str()).collect();
            CliError::input(format!(
                "--to = {}: allowed are {}, ee",
                args.to,
                names.join(", ")
            ))
        })?]
    };
    let grid = linear::log_grid(f0, f1, args.points);
    let responses: Vec<_> = outputs
        .iter()
        .map(|&o| linear::frequency_response(&lin, input, o, &grid))
        .collect();
    let mut csv = String::from("frequency_hz");
    for &o in &outputs {
        let s = &lin.outputs[o];
        let u = &lin.inputs[input];
        csv += &format!(
            ",{0}_magnitude_{1}_per_{2},{0}_phase_deg",
            s.name,
            s.unit.replace(' ', "_"),
            u.unit.replace(' ', "_")
        );
    }
    csv.push('\n');
    let mags: Vec<Vec<f64>> = responses.iter().map(|r| r.magnitude()).collect();
    let phases: Vec<Vec<f64>> = responses.iter().map(|r| r.phase_deg()).collect();
    for k in 0..grid.len() {
        csv += &format!("{}", grid[k]);
        for i in 0..outputs.len() {
            csv += &format!(",{},{}", mags[i][k], phases[i][k]);
        }
        csv.push('\n');
    }
    write_atomic(&args.out.join("bode.csv"), csv.as_bytes())?;
    let u = &lin.inputs[input];
    let mut mag = Chart::new(
        format!("{} -> {} ({} loop)", u.name, args.to, lin.kind.name()),
        "frequency (Hz)",
        format!("magnitude (SI per {})", u.unit),
    )
    .x_scale(Scale::Log)
    .y_scale(Scale::Log);
    let mut ph = Chart::new("phase", "frequency (Hz)", "phase (deg)").x_scale(Scale::Log);
    for (i, &o) in outputs.iter().enumerate() {
        let name = &lin.outputs[o].name;
        let pts = grid.iter().copied().zip(mags[i].iter().copied()).collect();
        mag = mag.with(Series::new(name.clone(), pts).color(i));
        let pts = grid
            .iter()
            .copied()
            .zip(phases[i].iter().copied())
            .collect();
        ph = ph.with(Series::new(name.clone(), pts).color(i));
    }
    // the modes: vertical dashed markers spanning the magnitude range
    let all: Vec<f64> = mags
        .iter()
        .flatten()
        .copied()
        .filter(|m| *m > 0.0 && m.is_finite())
        .collect();
    let (lo, hi) = all
        .iter()
        .fold((f64::INFINITY, 0.0_f64), |(a, b), &m| (a.min(m), b.max(m)));
    let modes = linear::modes(&lin);
    for (k, m) in modes
        .iter()
        .filter(|m| m.oscillatory && m.frequency_hz >= f0 && m.frequency_hz <= f1)
        .enumerate()
    {
        let label = format!("mode {:.2} Hz, zeta {:.3}", m.frequency_hz, m.damping_ratio);
        let pts = vec![(m.frequency_hz, lo), (m.frequency_hz, hi)];
        mag = mag.with(
            Series::new(label, pts)
                .color(outputs.len() + k)
                .dashed(true),
        );
    }
    let tmp = args.out.join("bode.partial.png");
    line_charts(&tmp, (1000, 900), "", &[mag, ph], 1)
        .map_err(|e| CliError::failure(format!("plot: {e}")))?;
    let png = args.out.join("bode.png");
    std::fs::rename(&tmp, &png)
        .map_err(|e| CliError::failure(format!("cannot write {}: {e}", png.display())))?;
    println!(
        "flexarm bode: {} -> {}, {}",
        u.name,
        args.to,
        args.out.join("bode.csv").display()
    );
    Ok(())
}
