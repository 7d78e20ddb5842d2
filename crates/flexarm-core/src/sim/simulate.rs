//! [`simulate`]: dynamics, controller, integrator and observer composed.

use std::fmt;
use std::ops::ControlFlow;
use std::str::FromStr;
use std::sync::Arc;

use super::arm_system::{drive_state, run_kernel, ArmSystem};
use super::auto::{auto_method_probe_into, ProbeSink};
use super::initial::InitialState;
use super::sample::Sample;
use crate::control::ActuatorState;
use crate::control::Controller;
use crate::integrate::{
    integrate_with, IntegrateError, Method, ProbeResult, RunReport, SolverOptions, SolverStats,
    Status,
};
use crate::model::arm::ArmModel;
use crate::model::dynamics::{Dynamics, Workspace};
use crate::model::Kernel;

/// A method by name, or `auto` (chosen by a probe of the run's first steps, see
/// [`auto_method_probe`](super::auto_method_probe)).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MethodChoice {
    /// Pick by probing the candidates on the run's first steps.
    Auto,
    /// This method.
    Fixed(Method),
}

impl MethodChoice {
    /// `auto` and the names of [`Method::NAMES`].
    pub const NAMES: [&'static str; Method::NAMES.len() + 1] = {
        let mut names = ["auto"; Method::NAMES.len() + 1];
        let mut i = 0;
        while i < Method::NAMES.len() {
            names[i + 1] = Method::NAMES[i];
            i += 1;
        }
        names
    };

    /// The choice's name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Auto => Self::NAMES[0],
            Self::Fixed(m) => m.name(),
        }
    }
}

#[cfg(feature = "serde")]
crate::names::serde_by_name!(MethodChoice, &MethodChoice::NAMES);

impl FromStr for MethodChoice {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        if s.eq_ignore_ascii_case("auto") {
            return Ok(Self::Auto);
        }
        s.parse::<Method>().map(Self::Fixed).map_err(|e| {
            let why = if e.needs_cvode_feature() {
                format!(
                    "method '{s}' is not available: {}",
                    crate::integrate::CVODE_MISSING
                )
            } else {
                format!("unknown method '{s}'")
            };
            format!("{why}: allowed are {}", MethodChoice::NAMES.join(", "))
        })
    }
}

/// What to simulate and how finely.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct SimOptions {
    /// End time (s), > 0.
    pub end_time: f64,
    /// Output sample interval (s), > 0 and <= end_time.
    pub output_dt: f64,
    /// Integration method.
    pub method: MethodChoice,
    /// Tolerances and step limits.
    pub solver: SolverOptions,
}

impl Default for SimOptions {
    fn default() -> Self {
        Self {
            end_time: 2.0,
            output_dt: 0.002,
            method: MethodChoice::Auto,
            solver: SolverOptions::default(),
        }
    }
}

/// Energy bookkeeping of a run (J).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnergyDrift {
    /// Total energy at t = 0.
    pub initial: f64,
    /// Total energy at the last sample.
    pub last: f64,
    /// `max |E(t) - E(0)| / scale`, scale = max(|E(0)|, largest kinetic energy of the run, 1e-12 J).
    pub max_relative_deviation: f64,
}

/// The outcome of a run: samples up to where it got, and how the solver fared.
#[derive(Clone, Debug)]
pub struct SimResult {
    /// Method actually used.
    pub method: Method,
    /// One row per output time reached.
    pub samples: Vec<Sample>,
    /// The full state [q, qdot] at each sample.
    pub states: Vec<Vec<f64>>,
    /// Solver statistics.
    pub stats: SolverStats,
    /// Complete, or failed (time and reason) with the samples computed so far.
    pub status: Status,
    /// Energy drift over the samples.
    pub energy: EnergyDrift,
    /// Whether the right-hand side and the Jacobian ran as compiled code
    /// ([`run_kernel`](super::run_kernel)); false means the generic code, with the same results.
    pub compiled: bool,
}

/// Bad simulation options.
#[derive(Clone, Debug, PartialEq)]
pub enum SimError {
    /// An option out of range: field, value, what is allowed.
    Option {
        field: &'static str,
        value: f64,
        allowed: String,
    },
    /// Rejected by the integrator.
    Integrate(IntegrateError),
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Option {
                field,
                value,
                allowed,
            } => write!(f, "{field} = {value}: {allowed}"),
            Self::Integrate(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for SimError {}

impl SimOptions {
    /// Checks end time and output step (the solver options are checked by the integrator).
    pub fn validate(&self) -> Result<(), SimError> {
        if !(self.end_time.is_finite() && self.end_time > 0.0) {
            return Err(SimError::Option {
                field: "simulation.end_time",
                value: self.end_time,
                allowed: "must be finite and > 0 (s)".into(),
            });
        }
        if !(self.output_dt.is_finite() && self.output_dt > 0.0 && self.output_dt <= self.end_time)
        {
            return Err(SimError::Option {
                field: "simulation.output_dt",
                value: self.output_dt,
                allowed: format!(
                    "must be > 0 and <= simulation.end_time ({} s)",
                    self.end_time
                ),
            });
        }
        Ok(())
    }

    /// Output times 0, dt, 2 dt, ... and the end time itself.
    pub fn output_times(&self) -> Vec<f64> {
        let k = (self.end_time / self.output_dt * (1.0 + 1e-12)).floor() as usize;
        let mut t: Vec<f64> = (0..=k).map(|i| i as f64 * self.output_dt).collect();
        if self.end_time - t[k] > 1e-9 * self.output_dt {
            t.push(self.end_time);
        } else {
            t[k] = self.end_time;
        }
        t
    }
}

/// Simulates `model` driven by `controller` from `init`.
pub fn simulate<C: Controller + ?Sized>(
    model: &ArmModel,
    controller: &C,
    init: &InitialState,
    opts: &SimOptions,
) -> Result<SimResult, SimError> {
    opts.validate()?;
    let d = &model.dynamics;
    let t_out = opts.output_times();
    let kernel = run_kernel(model);
    let mut rec = Recorder::new(d, controller, t_out.len(), kernel.clone());
    let (method, probe_time, kept) = match opts.method {
        MethodChoice::Fixed(m) => (m, 0.0, None),
        MethodChoice::Auto => {
            let (m, time, _) =
                auto_method_probe_into(model, controller, init, &t_out, &opts.solver, &mut rec);
            // a chosen candidate whose probe completed the run was the run itself
            let kept = rec.kept.take().filter(|k| k.0 == m);
            (m, time, kept)
        }
    };
    controller.reset(); // the probe must leave no held command behind
    let system = ArmSystem::new(d, controller)
        .with_link1_torsion(model.link1_torsion.as_ref())
        .with_kernel(kernel);
    let report = match kept {
        Some((_, stats, out)) => {
            rec.out = out;
            RunReport {
                samples: rec.out.samples.len(),
                stats: SolverStats {
                    wall_time_s: 0.0,
                    ..stats
                },
                status: Status::Complete,
            }
        }
        None => {
            rec.clear();
            let x0: Vec<f64> = init.q.iter().chain(&init.qd).copied().collect();
            integrate_with(&system, method, &x0, &t_out, &opts.solver, |t, x| {
                rec.sample(t, x)
            })
            .map_err(SimError::Integrate)?
        }
    };
    let Recorded {
        samples,
        states,
        max_kinetic,
    } = rec.out;
    let mut stats = report.stats;
    stats.wall_time_s += probe_time;
    let energy = energy_drift(&samples, max_kinetic);
    let status = match report.status {
        Status::Failed { time, reason } => match system.last_failure() {
            Some((at, why)) => Status::Failed {
                time,
                reason: format!(
                    "{reason} (the equations of motion failed at t = {at:.6} s: {why})"
                ),
            },
            None => Status::Failed { time, reason },
        },
        other => other,
    };
    Ok(SimResult {
        method,
        samples,
        states,
        stats,
        status,
        energy,
        compiled: system.is_compiled(),
    })
}

/// What the observer has recorded of one run.
#[derive(Default)]
struct Recorded {
    samples: Vec<Sample>,
    states: Vec<Vec<f64>>,
    /// Largest kinetic energy (J) over the samples.
    max_kinetic: f64,
}

/// The observer of a run: turns each output state into a [`Sample`]. As `auto`'s probe sink
/// it keeps the output of a probe run that completed (method, statistics, output).
struct Recorder<'a, C: Controller + ?Sized> {
    d: &'a Dynamics,
    controller: &'a C,
    ws: Workspace,
    scratch: [Vec<f64>; 3],
    capacity: usize,
    out: Recorded,
    kept: Option<(Method, SolverStats, Recorded)>,
}

impl<'a, C: Controller + ?Sized> Recorder<'a, C> {
    /// The observer of a run of `d`; with the run's kernel, its energies come from the
    /// compiled terms (the generic code's bits).
    fn new(
        d: &'a Dynamics,
        controller: &'a C,
        capacity: usize,
        kernel: Option<Arc<Kernel>>,
    ) -> Self {
        let n = d.dof();
        let mut ws = d.workspace();
        if let Some(k) = kernel {
            // A kernel of another model is not used (the generic code serves).
            let _ = d.attach_kernel(&mut ws, k);
        }
        Self {
            d,
            controller,
            ws,
            scratch: [vec![0.0; n], vec![0.0; n], vec![0.0; n]],
            capacity,
            out: Recorded::default(),
            kept: None,
        }
    }

    fn clear(&mut self) {
        self.out.samples.clear();
        self.out.states.clear();
        self.out.max_kinetic = 0.0;
    }

    fn sample(&mut self, t: f64, x: &[f64]) -> ControlFlow<()> {
        let (d, controller) = (self.d, self.controller);
        let n = d.dof();
        let (q, qd) = x.split_at(n);
        let [qs, qds, qdd] = &mut self.scratch;
        let ws = &mut self.ws;
        // A kinematic drive's torque is what the dynamics needs along the reference.
        let tau = match controller.prescribed(t) {
            Some(r) => {
                let accel = drive_state(d, &r, q, qd, qs, qds);
                d.forward_driven(qs, qds, [0.0; 2], accel, ws, qdd)
                    .unwrap_or([f64::NAN; 2])
            }
            None => controller.torques(t, q, qd),
        };
        let o = d.observe(q);
        let energy = d.energy(q, qd, ws);
        self.out.max_kinetic = self.out.max_kinetic.max(energy.kinetic);
        let (r_angle, r_rate) = controller
            .reference_at(t)
            .map_or(([f64::NAN; 2], [f64::NAN; 2]), |r| (r.angle, r.rate));
        let drives = controller.drives(t, q, qd);
        let per_joint =
            |f: fn(&ActuatorState) -> f64| drives.map_or([f64::NAN; 2], |a| [f(&a[0]), f(&a[1])]);
        let saturated = drives.map_or([false; 2], |a| [a[0].saturated, a[1].saturated]);
        if self.out.samples.capacity() == 0 {
            self.out.samples.reserve(self.capacity);
            self.out.states.reserve(self.capacity);
        }
        self.out.samples.push(Sample {
            t,
            theta: [q[0], q[1]],
            dtheta: [qd[0], qd[1]],
            w_tip: o.tip_deflection,
            eta_tip: o.tip_twist,
            ee: o.end_effector.into(),
            ee_dev: o.deviation(),
            tau,
            energy: energy.total(),
            u_tip: [0, 1].map(|l| d.geometry.tip_foreshortening(l, q)),
            theta_ref: r_angle,
            dtheta_ref: r_rate,
            voltage: per_joint(|a| a.voltage),
            motor_torque: per_joint(|a| a.motor_torque),
            saturated,
        });
        self.out.states.push(x.to_vec());
        ControlFlow::Continue(())
    }
}

impl<C: Controller + ?Sized> ProbeSink for Recorder<'_, C> {
    fn sample(&mut self, t: f64, x: &[f64]) -> ControlFlow<()> {
        Recorder::sample(self, t, x)
    }
    fn finished(&mut self, result: &ProbeResult) {
        match &result.run_stats {
            Some(stats) => {
                let out = std::mem::take(&mut self.out);
                self.kept = Some((result.method, stats.clone(), out));
            }
            None => self.clear(),
        }
    }
}

/// Drift of the sampled total energy, relative to the larger of |E(0)| and the largest
/// kinetic energy of the run (`max_kinetic`, J).
fn energy_drift(samples: &[Sample], max_kinetic: f64) -> EnergyDrift {
    let e0 = samples.first().map_or(0.0, |s| s.energy);
    let scale = e0.abs().max(1e-12).max(max_kinetic);
    let dev = samples
        .iter()
        .fold(0.0_f64, |a, s| a.max((s.energy - e0).abs()));
    EnergyDrift {
        initial: e0,
        last: samples.last().map_or(e0, |s| s.energy),
        max_relative_deviation: dev / scale,
    }
}
