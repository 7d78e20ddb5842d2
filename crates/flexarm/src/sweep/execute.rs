//! Running the pending points: in the sweep's rayon pool, points are taken in grid order,
//! each simulated single-threaded in memory (`prepare` + `simulate`, as `flexarm run`
//! does, writing nothing), and its row appended to `results.csv` as soon as it finishes.
//!
//! A run whose simulation fails, whose scenario the simulator rejects, or that panics is
//! recorded as a `failed` row with its reason; it never stops the sweep. Only a failure to
//! append a row stops it (no new run starts; runs in flight finish and are discarded).
//!
//! Progress is an indicatif bar on stderr (runs done / total, failures, elapsed, ETA),
//! hidden with `--quiet` or when stderr is not a terminal.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

use rayon::prelude::*;

use super::columns;
use super::grid::Point;
use super::store::Results;
use crate::error::CliError;
use crate::progress::runs_bar;
use crate::run::prepare;
use crate::scenario::{self, Loaded};

/// What the runs of one invocation did.
#[derive(Debug, Default)]
pub struct RunReport {
    /// Rows appended by this invocation, in completion order.
    pub rows: Vec<Vec<String>>,
    /// Runs of this invocation recorded as failed.
    pub failed: usize,
    /// Why the sweep stopped early (a row could not be appended), if it did.
    pub write_error: Option<String>,
}

/// Text of a panic payload.
fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Simulates one point and returns its row and whether it completed.
pub fn run_point(file: Option<&Path>, p: &Point) -> (Vec<String>, bool) {
    run_loaded(|| scenario::load(file, &p.sets), &p.values)
}

/// Simulates the scenario `load` gives and returns the row of the point with key values
/// `values` and whether it completed (a failure or panic gives a `failed` row).
pub fn run_loaded(
    load: impl FnOnce() -> Result<Loaded, CliError>,
    values: &[String],
) -> (Vec<String>, bool) {
    let mut hash = String::new();
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        let prepared = prepare(load()?)?;
        hash = prepared.hash.clone();
        prepared.simulate(true)
    }));
    match outcome {
        Ok(Ok(o)) => match serde_json::to_value(&o.summary) {
            Ok(v) => (columns::row(values, &v), o.summary.status == "complete"),
            Err(e) => (
                columns::error_row(values, &hash, &format!("summary: {e}")),
                false,
            ),
        },
        Ok(Err(e)) => (columns::error_row(values, &hash, &e.message), false),
        Err(panic) => {
            let why = format!("the simulator panicked: {}", panic_text(panic.as_ref()));
            (columns::error_row(values, &hash, &why), false)
        }
    }
}

/// Runs `points` in the current rayon pool (call inside `pool.install`), appending each
/// row to `results` as it finishes.
pub fn run_points(
    file: Option<&Path>,
    points: Vec<Point>,
    results: &Results,
    quiet: bool,
) -> RunReport {
    let progress = runs_bar(points.len(), quiet);
    progress.set_message("0 failed");
    let stop = AtomicBool::new(false);
    let failed = AtomicUsize::new(0);
    let rows = Mutex::new(Vec::with_capacity(points.len()));
    let write_error = Mutex::new(None);
    points.into_iter().par_bridge().for_each(|p| {
        if stop.load(Ordering::SeqCst) {
            return;
        }
        let (row, complete) = run_point(file, &p);
        if stop.load(Ordering::SeqCst) {
            return;
        }
        if let Err(e) = results.append(&row) {
            stop.store(true, Ordering::SeqCst);
            let mut w = write_error.lock().unwrap_or_else(|x| x.into_inner());
            w.get_or_insert(e);
            return;
        }
        if !complete {
            let n = failed.fetch_add(1, Ordering::SeqCst) + 1;
            progress.set_message(format!("{n} failed"));
        }
        rows.lock().unwrap_or_else(|x| x.into_inner()).push(row);
        progress.inc(1);
    });
    progress.finish_and_clear();
    RunReport {
        rows: rows.into_inner().unwrap_or_else(|x| x.into_inner()),
        failed: failed.into_inner(),
        write_error: write_error.into_inner().unwrap_or_else(|x| x.into_inner()),
    }
}

#[cfg(test)]
mod tests {
    use super::super::columns::columns;
    use super::*;

    fn point(extra: &str) -> Point {
        Point {
            index: 0,
            values: vec![extra.to_string()],
            sets: vec![
                "model.kind=rr".into(),
                "simulation.end_time=0.05".into(),
                extra.to_string(),
            ],
        }
    }

    fn cell<'a>(row: &'a [String], name: &str) -> &'a str {
        let i = columns().iter().position(|c| c.name == name).unwrap();
        &row[1 + i]
    }

    #[test]
    fn complete_and_failed_points() {
        let (row, ok) = run_point(None, &point("payload.mass=2"));
        assert!(ok, "{row:?}");
        assert_eq!(cell(&row, "status"), "complete");
        assert_eq!(cell(&row, "samples_written"), "26");
        assert_eq!(cell(&row, "scenario_sha256").len(), 64);
        let (row, ok) = run_point(None, &point("simulation.max_steps=1"));
        assert!(!ok);
        assert_eq!(cell(&row, "status"), "failed");
        assert!(cell(&row, "failure_reason").contains("maximum number of steps"));
    }

    #[test]
    fn a_point_that_does_not_load_gives_a_failed_row() {
        let (row, ok) = run_point(None, &point("link1.length=-1"));
        assert!(!ok);
        assert_eq!(cell(&row, "status"), "failed");
        assert!(
            cell(&row, "failure_reason").contains("link1.length"),
            "{row:?}"
        );
        assert_eq!(cell(&row, "scenario_sha256"), "");
    }
}
