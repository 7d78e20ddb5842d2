//! Pinned solver statistics: any change in diffsol or in the driver shows up here.
//!
//! Run: oscillator `w = 10` rad/s, `x0 = [1, 0]`, one period sampled at 21 times,
//! `rtol = 1e-6`, `atol = 1e-8`, no max step. The counts are the committed snapshot
//! `tests/snapshots/integrate_oscillator.txt`, compared in the style of every pinned
//! statistics test (`tests/common/snapshot.rs`: `UPDATE_SNAPSHOTS=1` rewrites it).

use super::problems::{linspace, Oscillator};
use crate::integrate::{integrate, Method, SolverOptions};

#[path = "../../../tests/common/snapshot.rs"]
mod snapshot_file;
use snapshot_file::{assert_snapshot, stats_line};

#[test]
fn oscillator_statistics_are_pinned() {
    let osc = Oscillator::undamped(10.0);
    let t = linspace(0.0, 2.0 * std::f64::consts::PI / osc.w, 21);
    let mut table = String::new();
    // the CVODE method (`cvode` feature) has its own snapshot, below
    for m in Method::ALL.into_iter().filter(|m| !m.is_cvode()) {
        let s = integrate(&osc, m, &[1.0, 0.0], &t, &SolverOptions::default()).unwrap();
        assert!(s.status.is_complete());
        table += &stats_line(m, &s.stats.counts_line());
    }
    assert_snapshot("integrate_oscillator", &table);
}

/// The same run with CVODE's `adams` (`cvode` feature), in its own snapshot
/// `tests/snapshots/integrate_oscillator_cvode.txt` so that builds without the feature
/// compare the same file.
#[cfg(feature = "cvode")]
#[test]
fn cvode_statistics_are_pinned() {
    let osc = Oscillator::undamped(10.0);
    let t = linspace(0.0, 2.0 * std::f64::consts::PI / osc.w, 21);
    let m = Method::Adams;
    let s = integrate(&osc, m, &[1.0, 0.0], &t, &SolverOptions::default()).unwrap();
    assert!(s.status.is_complete());
    assert_snapshot(
        "integrate_oscillator_cvode",
        &stats_line(m, &s.stats.counts_line()),
    );
}
