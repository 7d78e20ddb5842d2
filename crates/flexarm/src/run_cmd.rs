//! `flexarm run`: simulate one arm and write `timeseries.csv` and `summary.json`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use flexarm_core::integrate::{SolverStats, Status};
use flexarm_core::model::arm::ArmModel;
use flexarm_core::modes::ModeFamily;
use flexarm_core::sim::{
    initial_state, simulate, InitialFlex, InitialState, MethodChoice, OpenLoop, Passive, Sample,
    SimOptions, SimResult, TorqueTable,
};
use serde::Serialize;

use crate::error::CliError;
use crate::model_args::ModelArgs;
use crate::output::OutputFolder;
use crate::sim_args::SimArgs;

/// Name of the time-series file in the output folder.
pub const TIMESERIES: &str = "timeseries.csv";
/// Name of the summary file in the output folder.
pub const SUMMARY: &str = "summary.json";

/// The model of a run.
#[derive(Serialize, Debug)]
pub struct ModelSummary {
    /// Model name: rr, tt, ttel, ttfel, tftfel.
    pub kind: String,
    /// Assumed modes per bending field that is on.
    pub bending_modes: usize,
    /// Assumed modes per torsion field that is on.
    pub torsion_modes: usize,
    /// Mode-shape family: clamped-free or clamped-loaded.
    pub mode_family: String,
    /// Structural damping ratio of the elastic coordinates (dimensionless).
    pub damping_ratio: f64,
    /// Number of generalized coordinates.
    pub dof: usize,
    /// Generalized coordinates in q order (joint angles in rad, deflections in m,
    /// twists in rad, modal amplitudes in the shape's units).
    pub coordinates: Vec<String>,
}

/// The payload at the end effector.
#[derive(Serialize, Debug)]
pub struct PayloadSummary {
    /// Mass (kg).
    pub mass_kg: f64,
    /// Payload CG in the end-effector frame x3, y3, z3 (m).
    pub offset_m: [f64; 3],
    /// Whether `--centred` put the CG at the end-effector origin.
    pub centred: bool,
}

/// The initial state.
#[derive(Serialize, Debug)]
pub struct InitialSummary {
    /// `static` (equilibrium under gravity with the joints held) or `undeformed`.
    pub flex: String,
    /// Initial joint angle theta1 (deg).
    pub theta1_deg: f64,
    /// Initial joint angle theta2 (deg).
    pub theta2_deg: f64,
    /// Initial joint rates (rad/s): the arm is released at rest.
    pub joint_rates_rad_s: [f64; 2],
    /// Norm of the elastic generalized force left at the static equilibrium (SI);
    /// null unless `flex` is `static`.
    pub static_residual: Option<f64>,
    /// Newton iterations of the static equilibrium; null unless `flex` is `static`.
    pub static_newton_iterations: Option<usize>,
    /// q at t = 0, in the order of `model.coordinates` (SI, rad).
    pub q0: Vec<f64>,
}

/// What drives the joints.
#[derive(Serialize, Debug)]
pub struct ControllerSummary {
    /// `none` (passive: gravity only) or `open-loop` (torque table).
    pub kind: String,
    /// The torque table file, as given; null without one.
    pub torque_table: Option<String>,
}

/// The time grid.
#[derive(Serialize, Debug)]
pub struct SimulationSummary {
    /// End time (s).
    pub end_time_s: f64,
    /// Output sample interval (s).
    pub output_dt_s: f64,
    /// Output samples requested (including t = 0 and the end time).
    pub samples_requested: usize,
    /// Output samples written to `timeseries.csv`.
    pub samples_written: usize,
}

/// Integrator choice and tolerances.
#[derive(Serialize, Debug)]
pub struct SolverSummary {
    /// Method as requested: auto, bdf, esdirk34, trbdf2, rk.
    pub method_requested: String,
    /// Method actually used (what `auto` resolved to).
    pub method: String,
    /// Relative tolerance (dimensionless).
    pub rtol: f64,
    /// Absolute tolerance (state units: rad, m, rad/s, m/s).
    pub atol: f64,
    /// Largest step size (s); null: unlimited.
    pub max_step_s: Option<f64>,
    /// Most accepted steps allowed.
    pub max_steps: usize,
}

/// Work done by the integrator.
#[derive(Serialize, Debug)]
pub struct StatsSummary {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected step attempts (error-test plus Newton failures).
    pub rejected_steps: usize,
    /// Local-error test failures.
    pub error_test_failures: usize,
    /// Newton convergence failures.
    pub nonlinear_failures: usize,
    /// Newton iterations over all implicit stage solves.
    pub newton_iterations: usize,
    /// Right-hand-side evaluations.
    pub rhs_evals: usize,
    /// Jacobian evaluations.
    pub jacobian_evals: usize,
    /// LU factorisations of the Newton matrix.
    pub lu_factorizations: usize,
    /// Wall-clock time of the integration (s).
    pub wall_time_s: f64,
}

impl From<&SolverStats> for StatsSummary {
    fn from(s: &SolverStats) -> Self {
        Self {
            steps: s.steps,
            rejected_steps: s.rejected_steps,
            error_test_failures: s.error_test_failures,
            nonlinear_failures: s.nonlinear_failures,
            newton_iterations: s.newton_iterations,
            rhs_evals: s.rhs_evals,
            jacobian_evals: s.jacobian_evals,
            lu_factorizations: s.lu_factorizations,
            wall_time_s: s.wall_time_s,
        }
    }
}

/// Where a failed run stopped.
#[derive(Serialize, Debug)]
pub struct FailureSummary {
    /// Solver time of the last accepted step (s).
    pub time_s: f64,
    /// Why the run stopped.
    pub reason: String,
}

/// Total energy T + V.
#[derive(Serialize, Debug)]
pub struct EnergySummary {
    /// At t = 0 (J).
    #[serde(rename = "initial_J")]
    pub initial_j: f64,
    /// At the last sample written (J).
    #[serde(rename = "final_J")]
    pub final_j: f64,
    /// True when no torques act and the damping ratio is 0 (energy should be conserved).
    pub conservative: bool,
}

/// Energy drift of a conservative run.
#[derive(Serialize, Debug)]
pub struct DriftSummary {
    /// At t = 0 (J).
    #[serde(rename = "initial_J")]
    pub initial_j: f64,
    /// At the last sample written (J).
    #[serde(rename = "final_J")]
    pub final_j: f64,
    /// `max |E(t) - E(0)| / scale` over the samples, scale = max(|E(0)|, largest kinetic
    /// energy of the run, 1e-12 J) (dimensionless).
    pub max_relative_deviation: f64,
}

/// One column of `timeseries.csv`.
#[derive(Serialize, Debug)]
pub struct Column {
    /// Header name.
    pub name: String,
    /// SI unit (angles in rad).
    pub unit: String,
}

/// Contents of `summary.json`.
#[derive(Serialize, Debug)]
pub struct RunSummary {
    /// flexarm version.
    pub flexarm_version: String,
    /// The command line that made this run.
    pub command_line: Vec<String>,
    /// `complete` or `failed`.
    pub status: String,
    /// True when the run failed and the files hold only the samples computed until then.
    pub partial: bool,
    /// Where and why a failed run stopped; null when complete.
    pub failure: Option<FailureSummary>,
    /// Parameter preset: thesis or thesis-original.
    pub preset: String,
    /// The model.
    pub model: ModelSummary,
    /// The payload.
    pub payload: PayloadSummary,
    /// The initial state.
    pub initial: InitialSummary,
    /// What drives the joints.
    pub controller: ControllerSummary,
    /// The time grid.
    pub simulation: SimulationSummary,
    /// Integrator choice and tolerances.
    pub solver: SolverSummary,
    /// Integrator work counters.
    pub stats: StatsSummary,
    /// Energy at the start and the end.
    pub energy: EnergySummary,
    /// Energy drift, for conservative runs only (null otherwise).
    pub energy_drift: Option<DriftSummary>,
    /// Columns of `timeseries.csv`, in order.
    pub columns: Vec<Column>,
    /// Files in this folder.
    pub files: Vec<String>,
}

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
    out: PathBuf,
}

fn prepare(model: &ModelArgs, sim: &SimArgs, default_out: &str) -> Result<Prepared, CliError> {
    let built = model.build()?;
    let opts = sim.sim_options()?;
    let flex = sim.initial_flex()?;
    let table = sim.torque_table.as_deref().map(read_table).transpose()?;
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
        out,
    })
}

fn summary(p: &Prepared, model_args: &ModelArgs, sim: &SimArgs, r: &SimResult) -> RunSummary {
    let m = &p.model;
    let conservative = p.table.is_none() && m.spec.damping_ratio == 0.0;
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
            kind: if p.table.is_some() {
                "open-loop"
            } else {
                "none"
            }
            .into(),
            torque_table: sim.torque_table.as_ref().map(|t| t.display().to_string()),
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
        files: vec![TIMESERIES.into(), SUMMARY.into()],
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
pub fn run(model_args: &ModelArgs, sim: &SimArgs, default_out: &str) -> Result<(), CliError> {
    let p = prepare(model_args, sim, default_out)?;
    // Bad `--out` is still bad input (exit 2) and is found before the simulation runs.
    let folder = OutputFolder::prepare(&p.out)?;
    let result = match &p.table {
        Some(t) => simulate(&p.model, &OpenLoop(t.clone()), &p.init, &p.opts),
        None => simulate(&p.model, &Passive, &p.init, &p.opts),
    }
    .map_err(|e| CliError::input(e.to_string()))?;
    let s = summary(&p, model_args, sim, &result);
    let json = serde_json::to_string_pretty(&s)
        .map_err(|e| CliError::failure(format!("summary.json: {e}")))?;
    folder.write(TIMESERIES, timeseries_csv(&result.samples).as_bytes())?;
    folder.write(SUMMARY, (json + "\n").as_bytes())?;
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
