//! The files every study writes besides its report: `scenarios/` (the resolved scenario of
//! each run, so that `flexarm run scenarios/NAME.toml` reproduces it) and `summary.json`
//! (each run's overrides, scenario hash, status and solver work; the wall times where the
//! study records them). `summary.json` is the output marker (`output::MARKER`) that makes
//! the folder a flexarm output.

use std::path::Path;
use std::time::Instant;

use serde::Serialize;

use crate::error::CliError;
use crate::study::runner::CaseResult;

/// The summary's file name.
pub const SUMMARY: &str = crate::output::MARKER;

/// The error for a file or folder that could not be written.
pub fn io(path: &Path) -> impl Fn(std::io::Error) -> CliError + '_ {
    move |e| CliError::failure(format!("cannot write {}: {e}", path.display()))
}

/// Writes `scenarios/NAME.toml` for every run into `dir`.
pub fn write_scenarios<'a>(
    dir: &Path,
    runs: impl IntoIterator<Item = &'a CaseResult>,
) -> Result<(), CliError> {
    let scen = dir.join("scenarios");
    std::fs::create_dir_all(&scen).map_err(io(&scen))?;
    for r in runs {
        let p = scen.join(format!("{}.toml", r.case.name));
        std::fs::write(&p, &r.scenario_text).map_err(io(&p))?;
    }
    Ok(())
}

/// What `summary.json` says about the whole study.
#[derive(Clone, Copy, Debug)]
pub struct SummaryHeader<'a> {
    /// The study's name (`thesis`, `shaping`, `convergence`).
    pub study: &'a str,
    /// Whether it ran with `--quick`.
    pub quick: bool,
    /// Worker threads, where the study records them.
    pub jobs: Option<usize>,
    /// When the study started, for its wall times; `None` keeps the file free of them (and
    /// so reproducible bit for bit).
    pub started: Option<Instant>,
    /// The runs' own wall time (s), where the study records it apart from the whole study's.
    pub runs_wall_time_s: Option<f64>,
}

#[derive(Serialize)]
struct RunRow<'a> {
    name: &'a str,
    sets: &'a [String],
    scenario_sha256: &'a str,
    status: &'a str,
    method: &'a str,
    steps: usize,
    rhs_evals: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    wall_time_s: Option<f64>,
}

#[derive(Serialize)]
struct StudySummary<'a> {
    flexarm_version: &'a str,
    study: &'a str,
    quick: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    jobs: Option<usize>,
    runs: Vec<RunRow<'a>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    runs_wall_time_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    wall_time_s: Option<f64>,
}

/// Writes `summary.json` into `dir`: the header's fields and one row per run (wall times
/// only when `head.started` is given).
pub fn write_summary<'a>(
    dir: &Path,
    head: &SummaryHeader<'_>,
    runs: impl IntoIterator<Item = &'a CaseResult>,
) -> Result<(), CliError> {
    let timed = head.started.is_some();
    let summary = StudySummary {
        flexarm_version: env!("CARGO_PKG_VERSION"),
        study: head.study,
        quick: head.quick,
        jobs: head.jobs,
        runs: runs
            .into_iter()
            .map(|r| RunRow {
                name: &r.case.name,
                sets: &r.case.sets,
                scenario_sha256: &r.summary.scenario_sha256,
                status: &r.summary.status,
                method: &r.summary.solver.method,
                steps: r.summary.stats.steps,
                rhs_evals: r.summary.stats.rhs_evals,
                wall_time_s: timed.then_some(r.summary.stats.wall_time_s),
            })
            .collect(),
        runs_wall_time_s: head.runs_wall_time_s,
        wall_time_s: head.started.map(|s| s.elapsed().as_secs_f64()),
    };
    let json = serde_json::to_string_pretty(&summary)
        .map_err(|e| CliError::failure(format!("{SUMMARY}: {e}")))?;
    let p = dir.join(SUMMARY);
    std::fs::write(&p, json + "\n").map_err(io(&p))
}
