//! The numbers the thesis study reads off each run, with their definitions.

use flexarm_core::metrics::series::time_mean;

use crate::metrics_report::JointReport;
use crate::study::markdown::num;
use crate::study::runner::CaseResult;
use crate::study::vibration::vibration_metrics;

/// Band of the end-effector settling time (m): the vibration about the resting shape
/// must stay within 1 mm, a fine-motion accuracy (and `flexarm run`'s residual band).
pub const EE_BAND: f64 = 1e-3;

/// Joint `j`'s (0 or 1) metrics of a controlled run.
pub fn joint(r: &CaseResult, j: usize) -> Option<&JointReport> {
    r.summary.metrics.as_ref().and_then(|m| m.joints.get(j))
}

/// Percent overshoot of joint `j` (%).
pub fn overshoot(r: &CaseResult, j: usize) -> Option<f64> {
    joint(r, j).and_then(|m| m.overshoot_percent)
}

/// 2 % settling time of joint `j` from the start of the move (s).
pub fn settling(r: &CaseResult, j: usize) -> Option<f64> {
    joint(r, j).and_then(|m| m.settling_time_s)
}

/// Lag of joint `j` behind its reference (s).
pub fn lag(r: &CaseResult, j: usize) -> Option<f64> {
    joint(r, j).and_then(|m| m.lag_s)
}

/// Largest |motor voltage| of joint `j`'s servo (V); None without servos.
pub fn peak_voltage(r: &CaseResult, j: usize) -> Option<f64> {
    r.summary
        .metrics
        .as_ref()
        .and_then(|m| m.actuators.get(j))
        .map(|a| a.peak_voltage_v)
}

/// Mean |pc - pc_rigid| over the move (m): `end_effector.mean_dynamic_error_m`.
pub fn mean_dynamic_error(r: &CaseResult) -> Option<f64> {
    r.summary
        .metrics
        .as_ref()
        .and_then(|m| m.end_effector.mean_dynamic_error_m)
}

/// Time after the move until the end-effector vibration stays within [`EE_BAND`] (s);
/// None if it never does within the record.
pub fn ee_settling(r: &CaseResult) -> Option<f64> {
    if r.vibration.is_empty() || r.summary.partial {
        return None;
    }
    vibration_metrics(&r.times(), &r.vibration, 0.0, r.move_end, EE_BAND)
        .ok()
        .and_then(|m| m.residual_settling_time)
}

/// Largest end-effector vibration after the move (m).
pub fn ee_residual(r: &CaseResult) -> Option<f64> {
    largest(r, r.move_end, f64::INFINITY, |i| {
        r.vibration.get(i).copied()
    })
}

/// Largest end-effector vibration between `from` and `to` (s), in m.
pub fn ee_peak(r: &CaseResult, from: f64, to: f64) -> Option<f64> {
    largest(r, from, to, |i| r.vibration.get(i).copied())
}

/// RMS end-effector vibration from the move's end to the end of the record (m).
pub fn ee_residual_rms(r: &CaseResult) -> Option<f64> {
    let t = r.times();
    if r.vibration.len() != t.len() || t.is_empty() {
        return None;
    }
    let v2: Vec<f64> = r.vibration.iter().map(|v| v * v).collect();
    time_mean(&t, &v2, r.move_end, f64::INFINITY).map(f64::sqrt)
}

/// Largest `|theta_j - theta_j(reference run)|` after the move (rad): how far the joint
/// is disturbed compared with the rigid arm.
pub fn joint_disturbance(r: &CaseResult, rigid: &CaseResult, j: usize) -> Option<f64> {
    r.samples
        .iter()
        .zip(&rigid.samples)
        .filter(|(a, b)| a.t == b.t && a.t >= r.move_end)
        .map(|(a, b)| (a.theta[j] - b.theta[j]).abs())
        .reduce(f64::max)
}

fn largest(r: &CaseResult, from: f64, to: f64, f: impl Fn(usize) -> Option<f64>) -> Option<f64> {
    r.samples
        .iter()
        .enumerate()
        .filter(|(_, s)| s.t >= from && s.t <= to)
        .filter_map(|(i, _)| f(i))
        .reduce(f64::max)
}

/// "0.52 s" or "not within the 10 s record".
pub fn settle_text(r: &CaseResult, end_time: f64) -> String {
    match ee_settling(r) {
        Some(t) => format!("{} s", num(Some(t), 3)),
        None => format!("not within the {end_time} s record"),
    }
}
