//! What a front end reports of a run held in memory (its folder is written by
//! [`crate::run::write_folder`], the same files, bytes and atomic replacement as
//! `flexarm run --out DIR`).

use flexarm_core::sim::Sample;

use crate::run_summary::RunSummary;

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
