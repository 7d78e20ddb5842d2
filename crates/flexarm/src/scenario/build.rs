//! Checking a complete scenario and turning it into a model, a controller, simulation
//! options and an initial state. Every error is bad input (exit code 2) and reads
//! `FILE: KEY = VALUE: what is allowed (unit)`, reusing the core's `ParamError` keys.

use std::path::Path;

use flexarm_core::control::TorqueTable;
use flexarm_core::integrate::{IntegrateError, Method, SolverOptions, CVODE_MISSING};
use flexarm_core::model::arm::ArmModel;
use flexarm_core::model::spec::{ModelKind, ModelSpec};
use flexarm_core::model::torsion_table::TorsionShapes;
use flexarm_core::modes::ModeFamily;
use flexarm_core::sim::{
    initial_state, InitialError, InitialFlex, InitialState, MethodChoice, SimError, SimOptions,
};

use super::control_build::{self, Built};
use super::load::Loaded;
use super::Scenario;
use crate::error::CliError;

/// Largest number of output samples a run may request (memory guard).
pub const MAX_SAMPLES: f64 = 1e7;

/// Everything a run needs, checked: nothing has been written yet.
pub struct Resolved {
    /// The model at the initial joint angles.
    pub model: ArmModel,
    /// Simulation options.
    pub opts: SimOptions,
    /// How the elastic coordinates start.
    pub flex: InitialFlex,
    /// The initial state.
    pub init: InitialState,
    /// The torque table, if `control.torque_table` names one.
    pub table: Option<TorqueTable>,
    /// The controller.
    pub control: Built,
}

fn err(l: &Loaded, key: &str, value: impl std::fmt::Display, allowed: &str) -> CliError {
    CliError::input(format!("{}: {key} = {value}: {allowed}", l.source_of(key)))
}

fn finite2(l: &Loaded, key: &str, v: [f64; 2]) -> Result<[f64; 2], CliError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(v.map(f64::to_radians))
    } else {
        Err(err(
            l,
            key,
            format!("{v:?}"),
            "must be two finite angles (deg)",
        ))
    }
}

/// Checks the model and arm sections and builds the model at `initial.joints_deg`.
pub fn build_model(l: &Loaded) -> Result<ArmModel, CliError> {
    let s: &Scenario = &l.scenario;
    let m = &s.model;
    let kind: ModelKind = m.kind.parse().map_err(|_| {
        err(
            l,
            "model.kind",
            format!("\"{}\"", m.kind),
            &format!("allowed are {}", ModelKind::NAMES.join(", ")),
        )
    })?;
    let mode_family: ModeFamily = m.mode_family.parse().map_err(|_| {
        err(
            l,
            "model.mode_family",
            format!("\"{}\"", m.mode_family),
            &format!("allowed are {}", ModeFamily::NAMES.join(", ")),
        )
    })?;
    // A negative count cannot be a usize: it becomes one the core's check refuses, and
    // the message shows the value the file gave.
    let count = |n: i64| usize::try_from(n).unwrap_or(usize::MAX);
    let link1_torsion_shapes: TorsionShapes = m.link1_torsion_shapes.parse().map_err(|_| {
        err(
            l,
            "model.link1_torsion_shapes",
            format!("\"{}\"", m.link1_torsion_shapes),
            &format!("allowed are {}", TorsionShapes::NAMES.join(", ")),
        )
    })?;
    let spec = ModelSpec {
        kind,
        bending_modes: count(m.bending_modes),
        torsion_modes: count(m.torsion_modes),
        mode_family,
        damping_ratio: m.damping_ratio,
        link1_torsion_shapes,
        geometric_stiffening: m.geometric_stiffening,
        links: count(m.links),
    };
    spec.validate().map_err(|e| {
        let value = match e.key.as_str() {
            "model.bending_modes" => m.bending_modes.to_string(),
            "model.torsion_modes" => m.torsion_modes.to_string(),
            "model.links" => m.links.to_string(),
            _ => e.value.clone(),
        };
        err(l, &e.key, value, &e.allowed)
    })?;
    let params = s.arm().to_core(m.gravity);
    params.validate().map_err(|e| {
        let key = if e.key == "gravity" {
            "model.gravity".to_string()
        } else {
            e.key.clone()
        };
        err(l, &key, &e.value, &e.allowed)
    })?;
    finite2(l, "trajectory.start_deg", s.trajectory.start_deg)?;
    finite2(l, "trajectory.goal_deg", s.trajectory.goal_deg)?;
    let joints = finite2(l, "initial.joints_deg", s.initial.joints_deg)?;
    ArmModel::new(&params, &spec, joints).map_err(|e| {
        let why = match crate::culprit::most_deviant(l, crate::culprit::ARM, &[]) {
            Some(c) => format!(
                "{}: {} = {}: the model cannot be built with this value ({e}); allowed are \
                 values the mode shapes can resolve (the preset has {})",
                l.source_of(&c.key),
                c.key,
                crate::show::num(c.value),
                crate::show::num(c.preset)
            ),
            None => format!("{}: {e}", l.label),
        };
        CliError::input(why)
    })
}

/// Checks `[simulation]`.
pub fn sim_options(l: &Loaded) -> Result<SimOptions, CliError> {
    let s = &l.scenario.simulation;
    let method: MethodChoice = s.method.parse().map_err(|_: String| {
        let allowed = format!("allowed are {}", MethodChoice::NAMES.join(", "));
        let why = match s.method.parse::<Method>() {
            Err(e) if e.needs_cvode_feature() => format!("{CVODE_MISSING}; {allowed}"),
            _ => allowed,
        };
        err(l, "simulation.method", format!("\"{}\"", s.method), &why)
    })?;
    let opts = SimOptions {
        end_time: s.end_time,
        output_dt: s.output_dt,
        method,
        solver: SolverOptions {
            rtol: s.rtol,
            atol: s.atol,
            // `inf` in the file is the core's `None`: no limit.
            max_step: (s.max_step != f64::INFINITY).then_some(s.max_step),
            // A negative count cannot be a usize: refused by the core's check as 0.
            max_steps: usize::try_from(s.max_steps).unwrap_or(0),
            ..SolverOptions::default()
        },
    };
    opts.validate().map_err(|e| match e {
        SimError::Option {
            field,
            value,
            allowed,
        } => err(l, field, value, &allowed),
        other => CliError::input(format!("{}: simulation: {other}", l.label)),
    })?;
    let (t, dt) = (opts.end_time, opts.output_dt);
    if t / dt > MAX_SAMPLES {
        let allowed = format!(
            "gives {:.3e} samples over {t} s; at most {MAX_SAMPLES:e} are allowed",
            t / dt
        );
        return Err(err(l, "simulation.output_dt", dt, &allowed));
    }
    opts.solver.validate().map_err(|e| match e {
        IntegrateError::InvalidOption {
            field,
            value,
            allowed,
        } => {
            // The file's spellings: `inf` for no step limit, the count as given.
            let (value, allowed) = match field {
                "max_step" => (value, "must be > 0 (s), or inf for unlimited"),
                "max_steps" => (s.max_steps.to_string(), allowed),
                _ => (value, allowed),
            };
            err(l, &format!("simulation.{field}"), value, allowed)
        }
        other => CliError::input(format!("{}: simulation: {other}", l.label)),
    })?;
    Ok(opts)
}

/// Reads and parses a torque table file (bad input names the key, the file and the line).
pub fn read_table(l: &Loaded, path: &Path) -> Result<TorqueTable, CliError> {
    let head = format!(
        "{}: control.torque_table = \"{}\"",
        l.source_of("control.torque_table"),
        path.display()
    );
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::input(format!("{head}: cannot read: {e}")))?;
    TorqueTable::parse(&text).map_err(|e| {
        if e.line == 0 {
            CliError::input(format!("{head}: {e}"))
        } else {
            CliError::input(format!("{head}, line {}: {}", e.line, e.message))
        }
    })
}

/// An initial state that cannot be made: a static equilibrium beyond the model's
/// small-deflection range is bad input (exit 2: the input makes the model meaningless),
/// an unconverged one a numerical failure (exit 1, nothing computed yet); both name the
/// key most likely responsible and its value.
fn initial_error(l: &Loaded, e: &InitialError) -> CliError {
    let flex = &l.scenario.initial.flex;
    let Some(key) = e.likely_key() else {
        return CliError::input(format!("{}: initial.flex = \"{flex}\": {e}", l.label));
    };
    let value = crate::culprit::value_of(l, key).unwrap_or_default();
    match e {
        InitialError::BeyondSmallDeflection { .. } => CliError::input(format!(
            "{}: {key} = {value}: too soft for this arm: {e} (see docs/model.md); \
             allowed are values that keep the static deflection within the bound: raise \
             {key}, lower payload.mass, or start from initial.flex = \"undeformed\"",
            l.source_of(key)
        )),
        _ => CliError::failure(format!(
            "{}: initial.flex = \"{flex}\": {e}; likely key: {key} = {value}; nothing written",
            l.label
        )),
    }
}

/// `initial.flex` with, for `given`, `initial.elastic` and `initial.elastic_rates`
/// checked against the model's elastic coordinates (count, order, finiteness).
fn initial_flex(l: &Loaded, model: &ArmModel) -> Result<InitialFlex, CliError> {
    let i = &l.scenario.initial;
    let given = i.flex == InitialFlex::GIVEN;
    if !given {
        for (key, v) in [
            ("initial.elastic", &i.elastic),
            ("initial.elastic_rates", &i.elastic_rates),
        ] {
            if !v.is_empty() {
                let allowed = format!(
                    "used only with initial.flex = \"given\" (initial.flex is \"{}\"): \
                     give initial.flex = \"given\" or leave {key} empty ([])",
                    i.flex
                );
                return Err(err(l, key, format!("{v:?}"), &allowed));
            }
        }
        return i.flex.parse().map_err(|_| {
            let mut names = InitialFlex::NAMES.to_vec();
            names.push(InitialFlex::GIVEN);
            err(
                l,
                "initial.flex",
                format!("\"{}\"", i.flex),
                &format!("allowed are {}", names.join(", ")),
            )
        });
    }
    let names = &model.coordinate_names()[2..];
    let order = if names.is_empty() {
        "none: this model has no elastic coordinates".to_string()
    } else {
        names.join(", ")
    };
    for (key, v, may_be_empty) in [
        ("initial.elastic", &i.elastic, false),
        ("initial.elastic_rates", &i.elastic_rates, true),
    ] {
        if v.len() != names.len() && !(may_be_empty && v.is_empty()) {
            let allowed = format!(
                "must be {} numbers{}, one per elastic coordinate of model.kind = \"{}\" in \
                 the order {order} (a: twist in rad, d: deflection in m{})",
                names.len(),
                if may_be_empty {
                    " (or [] for all zero)"
                } else {
                    ""
                },
                l.scenario.model.kind,
                if may_be_empty { ", per s" } else { "" }
            );
            return Err(err(l, key, format!("{v:?}"), &allowed));
        }
        if v.iter().any(|x| !x.is_finite()) {
            return Err(err(
                l,
                key,
                format!("{v:?}"),
                &format!("every value must be finite (order {order})"),
            ));
        }
    }
    Ok(InitialFlex::Given {
        elastic: i.elastic.clone(),
        rates: i.elastic_rates.clone(),
    })
}

/// Checks a complete scenario and builds everything a run needs.
pub fn build(l: &Loaded) -> Result<Resolved, CliError> {
    let s = &l.scenario;
    let model = build_model(l)?;
    let mut opts = sim_options(l)?;
    let flex = initial_flex(l, &model)?;
    let table = if s.control.torque_table.is_empty() {
        None
    } else {
        Some(read_table(l, Path::new(&s.control.torque_table))?)
    };
    if s.control.kind == "ffc" && model.dof() == 2 {
        return Err(err(
            l,
            "control.kind",
            "\"ffc\"",
            &format!(
                "does not apply to model.kind = \"{}\": FFC feeds back the elastic \
                 coordinates and this model has none (allowed for tt, ttel, ttfel, tftfel)",
                s.model.kind
            ),
        ));
    }
    let control =
        control_build::build(&s.control, &s.trajectory, &model, table.as_ref(), &l.label)?;
    if let Some(period) = control.sample_period {
        opts.solver.max_step = Some(opts.solver.max_step.map_or(period, |h| h.min(period)));
    }
    let init = initial_state(&model, &flex, [0.0; 2]).map_err(|e| initial_error(l, &e))?;
    Ok(Resolved {
        model,
        opts,
        flex,
        init,
        table,
        control,
    })
}
