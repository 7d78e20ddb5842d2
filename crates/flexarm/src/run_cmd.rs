//! `flexarm run`: simulate one arm and write `timeseries.csv` and `summary.json`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use flexarm_core::integrate::Status;
use flexarm_core::model::arm::ArmModel;
use flexarm_core::modes::ModeFamily;
use flexarm_core::sim::{
    initial_state, simulate, InitialFlex, InitialState, MethodChoice, Sample, SimOptions,
    SimResult, TorqueTable,
};

use crate::control_args::{Built, ControlArgs};
use crate::error::CliError;
use crate::metrics_report::metrics;
use crate::model_args::ModelArgs;
use crate::output::OutputFolder;
use crate::plots_out::{write_plots, PLOTS};
use crate::run_summary::*;
use crate::sim_args::SimArgs;

/// Name of the time-series file in the output folder.
pub const TIMESERIES: &str = "timeseries.csv";
/// Name of the summary file in the output folder.
pub const SUMMARY: &str = "summary.json";

/// Name of a mode family as the CLI spells it.
pub fn family_name(f: ModeFamily) -> &'static str {
    match f {
        ModeFamily::ClampedFree => "clamped-free",
        ModeFamily::ClampedLoaded => "clamped-loaded",
    }
}

/// Reads and parses a torque table file (bad input names the file and the line).
pub fn read_table(path: &Path) -> Result<TorqueTable, CliError> {
    let shown = path.display();
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::input(format!("--torque-table = {shown}: cannot read: {e}")))?;
    TorqueTable::parse(&text).map_err(|e| {
        if e.line == 0 {
            CliError::input(format!("--torque-table = {shown}: {e}"))
        } else {
            CliError::input(format!(
                "--torque-table = {shown}, line {}: {}",
                e.line, e.message
            ))
        }
    })
}

/// The time series as CSV: header, then one row per sample in shortest round-trip form.
pub fn timeseries_csv(samples: &[Sample]) -> String {
    let mut s = String::with_capacity(32 * 16 * (samples.len() + 1));
    s += &Sample::COLUMNS.join(",");
    s.push('\n');
    for row in samples {
        for (i, v) in row.values().iter().enumerate() {
            if i > 0 {
                s.push(',');
            }
            let _ = write!(s, "{v:e}");
        }
        s.push('\n');
    }
    s
}

/// Everything a run needs, checked: nothing has been written yet.
struct Prepared {
    model: ArmModel,
    opts: SimOptions,
    flex: InitialFlex,
    init: InitialState,
    table: Option<TorqueTable>,
    control: Built,
    out: PathBuf,
}

fn prepare(
    model: &ModelArgs,
    sim: &SimArgs,
    ctl: &ControlArgs,
    default_out: &str,
) -> Result<Prepared, CliError> {
    let built = model.build()?;
    let mut opts = sim.sim_options()?;
    let flex = sim.initial_flex()?;
    let table = sim.torque_table.as_deref().map(read_table).transpose()?;
    let control = ctl.build(&built, table.as_ref())?;
    if let Some(period) = control.sample_period {
        opts.solver.max_step = Some(opts.solver.max_step.map_or(period, |h| h.min(period)));
    }
    let init = initial_state(&built, &flex, [0.0; 2])
        .map_err(|e| CliError::input(format!("--initial = {}: {e}", sim.initial)))?;
    let out = sim
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(default_out));
    Ok(Prepared {
        model: built,
        opts,
        flex,
        init,
        table,
        control,
        out,
    })
}

fn summary(
    p: &Prepared,
    model_args: &ModelArgs,
    sim: &SimArgs,
    ctl: &ControlArgs,
    r: &SimResult,
) -> RunSummary {
    let m = &p.model;
    let conservative =
        p.table.is_none() && p.control.reference.is_none() && m.spec.damping_ratio == 0.0;
    let deg = |a: [f64; 2]| a.map(f64::to_degrees);
    let (status, failure) = match &r.status {
        Status::Complete => ("complete", None),
        Status::Failed { time, reason } => (
            "failed",
            Some(FailureSummary {
                time_s: *time,
                reason: reason.clone(),
            }),
        ),
        Status::Stopped { time } => (
            "failed",
            Some(FailureSummary {
                time_s: *time,
                reason: "stopped by the observer".into(),
            }),
        ),
    };
    RunSummary {
        flexarm_version: env!("CARGO_PKG_VERSION").to_string(),
        command_line: std::env::args().collect(),
        status: status.into(),
        partial: !r.status.is_complete(),
        failure,
        preset: model_args.preset.clone(),
        model: ModelSummary {
            kind: m.spec.kind.name().to_string(),
            bending_modes: m.spec.bending_modes,
            torsion_modes: m.spec.torsion_modes,
            mode_family: family_name(m.spec.mode_family).into(),
            damping_ratio: m.spec.damping_ratio,
            dof: m.dof(),
            coordinates: m.coordinate_names(),
        },
        payload: PayloadSummary {
            mass_kg: m.params.payload.mass,
            offset_m: m.params.payload.offset,
            centred: model_args.centred,
        },
        initial: InitialSummary {
            flex: sim.initial.clone(),
            theta1_deg: model_args.joints_deg[0],
            theta2_deg: model_args.joints_deg[1],
            joint_rates_rad_s: [p.init.qd[0], p.init.qd[1]],
            static_residual: p.init.residual,
            static_newton_iterations: matches!(p.flex, InitialFlex::Static)
                .then_some(p.init.iterations),
            q0: p.init.q.clone(),
        },
        controller: ControllerSummary {
            kind: p.control.controller.name().into(),
            torque_table: sim.torque_table.as_ref().map(|t| t.display().to_string()),
            actuator: p.control.reference.as_ref().map(|_| ctl.actuator.clone()),
            pole_rad_s: (p.control.reference.is_some() && ctl.kp.is_none()).then_some(ctl.pole),
            kp: p.control.gains.map(|g| g.kp),
            kv: p.control.gains.map(|g| g.kv),
            sample_period_s: p.control.sample_period,
            reference: p.control.reference.as_ref().map(|mv| MoveSummary {
                profile: mv.profile.to_string(),
                start_deg: deg(mv.start),
                goal_deg: deg(mv.goal),
                duration_s: mv.duration,
            }),
        },
        simulation: SimulationSummary {
            end_time_s: p.opts.end_time,
            output_dt_s: p.opts.output_dt,
            samples_requested: p.opts.output_times().len(),
            samples_written: r.samples.len(),
        },
        solver: SolverSummary {
            method_requested: match p.opts.method {
                MethodChoice::Auto => "auto".into(),
                MethodChoice::Fixed(m) => m.name().into(),
            },
            method: r.method.name().into(),
            rtol: p.opts.solver.rtol,
            atol: p.opts.solver.atol,
            max_step_s: p.opts.solver.max_step,
            max_steps: p.opts.solver.max_steps,
        },
        stats: (&r.stats).into(),
        energy: EnergySummary {
            initial_j: r.energy.initial,
            final_j: r.energy.last,
            conservative,
        },
        energy_drift: conservative.then_some(DriftSummary {
            initial_j: r.energy.initial,
            final_j: r.energy.last,
            max_relative_deviation: r.energy.max_relative_deviation,
        }),
        columns: Sample::COLUMNS
            .iter()
            .zip(Sample::UNITS)
            .map(|(n, u)| Column {
                name: (*n).into(),
                unit: u.into(),
            })
            .collect(),
        metrics: p
            .control
            .reference
            .as_ref()
            .and_then(|mv| metrics(&r.samples, mv)),
        files: [TIMESERIES, SUMMARY]
            .into_iter()
            .chain(PLOTS)
            .map(String::from)
            .collect(),
    }
}

fn screen(s: &RunSummary, r: &SimResult, out: &Path) -> String {
    let mut t = format!(
        "flexarm run: {} ({} dof, {} shapes), preset {}, payload {} kg, from {:.3} / {:.3} deg ({}), {} s\n",
        s.model.kind,
        s.model.dof,
        s.model.mode_family,
        s.preset,
        s.payload.mass_kg,
        s.initial.theta1_deg,
        s.initial.theta2_deg,
        s.initial.flex,
        s.simulation.end_time_s,
    );
    let st = &s.stats;
    let _ = writeln!(
        t,
        "  method {} (requested {}), {}: {} steps ({} rejected), {} rhs evals, {} jacobians, wall time {:.3} s",
        s.solver.method,
        s.solver.method_requested,
        s.status,
        st.steps,
        st.rejected_steps,
        st.rhs_evals,
        st.jacobian_evals,
        st.wall_time_s
    );
    if let Some(last) = r.samples.last() {
        let _ = writeln!(
            t,
            "  at t = {:.4} s: theta1 = {:.4} deg, theta2 = {:.4} deg, tip deflections {:.3e} / {:.3e} m",
            last.t,
            last.theta[0].to_degrees(),
            last.theta[1].to_degrees(),
            last.w_tip[0],
            last.w_tip[1]
        );
    }
    match &s.energy_drift {
        Some(d) => {
            let _ = writeln!(
                t,
                "  energy drift {:.3e} (max relative), E(0) = {:.6} J, E(end) = {:.6} J",
                d.max_relative_deviation, d.initial_j, d.final_j
            );
        }
        None => {
            let _ = writeln!(
                t,
                "  energy E(0) = {:.6} J, E(end) = {:.6} J (not conservative: torques or damping)",
                s.energy.initial_j, s.energy.final_j
            );
        }
    }
    let _ = writeln!(
        t,
        "  {} samples written to {}",
        s.simulation.samples_written,
        out.display()
    );
    t
}

/// Runs `flexarm run` (or the default job, which passes `flexarm-out/default`).
pub fn run(
    model_args: &ModelArgs,
    sim: &SimArgs,
    ctl: &ControlArgs,
    default_out: &str,
) -> Result<(), CliError> {
    let p = prepare(model_args, sim, ctl, default_out)?;
    // Bad `--out` is still bad input (exit 2) and is found before the simulation runs.
    let folder = OutputFolder::prepare(&p.out)?;
    let result = simulate(&p.model, p.control.controller.as_ref(), &p.init, &p.opts)
        .map_err(|e| CliError::input(e.to_string()))?;
    let s = summary(&p, model_args, sim, ctl, &result);
    let json = serde_json::to_string_pretty(&s)
        .map_err(|e| CliError::failure(format!("summary.json: {e}")))?;
    folder.write(TIMESERIES, timeseries_csv(&result.samples).as_bytes())?;
    folder.write(SUMMARY, (json + "\n").as_bytes())?;
    write_plots(folder.staging(), &result.samples)?;
    let out = folder.target().to_path_buf();
    folder.commit()?;
    if !sim.quiet {
        print!("{}", screen(&s, &result, &out));
    }
    match s.failure {
        None => Ok(()),
        Some(f) => Err(CliError::failure(format!(
            "simulation failed at t = {} s: {}; partial outputs ({} samples, up to t = {} s) written to {}",
            f.time_s,
            f.reason,
            result.samples.len(),
            result.samples.last().map_or(0.0, |x| x.t),
            out.display()
        ))),
    }
}
