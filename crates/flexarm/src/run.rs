//! `flexarm run`: simulate one arm and write `timeseries.csv` and `summary.json`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};

use flexarm_core::integrate::Status;
use flexarm_core::model::ArmModel;
use flexarm_core::modes::ModeFamily;
use flexarm_core::sim::{simulate, InitialFlex, MethodChoice, Sample, SimResult};

use crate::error::CliError;
use crate::metrics_report::metrics;
use crate::output::{write_synced, OutputFolder};
use crate::plots_out::{write_plots, PLOTS};
use crate::progress::Progress;
use crate::run_summary::*;
use crate::scenario::{self, Loaded, Resolved};

/// Name of the time-series file in the output folder.
pub const TIMESERIES: &str = "timeseries.csv";
/// Name of the summary file in the output folder.
pub const SUMMARY: &str = "summary.json";
/// Name of the resolved scenario in the output folder.
pub const SCENARIO: &str = "scenario.toml";
/// Name of the Parquet time series (with `outputs.format = "parquet"`).
pub const PARQUET: &str = "timeseries.parquet";

/// What a run folder holds, borrowed from an in-memory run ([`Outcome`] or a front end's
/// copy of its parts).
pub struct RunParts<'a> {
    /// The scenario as read (its `[outputs]`, and the inputs that must not lie in `out`).
    pub loaded: &'a Loaded,
    /// The resolved scenario as commented TOML (`scenario.toml`).
    pub text: &'a str,
    /// The model it ran (for the animation and the viewer).
    pub model: &'a ArmModel,
    /// Samples and states.
    pub result: &'a SimResult,
    /// `summary.json`.
    pub summary: &'a RunSummary,
}

impl<'a> RunParts<'a> {
    /// The parts of an in-memory run.
    pub fn of(o: &'a Outcome) -> Self {
        Self {
            loaded: &o.prepared.loaded,
            text: &o.prepared.text,
            model: &o.prepared.resolved.model,
            result: &o.result,
            summary: &o.summary,
        }
    }
}

/// Writes every file of the run folder of `p` into the staging folder of `folder`.
///
/// The data files, the plots and the animation are independent, so they are written
/// side by side: the data files (whose writes wait for the disk) on a thread of their
/// own, the plots and the animation on rayon's threads, which then never wait for the
/// disk; the animation, the longest, starts at once instead of after the plots. Every
/// file is complete before this returns; the folder is committed only afterwards by
/// the caller. When several fail, the error reported is the first in the order of the
/// files (data, plots, animation and viewer).
fn fill_folder(folder: &OutputFolder, p: &RunParts) -> Result<(), CliError> {
    let (outputs, samples) = (&p.loaded.scenario.outputs, &p.result.samples);
    let dir = folder.staging();
    let data = || -> Result<(), CliError> {
        let json = serde_json::to_string_pretty(p.summary)
            .map_err(|e| CliError::failure(format!("summary.json: {e}")))?;
        let columns = columns_of(p.model);
        write_synced(
            dir,
            TIMESERIES,
            timeseries_csv_of(samples, &columns).as_bytes(),
        )?;
        write_synced(dir, SCENARIO, p.text.as_bytes())?;
        if outputs.format == "parquet" {
            let bytes = crate::parquet_out::timeseries_parquet(samples, &columns)?;
            write_synced(dir, PARQUET, &bytes)?;
        }
        write_synced(dir, SUMMARY, (json + "\n").as_bytes())
    };
    let plots = || {
        if outputs.plots {
            write_plots(dir, samples, outputs.svg, p.model.spec.links)
        } else {
            Ok(())
        }
    };
    let visuals = || crate::visuals::write_run_visuals(dir, outputs, p.model, p.result);
    std::thread::scope(|scope| {
        let data = scope.spawn(data);
        let (plots, visuals) = rayon::join(plots, visuals);
        let data = data
            .join()
            .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        data.and(plots).and(visuals)
    })
}

/// Writes the run folder of an in-memory run at `out` (replaced only when complete),
/// exactly as `flexarm run --out out` writes it, and returns the folder.
///
/// A bad `out` (or an input of the run inside it) is bad input (exit code 2, nothing
/// written); a failed write, exit code 1.
pub fn write_folder(p: &RunParts, out: &Path) -> Result<PathBuf, CliError> {
    refuse_inputs_inside(p.loaded, out)?;
    let folder = OutputFolder::prepare(out)?;
    fill_folder(&folder, p)?;
    let target = folder.target().to_path_buf();
    folder.commit()?;
    Ok(target)
}

/// Name of a mode family as the CLI spells it.
pub fn family_name(f: ModeFamily) -> &'static str {
    match f {
        ModeFamily::ClampedFree => "clamped-free",
        ModeFamily::ClampedLoaded => "clamped-loaded",
    }
}

/// The time-series columns a run of `model` writes: the standard ones, `u1_tip`, `u2_tip`
/// with geometric stiffening, none of link 2 and joint 2 for a one-link arm.
pub fn columns_of(model: &ArmModel) -> Vec<&'static str> {
    Sample::columns_for(model.spec.geometric_stiffening, model.spec.links)
}

/// The time series as CSV: header, then one row per sample in shortest round-trip form.
pub fn timeseries_csv(samples: &[Sample]) -> String {
    timeseries_csv_of(samples, &Sample::COLUMNS)
}

/// [`timeseries_csv`] with the given columns (of [`Sample::columns_for`]).
pub fn timeseries_csv_of(samples: &[Sample], columns: &[&str]) -> String {
    let mut s = String::with_capacity(32 * 16 * (samples.len() + 1));
    s += &columns.join(",");
    s.push('\n');
    let mut values = Vec::with_capacity(columns.len());
    for row in samples {
        row.values_of(columns, &mut values);
        for (i, v) in values.iter().enumerate() {
            if i > 0 {
                s.push(',');
            }
            let _ = write!(s, "{v:e}");
        }
        s.push('\n');
    }
    s
}

fn summary(p: &Resolved, l: &Loaded, hash: &str, files: Vec<String>, r: &SimResult) -> RunSummary {
    let sc = &l.scenario;
    let m = &p.model;
    let energy_conserving = m.link1_torsion.is_none();
    // Only a passive run conserves energy (a spin-up has no move but a drive doing work).
    let conservative = energy_conserving
        && p.table.is_none()
        && p.control.reference.is_none()
        && sc.control.kind == "none"
        && m.spec.damping_ratio == 0.0;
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
        preset: sc.preset.clone(),
        scenario_sha256: hash.to_string(),
        scenario_file: l.label.clone(),
        model: ModelSummary {
            kind: m.spec.kind.name().to_string(),
            bending_modes: m.spec.bending_modes,
            torsion_modes: m.spec.torsion_modes,
            mode_family: family_name(m.spec.mode_family).into(),
            damping_ratio: m.spec.damping_ratio,
            links: m.spec.links,
            geometric_stiffening: m.spec.geometric_stiffening,
            link1_torsion_shapes: m.spec.link1_torsion_shapes.name().into(),
            dof: m.dof(),
            coordinates: m.coordinate_names(),
        },
        payload: PayloadSummary {
            mass_kg: m.params.payload.mass,
            offset_m: m.params.payload.offset,
            centred: m.params.payload.offset == [0.0; 3],
        },
        initial: InitialSummary {
            flex: sc.initial.flex.clone(),
            theta1_deg: sc.initial.joints_deg[0],
            theta2_deg: sc.initial.joints_deg[1],
            joint_rates_rad_s: [p.init.qd[0], p.init.qd[1]],
            static_residual: p.init.residual,
            static_newton_iterations: matches!(p.flex, InitialFlex::Static)
                .then_some(p.init.iterations),
            q0: p.init.q.clone(),
        },
        controller: ControllerSummary {
            kind: p.control.controller.name().into(),
            torque_table: p.table.as_ref().map(|_| sc.control.torque_table.clone()),
            actuator: p
                .control
                .reference
                .as_ref()
                .map(|_| sc.control.actuator.clone()),
            pole_rad_s: (p.control.reference.is_some() && sc.control.gains == "pole")
                .then_some(sc.control.pole),
            kp: p.control.gains.map(|g| g.kp),
            kv: p.control.gains.map(|g| g.kv),
            sample_period_s: p.control.sample_period,
            reference: p.control.reference.as_ref().map(|mv| MoveSummary {
                profile: mv.profile.to_string(),
                start_deg: deg(mv.start),
                goal_deg: deg(mv.goal),
                duration_s: mv.duration,
            }),
            shaper: p.control.shaper.clone(),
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
        stats: r.stats.clone(),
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
        energy_conserving,
        columns: columns_of(&p.model)
            .iter()
            .map(|n| Column {
                name: (*n).into(),
                unit: Sample::unit(n).into(),
            })
            .collect(),
        metrics: p
            .control
            .reference
            .as_ref()
            .and_then(|mv| metrics(&r.samples, mv)),
        files,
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
                "  energy E(0) = {:.6} J, E(end) = {:.6} J (not conservative: {})",
                s.energy.initial_j,
                s.energy.final_j,
                if s.energy_conserving {
                    "torques or damping"
                } else {
                    "configuration-dependent link-1 torsion shapes, torques or damping"
                }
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

/// How `flexarm run` was asked to run (beyond the scenario).
pub struct RunRequest<'a> {
    /// The scenario file; `None` for the built-in default.
    pub file: Option<&'a Path>,
    /// `--set KEY=VALUE`, in order.
    pub sets: &'a [String],
    /// Output folder.
    pub out: PathBuf,
    /// `--quiet`.
    pub quiet: bool,
}

/// Lowercase hex SHA-256 of `text`.
pub fn sha256_hex(text: &str) -> String {
    Sha256::digest(text.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// A checked scenario, ready to simulate.
pub struct Prepared {
    /// The scenario as read.
    pub loaded: Loaded,
    /// Its model, controller and options.
    pub resolved: Resolved,
    /// The resolved scenario as commented TOML (`scenario.toml`).
    pub text: String,
    /// SHA-256 of `text`.
    pub hash: String,
}

/// A simulated scenario, before anything is written.
pub struct Outcome {
    /// The scenario, model and options it ran.
    pub prepared: Prepared,
    /// The samples, statistics and status.
    pub result: SimResult,
    /// What `summary.json` holds.
    pub summary: RunSummary,
}

/// Files a run of `l` writes, in the order `summary.json` lists them.
fn output_files(l: &Loaded) -> Vec<String> {
    let mut files: Vec<String> = vec![TIMESERIES.into(), SUMMARY.into(), SCENARIO.into()];
    if l.scenario.outputs.format == "parquet" {
        files.push(PARQUET.into());
    }
    if l.scenario.outputs.plots {
        files.extend(PLOTS.iter().map(|s| s.to_string()));
        if l.scenario.outputs.svg {
            files.extend(PLOTS.iter().map(|s| s.replace(".png", ".svg")));
        }
    }
    files.extend(crate::visuals::files(&l.scenario.outputs));
    files
}

/// Checks and builds a loaded scenario; every error here is bad input (exit code 2).
pub fn prepare(loaded: Loaded) -> Result<Prepared, CliError> {
    let resolved = scenario::build(&loaded)?;
    let format = loaded.scenario.outputs.format.as_str();
    if !matches!(format, "csv" | "parquet") {
        return Err(CliError::input(format!(
            "{}: outputs.format = \"{format}\": allowed are csv, parquet",
            loaded.source_of("outputs.format")
        )));
    }
    let text = scenario::commented(
        &loaded.scenario,
        &format!(
            "Resolved flexarm scenario (flexarm {}): every key spelled out.\n\
             `flexarm run scenario.toml` reproduces this run bit for bit.",
            env!("CARGO_PKG_VERSION")
        ),
    );
    let hash = sha256_hex(&text);
    Ok(Prepared {
        loaded,
        resolved,
        text,
        hash,
    })
}

impl Prepared {
    /// Simulates in memory (nothing is written). A failed simulation is not an error:
    /// it comes back with `summary.status = "failed"` and the samples computed until then.
    pub fn simulate(self, quiet: bool) -> Result<Outcome, CliError> {
        let p = &self.resolved;
        if !quiet && p.model.link1_torsion.is_some() {
            eprintln!(
                "flexarm: model.link1_torsion_shapes = \"configuration-dependent\": link 1's \
                 torsion shapes follow theta2 with their derivatives neglected, so the equations \
                 do not conserve energy (summary.json: \"energy_conserving\": false)"
            );
        }
        let progress = Progress::start(quiet);
        let result = simulate(&p.model, p.control.controller.as_ref(), &p.init, &p.opts);
        progress.finish();
        let mut result = result.map_err(|e| CliError::input(e.to_string()))?;
        crate::run_checks::check(&mut result, &p.model, &self.loaded);
        let files = output_files(&self.loaded);
        let summary = summary(p, &self.loaded, &self.hash, files, &result);
        Ok(Outcome {
            prepared: self,
            result,
            summary,
        })
    }
}

/// Refuses (exit 2) a torque table inside the folder the run replaces: the run would
/// delete its own input and its `scenario.toml` could not reproduce it.
fn refuse_inputs_inside(l: &Loaded, out: &Path) -> Result<(), CliError> {
    let table = &l.scenario.control.torque_table;
    if !table.is_empty() && crate::out_dir::is_inside(Path::new(table), out) {
        return Err(CliError::input(format!(
            "{}: control.torque_table = \"{table}\": lies inside --out {}, which this run \
             replaces (the table would be deleted and the run could not be reproduced): \
             move the table out of that folder or choose another --out",
            l.source_of("control.torque_table"),
            out.display()
        )));
    }
    Ok(())
}

/// Runs `flexarm run` (or the default job).
pub fn run(req: &RunRequest) -> Result<(), CliError> {
    let l = scenario::load(req.file, req.sets)?;
    // A bad `--out` is bad input too (exit 2), found before the simulation runs.
    let prepared = prepare(l)?;
    refuse_inputs_inside(&prepared.loaded, &req.out)?;
    let folder = OutputFolder::prepare(&req.out)?;
    let o = prepared.simulate(req.quiet)?;
    let (s, result) = (&o.summary, &o.result);
    fill_folder(&folder, &RunParts::of(&o))?;
    let out = folder.target().to_path_buf();
    folder.commit()?;
    if !req.quiet {
        print!("{}", screen(s, result, &out));
    }
    match &s.failure {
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
