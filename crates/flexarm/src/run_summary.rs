//! The layout of `summary.json` written by `flexarm run`.

use flexarm_core::integrate::SolverStats;
use serde::Serialize;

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
    /// Number of links, 1 or 2.
    pub links: usize,
    /// Whether geometric stiffening (axial foreshortening) is on.
    pub geometric_stiffening: bool,
    /// Link 1's torsion shapes: fixed or configuration-dependent.
    pub link1_torsion_shapes: String,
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
    /// Whether the payload CG is at the end-effector origin (`payload.offset = [0, 0, 0]`).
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
    /// `none` (passive: gravity only), `open-loop` (torque table), `ijc`, `ijc-gravity`,
    /// `nonlinear`, `computed-torque` or `ffc`.
    pub kind: String,
    /// The torque table file, as given; null without one.
    pub torque_table: Option<String>,
    /// `servo` or `ideal`; null without a feedback controller.
    pub actuator: Option<String>,
    /// Design pole P (rad/s) when the gains were designed; null otherwise.
    pub pole_rad_s: Option<f64>,
    /// Proportional gains of joint 1, 2 (V/rad servo, N m/rad ideal, 1/s^2 computed torque).
    pub kp: Option<[f64; 2]>,
    /// Rate gains of joint 1, 2 (V s/rad servo, N m s/rad ideal, 1/s computed torque).
    pub kv: Option<[f64; 2]>,
    /// Zero-order-hold sample period (s); null for a continuous controller.
    pub sample_period_s: Option<f64>,
    /// The reference move; null without one. With a shaper its duration is the shaped
    /// move's.
    pub reference: Option<MoveSummary>,
    /// The input shaper (impulses, the modes it cancels, the added duration); absent
    /// without one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shaper: Option<crate::shaping::ShaperReport>,
}

/// A reference move.
#[derive(Serialize, Debug)]
pub struct MoveSummary {
    /// ramp, bang-bang or quintic.
    pub profile: String,
    /// Start angles (deg).
    pub start_deg: [f64; 2],
    /// Goal angles (deg).
    pub goal_deg: [f64; 2],
    /// Duration (s).
    pub duration_s: f64,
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
    /// Method as requested: auto, bdf, esdirk34, trbdf2, rk, vern8, vern9, radau5.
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
    /// True when no torques act, the damping ratio is 0 and the equations conserve energy
    /// (fixed shapes): energy should then be conserved.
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
    /// SHA-256 (hex) of the resolved `scenario.toml` written with the run.
    pub scenario_sha256: String,
    /// The scenario file as given, or `default scenario`.
    pub scenario_file: String,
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
    /// Integrator work counters: the core's statistics as they are (`steps`,
    /// `rejected_steps`, ..., `wall_time_s`).
    pub stats: SolverStats,
    /// Energy at the start and the end.
    pub energy: EnergySummary,
    /// Energy drift, for conservative runs only (null otherwise).
    pub energy_drift: Option<DriftSummary>,
    /// Whether the model's equations conserve T + V when no torque or damping acts:
    /// false with configuration-dependent link-1 torsion shapes, whose derivatives are
    /// neglected.
    pub energy_conserving: bool,
    /// Tracking, end-effector and actuator metrics of a controlled move; null without one.
    pub metrics: Option<crate::metrics_report::MetricsReport>,
    /// Columns of `timeseries.csv`, in order.
    pub columns: Vec<Column>,
    /// Files in this folder.
    pub files: Vec<String>,
}
