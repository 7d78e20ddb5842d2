//! Every dotted key of the scenario schema with its meaning, unit and allowed values:
//! used for `--set` path checks, the comments of the printed scenario and the docs test.

/// One key of the schema.
pub struct Key {
    /// Dotted path, e.g. `payload.mass`.
    pub path: &'static str,
    /// Meaning, unit and allowed values.
    pub doc: &'static str,
}

/// The dotted key paths a scenario may contain (section keys of every shape included).
pub const KEYS: &[Key] = &[
    Key {
        path: "preset",
        doc: "parameter set the scenario starts from: thesis (shortened, strengthened link 1, chapter 5) or thesis-original",
    },
    Key {
        path: "model.kind",
        doc: "model: rr, tt, ttel, ttfel, tftfel",
    },
    Key {
        path: "model.bending_modes",
        doc: "assumed modes per bending field, integer 0 (field off) to 6 (at most 4 with geometric_stiffening)",
    },
    Key {
        path: "model.torsion_modes",
        doc: "assumed modes per torsion field, integer 0 (field off) to 6",
    },
    Key {
        path: "model.mode_family",
        doc: "assumed mode shapes: clamped-free or clamped-loaded",
    },
    Key {
        path: "model.damping_ratio",
        doc: "structural damping ratio of every elastic coordinate (dimensionless, >= 0)",
    },
    Key {
        path: "model.link1_torsion_shapes",
        doc: "link 1's torsion shapes: fixed (at the initial configuration) or configuration-dependent (re-evaluated from theta2, derivative terms neglected, not energy-conserving; clamped-loaded only)",
    },
    Key {
        path: "model.geometric_stiffening",
        doc: "axial foreshortening of the bending links (centrifugal stiffening): true or false; adds u1_tip, u2_tip (m) to the time series",
    },
    Key {
        path: "model.links",
        doc: "number of links: 1 (link 1 alone, clamped to joint 1, payload at its tip; link2, motor2, hub.mass2, hub.inertia2 unused) or 2",
    },
    Key {
        path: "model.gravity",
        doc: "gravitational acceleration g (m/s^2, >= 0); gravity is (0, 0, -g)",
    },
    Key {
        path: "link1.length",
        doc: "length from the joint axis to the tip (m, > 0)",
    },
    Key {
        path: "link2.length",
        doc: "length from the joint axis to the tip (m, > 0)",
    },
    Key {
        path: "link1.density",
        doc: "material density rho (kg/m^3, > 0)",
    },
    Key {
        path: "link2.density",
        doc: "material density rho (kg/m^3, > 0)",
    },
    Key {
        path: "link1.youngs_modulus",
        doc: "Young's modulus E (Pa, > 0)",
    },
    Key {
        path: "link2.youngs_modulus",
        doc: "Young's modulus E (Pa, > 0)",
    },
    Key {
        path: "link1.shear_modulus",
        doc: "shear modulus G (Pa, > 0)",
    },
    Key {
        path: "link2.shear_modulus",
        doc: "shear modulus G (Pa, > 0)",
    },
    Key {
        path: "link1.section.shape",
        doc: "cross-section: tube (outer_diameter, wall), rectangle (width, height) or explicit (area, second_moment, torsion_constant, polar_moment)",
    },
    Key {
        path: "link2.section.shape",
        doc: "cross-section: tube (outer_diameter, wall), rectangle (width, height) or explicit (area, second_moment, torsion_constant, polar_moment)",
    },
    Key {
        path: "link1.section.outer_diameter",
        doc: "tube outer diameter (m, > 0)",
    },
    Key {
        path: "link2.section.outer_diameter",
        doc: "tube outer diameter (m, > 0)",
    },
    Key {
        path: "link1.section.wall",
        doc: "tube wall thickness (m, > 0 and < outer_diameter / 2)",
    },
    Key {
        path: "link2.section.wall",
        doc: "tube wall thickness (m, > 0 and < outer_diameter / 2)",
    },
    Key {
        path: "link1.section.width",
        doc: "rectangle width along the joint axis (m, > 0)",
    },
    Key {
        path: "link2.section.width",
        doc: "rectangle width along the joint axis (m, > 0)",
    },
    Key {
        path: "link1.section.height",
        doc: "rectangle height in the plane of motion (m, > 0)",
    },
    Key {
        path: "link2.section.height",
        doc: "rectangle height in the plane of motion (m, > 0)",
    },
    Key {
        path: "link1.section.area",
        doc: "explicit cross-section area A (m^2, > 0)",
    },
    Key {
        path: "link2.section.area",
        doc: "explicit cross-section area A (m^2, > 0)",
    },
    Key {
        path: "link1.section.second_moment",
        doc: "explicit second moment about the link's x axis, in-plane bending (m^4, > 0)",
    },
    Key {
        path: "link2.section.second_moment",
        doc: "explicit second moment about the link's x axis, in-plane bending (m^4, > 0)",
    },
    Key {
        path: "link1.section.torsion_constant",
        doc: "explicit Saint-Venant torsion constant J (m^4, > 0, <= polar_moment)",
    },
    Key {
        path: "link2.section.torsion_constant",
        doc: "explicit Saint-Venant torsion constant J (m^4, > 0, <= polar_moment)",
    },
    Key {
        path: "link1.section.polar_moment",
        doc: "explicit polar moment Ix + Iz (m^4, > 0)",
    },
    Key {
        path: "link2.section.polar_moment",
        doc: "explicit polar moment Ix + Iz (m^4, > 0)",
    },
    Key {
        path: "payload.mass",
        doc: "payload mass M (kg, >= 0)",
    },
    Key {
        path: "payload.offset",
        doc: "payload CG in the end-effector frame x3, y3, z3 (3 numbers, m); [0, 0, 0] = centred",
    },
    Key {
        path: "payload.inertia",
        doc: "3x3 inertia about the CG in end-effector axes (kg m^2, symmetric, positive semidefinite)",
    },
    Key {
        path: "hub.mass2",
        doc: "joint-2 housing (motor 2 body) at link 1's tip (kg, >= 0)",
    },
    Key {
        path: "hub.inertia2",
        doc: "housing inertia about the joint-2 axis (kg m^2, >= 0)",
    },
    Key {
        path: "hub.inertia2_transverse",
        doc: "housing inertia about the two axes across the joint-2 axis, through link 1's tip (kg m^2, >= 0)",
    },
    Key {
        path: "hub.inertia1",
        doc: "hub inertia at joint 1 (kg m^2, >= 0)",
    },
    Key {
        path: "motor1.gear_ratio",
        doc: "gear ratio N (dimensionless, > 0)",
    },
    Key {
        path: "motor2.gear_ratio",
        doc: "gear ratio N (dimensionless, > 0)",
    },
    Key {
        path: "motor1.rotor_inertia",
        doc: "rotor inertia Jm at the motor shaft (kg m^2, >= 0)",
    },
    Key {
        path: "motor2.rotor_inertia",
        doc: "rotor inertia Jm at the motor shaft (kg m^2, >= 0)",
    },
    Key {
        path: "motor1.torque_constant",
        doc: "torque constant Kt (N m/A, > 0)",
    },
    Key {
        path: "motor2.torque_constant",
        doc: "torque constant Kt (N m/A, > 0)",
    },
    Key {
        path: "motor1.resistance",
        doc: "armature resistance R (ohm, > 0)",
    },
    Key {
        path: "motor2.resistance",
        doc: "armature resistance R (ohm, > 0)",
    },
    Key {
        path: "motor1.back_emf",
        doc: "back-EMF constant Kb (V s/rad, >= 0)",
    },
    Key {
        path: "motor2.back_emf",
        doc: "back-EMF constant Kb (V s/rad, >= 0)",
    },
    Key {
        path: "motor1.peak_torque",
        doc: "peak torque at the motor shaft, the torque limit (N m, > 0)",
    },
    Key {
        path: "motor2.peak_torque",
        doc: "peak torque at the motor shaft, the torque limit (N m, > 0)",
    },
    Key {
        path: "motor1.continuous_torque",
        doc: "continuous torque at the motor shaft (N m, > 0, <= peak_torque)",
    },
    Key {
        path: "motor2.continuous_torque",
        doc: "continuous torque at the motor shaft (N m, > 0, <= peak_torque)",
    },
    Key {
        path: "motor1.max_voltage",
        doc: "amplifier voltage limit (V, > 0)",
    },
    Key {
        path: "motor2.max_voltage",
        doc: "amplifier voltage limit (V, > 0)",
    },
    Key {
        path: "motor1.viscous_friction",
        doc: "viscous friction at the motor shaft (N m s/rad, >= 0)",
    },
    Key {
        path: "motor2.viscous_friction",
        doc: "viscous friction at the motor shaft (N m s/rad, >= 0)",
    },
    Key {
        path: "control.actuator",
        doc: "servo (geared DC motor with voltage and torque limits) or ideal (commanded joint torque applied)",
    },
    Key {
        path: "control.kind",
        doc: "ijc, ijc-gravity, nonlinear, computed-torque, ffc, open-loop (needs torque_table), none (passive) or prescribed (every joint follows the reference exactly; tau1, tau2 are the drive torques)",
    },
    Key {
        path: "control.gains",
        doc: "pole (gains designed from control.pole) or given (control.kp, control.kv)",
    },
    Key {
        path: "control.pole",
        doc: "closed-loop double pole P of each rigid joint (rad/s, > 0)",
    },
    Key {
        path: "control.kp",
        doc: "given proportional gains, joints 1 and 2 (V/rad servo, N m/rad ideal); used with gains = \"given\"",
    },
    Key {
        path: "control.kv",
        doc: "given rate gains, joints 1 and 2 (V s/rad servo, N m s/rad ideal); used with gains = \"given\"",
    },
    Key {
        path: "control.ffc_gains",
        doc: "FFC gains for kind = \"ffc\": 2 rows of 2(n-2) numbers, flattened (command per m, rad, m/s, rad/s)",
    },
    Key {
        path: "control.sample_rate",
        doc: "digital controller, zero-order hold at this rate (Hz, >= 0); 0 = continuous",
    },
    Key {
        path: "control.torque_table",
        doc: "CSV file t,tau1,tau2 (s, N m, N m) for open-loop or none; relative to the scenario's folder; \"\" = none",
    },
    Key {
        path: "trajectory.profile",
        doc: "reference move shape: ramp, bang-bang, quintic, or spin-up (joint 1 from rest to trajectory.spin_rate in trajectory.spin_up_time, Kane-Ryan-Banerjee; joint 2 holds start_deg; goal_deg and duration unused)",
    },
    Key {
        path: "trajectory.spin_rate",
        doc: "final rate Omega of joint 1 for profile = \"spin-up\" (rad/s, > 0)",
    },
    Key {
        path: "trajectory.spin_up_time",
        doc: "spin-up time Ts for profile = \"spin-up\" (s, > 0)",
    },
    Key {
        path: "trajectory.start_deg",
        doc: "joint angles at the start of the move (2 numbers, deg)",
    },
    Key {
        path: "trajectory.goal_deg",
        doc: "joint angles at the goal (2 numbers, deg); equal to start_deg = hold the pose",
    },
    Key {
        path: "trajectory.duration",
        doc: "duration of the move (s, > 0)",
    },
    Key {
        path: "trajectory.shaper",
        doc: "input shaper convolved with the move: none, zv, zvd, zvdd or ei; the move lasts longer by the shaper's length",
    },
    Key {
        path: "trajectory.shaper_modes",
        doc: "the shaper cancels this many of the lowest lightly damped (damping ratio < 0.3) closed-loop modes at the goal pose, from the linear model (integer 1 to 6)",
    },
    Key {
        path: "trajectory.shaper_frequency_hz",
        doc: "design the shaper for this frequency instead (Hz, > 0); 0 = from the linear model",
    },
    Key {
        path: "trajectory.shaper_damping",
        doc: "damping ratio of trajectory.shaper_frequency_hz (>= 0, < 1)",
    },
    Key {
        path: "trajectory.shaper_vibration",
        doc: "tolerable vibration of the ei shaper at its design frequency (> 0, < 1, fraction of the unshaped)",
    },
    Key {
        path: "initial.flex",
        doc: "initial elastic state: static (equilibrium under gravity, joints held), undeformed, or given (initial.elastic, initial.elastic_rates); joints released at rest",
    },
    Key {
        path: "initial.joints_deg",
        doc: "initial joint angles (2 numbers, deg); default: trajectory.start_deg",
    },
    Key {
        path: "initial.elastic",
        doc: "with initial.flex = \"given\": the elastic coordinates at t = 0, order a1_*, a2_*, d1_*, d2_* of the fields on (rad, m; one mode: tip values); [] otherwise",
    },
    Key {
        path: "initial.elastic_rates",
        doc: "with initial.flex = \"given\": their rates at t = 0 (rad/s, m/s), same length and order; [] = all zero",
    },
    Key {
        path: "simulation.end_time",
        doc: "simulated time (s, > 0)",
    },
    Key {
        path: "simulation.output_dt",
        doc: "output sample interval (s, > 0, <= end_time)",
    },
    Key {
        path: "simulation.method",
        doc: "auto, bdf, esdirk34, trbdf2, radau5 (stiff) or rk, vern8, vern9 (explicit); auto races bdf, esdirk34 and rk (and adams in builds with CVODE, so auto can pick differently there; only esdirk34 and bdf on stiff runs) on the run itself (a race run that reaches the end is the run) and keeps the cheapest",
    },
    Key {
        path: "simulation.rtol",
        doc: "relative tolerance (1e-13 <= rtol < 1)",
    },
    Key {
        path: "simulation.atol",
        doc: "absolute tolerance (state units: rad, m, rad/s, m/s; > 0)",
    },
    Key {
        path: "simulation.max_step",
        doc: "largest step (s, > 0); inf = unlimited",
    },
    Key {
        path: "simulation.max_steps",
        doc: "most accepted steps before the run fails (integer >= 1)",
    },
    Key {
        path: "outputs.format",
        doc: "csv, or parquet (also writes timeseries.parquet)",
    },
    Key {
        path: "outputs.plots",
        doc: "write plots/*.png (true or false)",
    },
    Key {
        path: "outputs.svg",
        doc: "also write each plot as plots/*.svg (true or false)",
    },
    Key {
        path: "outputs.animation",
        doc: "write plots/arm.gif, the arm moving (true or false; default true for runs up to 20 s simulated, false beyond; real time up to 20 s, faster beyond)",
    },
    Key {
        path: "outputs.viewer",
        doc: "write view.html, the interactive 3-D viewer with time plots (true or false)",
    },
];

/// The documented shape of an array-valued key.
pub struct ArrayForm {
    /// Outer length.
    pub len: usize,
    /// Length of each row for arrays of rows (`payload.inertia`).
    pub rows: Option<usize>,
    /// How messages state it, e.g. `2 numbers (deg)`.
    pub text: &'static str,
}

impl ArrayForm {
    /// Whether `v` has this shape (the element types are checked separately).
    pub fn fits(&self, v: &toml::Value) -> bool {
        let Some(a) = v.as_array() else {
            return false;
        };
        a.len() == self.len
            && self
                .rows
                .is_none_or(|n| a.iter().all(|r| r.as_array().is_some_and(|r| r.len() == n)))
    }
}

/// The fixed shape of `path`, for the keys that have one.
pub fn array_form(path: &str) -> Option<ArrayForm> {
    let (len, rows, text) = match path {
        "trajectory.start_deg" | "trajectory.goal_deg" | "initial.joints_deg" => {
            (2, None, "2 numbers (deg), joints 1 and 2, e.g. [15, 15]")
        }
        "control.kp" | "control.kv" => (2, None, "2 numbers, joints 1 and 2, e.g. [40, 2]"),
        "payload.offset" => (3, None, "3 numbers (m), x3, y3, z3, e.g. [0, 0.08, 0]"),
        "payload.inertia" => (
            3,
            Some(3),
            "3 rows of 3 numbers (kg m^2), e.g. [[0.001, 0, 0], [0, 0.001, 0], [0, 0, 0.001]]",
        ),
        _ => return None,
    };
    Some(ArrayForm { len, rows, text })
}

/// The documentation of `path`, if it is a key.
pub fn doc(path: &str) -> Option<&'static str> {
    KEYS.iter().find(|k| k.path == path).map(|k| k.doc)
}

/// True when `path` is a key (leaf) or a table (prefix) of the schema.
pub fn known(path: &str) -> bool {
    KEYS.iter().any(|k| {
        k.path == path
            || (k.path.starts_with(path) && k.path.as_bytes().get(path.len()) == Some(&b'.'))
    })
}
