//! The run half of the scenario schema: controller, reference move, initial state,
//! integration and outputs. Defaults quoted are those of the built-in default scenario.
//!
//! TOML has no null, so optional settings have an explicit "off" value:
//! `control.sample_rate = 0` (continuous), `control.torque_table = ""` (none),
//! `simulation.max_step = inf` (unlimited), `control.gains = "pole"` (kp, kv unused).

use serde::{Deserialize, Serialize};

/// `[control]`: what drives the joints.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ControlSection {
    /// `control.actuator`: servo (geared DC motor with voltage and torque limits) or ideal
    /// (the commanded joint torque is applied). Default `servo`.
    pub actuator: String,
    /// `control.kind`: ijc, ijc-gravity, nonlinear, computed-torque, ffc, open-loop
    /// (needs `torque_table`), none (passive; applies `torque_table` if one is given) or
    /// prescribed (every joint follows the reference exactly). Default `ijc`.
    pub kind: String,
    /// `control.gains`: pole (designed from `pole`) or given (`kp`, `kv`). Default `pole`.
    pub gains: String,
    /// `control.pole`: closed-loop double pole P of each rigid joint (rad/s, > 0). Default 100.
    pub pole: f64,
    /// `control.kp`: given proportional gains of joints 1, 2 (V/rad servo, N m/rad ideal);
    /// used only with `gains = "given"`. Default [0, 0].
    pub kp: [f64; 2],
    /// `control.kv`: given rate gains (V s/rad servo, N m s/rad ideal); used only with
    /// `gains = "given"`. Default [0, 0].
    pub kv: [f64; 2],
    /// `control.ffc_gains`: FFC gains, 2 rows of 2(n-2) numbers flattened, row 1 then row 2,
    /// each the elastic coordinates then their rates; only for `kind = "ffc"`. Default [].
    pub ffc_gains: Vec<f64>,
    /// `control.sample_rate`: digital controller with zero-order hold at this rate (Hz,
    /// >= 0); 0 = continuous. Default 0.
    pub sample_rate: f64,
    /// `control.torque_table`: CSV file `t,tau1,tau2` (s, N m, N m), linear between rows,
    /// zero outside; a relative path is relative to the scenario file's folder; "" = none.
    /// Default "".
    pub torque_table: String,
}

/// `[trajectory]`: the reference move (rest to rest; start = goal holds a pose).
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TrajectorySection {
    /// `trajectory.profile`: ramp, bang-bang, quintic or spin-up. Default `ramp`.
    pub profile: String,
    /// `trajectory.start_deg`: joint angles at the start (deg). Default [15, 15].
    pub start_deg: [f64; 2],
    /// `trajectory.goal_deg`: joint angles at the goal (deg). Default [45, 45].
    pub goal_deg: [f64; 2],
    /// `trajectory.duration`: duration of the move (s, > 0). Default 1.
    pub duration: f64,
    /// `trajectory.shaper`: none, zv, zvd, zvdd or ei (input shaping). Default `none`.
    pub shaper: String,
    /// `trajectory.shaper_modes`: how many of the lowest lightly damped closed-loop modes
    /// at the goal the shaper cancels (integer 1 to 6). Default 1.
    pub shaper_modes: i64,
    /// `trajectory.shaper_frequency_hz`: design frequency (Hz, > 0), or 0 to take the
    /// modes from the linear model. Default 0.
    pub shaper_frequency_hz: f64,
    /// `trajectory.shaper_damping`: damping ratio of the given frequency (0 <= z < 1).
    /// Default 0.
    pub shaper_damping: f64,
    /// `trajectory.shaper_vibration`: EI's tolerable vibration (0 < V < 1). Default 0.05.
    pub shaper_vibration: f64,
    /// `trajectory.spin_rate`: final rate Omega of joint 1 for `profile = "spin-up"`
    /// (rad/s, > 0). Default 4.
    pub spin_rate: f64,
    /// `trajectory.spin_up_time`: spin-up time Ts for `profile = "spin-up"` (s, > 0).
    /// Default 15.
    pub spin_up_time: f64,
}

/// `[initial]`: the state at t = 0 (the arm is released at rest).
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct InitialSection {
    /// `initial.flex`: static (equilibrium under gravity, joints held), undeformed, or
    /// given (the values `initial.elastic` and rates `initial.elastic_rates`).
    /// Default `static`.
    pub flex: String,
    /// `initial.joints_deg`: initial joint angles (deg). Default: `trajectory.start_deg`.
    pub joints_deg: [f64; 2],
    /// `initial.elastic`: with `flex = "given"`, the elastic coordinates at t = 0 in the
    /// order a1_*, a2_*, d1_*, d2_* of the fields that are on (rad for twists, m for
    /// deflections; one mode per field: the tip values). Default empty.
    #[serde(default)]
    pub elastic: Vec<f64>,
    /// `initial.elastic_rates`: their rates at t = 0 (rad/s, m/s), same length and order;
    /// empty for all zero. Default empty.
    #[serde(default)]
    pub elastic_rates: Vec<f64>,
}

/// `[simulation]`: time span and integrator.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SimulationSection {
    /// `simulation.end_time` (s, > 0). Default 4.
    pub end_time: f64,
    /// `simulation.output_dt`: output sample interval (s, > 0, <= end_time). Default 0.002.
    pub output_dt: f64,
    /// `simulation.method`: auto, bdf, esdirk34, trbdf2, radau5 (stiff) or rk, vern8, vern9
    /// (explicit); auto races bdf, esdirk34 and rk (and adams in builds with CVODE, so auto
    /// can pick differently there; only esdirk34 and bdf on stiff runs) on the run itself
    /// (a race run that reaches the end is the run) and keeps the cheapest.
    /// Default `auto`.
    pub method: String,
    /// `simulation.rtol`: relative tolerance (1e-13 <= rtol < 1). Default 1e-6.
    pub rtol: f64,
    /// `simulation.atol`: absolute tolerance (state units, > 0). Default 1e-8.
    pub atol: f64,
    /// `simulation.max_step`: largest step (s, > 0); inf = unlimited. Default inf.
    pub max_step: f64,
    /// `simulation.max_steps`: most accepted steps before the run fails (>= 1). Default 100000.
    pub max_steps: i64,
}

/// `[outputs]`: what is written besides `timeseries.csv`, `summary.json`, `scenario.toml`.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OutputsSection {
    /// `outputs.format`: csv, or parquet (also writes `timeseries.parquet`). Default `csv`.
    pub format: String,
    /// `outputs.plots`: write `plots/*.png`. Default true.
    pub plots: bool,
    /// `outputs.svg`: also write each plot as `plots/*.svg` (needs `outputs.plots`). Default false.
    pub svg: bool,
    /// `outputs.animation`: write `plots/arm.gif`, the arm moving (real time for runs up
    /// to 20 s simulated, faster beyond). Default: true for runs up to 20 s simulated
    /// ([`super::ANIMATION_DEFAULT_MAX_S`]), false beyond.
    pub animation: bool,
    /// `outputs.viewer`: write `view.html`, the interactive 3-D viewer with time plots.
    /// Default true.
    pub viewer: bool,
}
