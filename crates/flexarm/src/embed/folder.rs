//! A run folder written from a run held in memory: the same files, bytes and atomic
//! replacement as `flexarm run --out DIR`.

use std::path::{Path, PathBuf};

use flexarm_core::sim::Sample;

use crate::error::CliError;
use crate::output::OutputFolder;
use crate::plots_out::write_plots;
use crate::run::{timeseries_csv, PARQUET, SCENARIO, SUMMARY, TIMESERIES};
use crate::run_summary::RunSummary;
use crate::scenario::OutputsSection;

/// What a run folder holds, borrowed from an in-memory run.
pub struct RunParts<'a> {
    /// The samples (`timeseries.csv`).
    pub samples: &'a [Sample],
    /// The resolved scenario (`scenario.toml`).
    pub scenario_text: &'a str,
    /// `summary.json`.
    pub summary: &'a RunSummary,
    /// The scenario's `[outputs]` (Parquet, plots, SVG).
    pub outputs: &'a OutputsSection,
}

/// Writes `parts` into the folder `out` (replaced only when complete) and returns it.
///
/// A bad `out` is bad input (exit code 2, nothing written); a failed write, exit code 1.
pub fn write(parts: &RunParts, out: &Path) -> Result<PathBuf, CliError> {
    let folder = OutputFolder::prepare(out)?;
    let json = serde_json::to_string_pretty(parts.summary)
        .map_err(|e| CliError::failure(format!("summary.json: {e}")))?;
    folder.write(TIMESERIES, timeseries_csv(parts.samples).as_bytes())?;
    folder.write(SCENARIO, parts.scenario_text.as_bytes())?;
    if parts.outputs.format == "parquet" {
        let bytes = crate::parquet_out::timeseries_parquet(parts.samples)?;
        folder.write(PARQUET, &bytes)?;
    }
    folder.write(SUMMARY, (json + "\n").as_bytes())?;
    if parts.outputs.plots {
        write_plots(folder.staging(), parts.samples, parts.outputs.svg)?;
    }
    let target = folder.target().to_path_buf();
    folder.commit()?;
    Ok(target)
}

/// The message of a failed run (`None` when it completed): when and why it failed and how
/// far it got.
pub fn failure_message(summary: &RunSummary, samples: &[Sample]) -> Option<String> {
    summary.failure.as_ref().map(|f| {
        format!(
            "simulation failed at t = {} s: {}; partial results: {} samples, up to t = {} s",
            f.time_s,
            f.reason,
            samples.len(),
            samples.last().map_or(0.0, |x| x.t)
        )
    })
}
