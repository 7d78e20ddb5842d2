//! The CVODE method `adams` on the real binary (`cvode` feature): the default scenario,
//! shortened, runs with it and agrees with `rk` at a tight tolerance.
#![cfg(feature = "cvode")]

use std::fs;
use std::path::Path;

use assert_cmd::Command;
use tempfile::TempDir;

/// Runs the default scenario for 0.3 s with `method` and `rtol`; returns the summary and the
/// last row of timeseries.csv.
fn run(dir: &Path, method: &str, rtol: &str) -> (serde_json::Value, Vec<f64>) {
    let out_dir = format!("out-{method}");
    let out = Command::cargo_bin("flexarm")
        .unwrap()
        .current_dir(dir)
        .args(["run", "--set", "simulation.end_time=0.3"])
        .args(["--set", &format!("simulation.method={method}")])
        .args(["--set", &format!("simulation.rtol={rtol}")])
        .args(["--set", "simulation.atol=1e-12", "--out", &out_dir])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{method}: {stderr}");
    let d = dir.join(&out_dir);
    let summary =
        serde_json::from_str(&fs::read_to_string(d.join("summary.json")).unwrap()).unwrap();
    let csv = fs::read_to_string(d.join("timeseries.csv")).unwrap();
    let last = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    (summary, last)
}

#[test]
fn the_default_scenario_runs_with_adams() {
    let dir = TempDir::new().unwrap();
    let (s, adams) = run(dir.path(), "adams", "1e-9");
    assert_eq!(s["status"], "complete");
    assert_eq!(s["solver"]["method_requested"], "adams");
    assert_eq!(s["solver"]["method"], "adams");
    let (_, rk) = run(dir.path(), "rk", "1e-12");
    assert_eq!(adams.len(), rk.len());
    assert_eq!(adams[0], 0.3);
    // every column of the last row (angles in deg, deflections in m, torques ...) within
    // 1e-6 of rk's, relative to the column's size
    for (i, (a, r)) in adams.iter().zip(&rk).enumerate() {
        assert!(
            (a - r).abs() <= 1e-6 * r.abs().max(1e-3),
            "column {i}: adams {a}, rk {r}"
        );
    }
}
