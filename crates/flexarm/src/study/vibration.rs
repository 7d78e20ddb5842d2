//! End-effector vibration about its resting shape.
//!
//! `ee_dev` of a run is |pc - pc_rigid|, the elastic displacement of the payload CG,
//! which includes the static sag under gravity: a 14 kg payload sags by centimetres and
//! would never "settle" below a millimetre. The thesis's figures 13 and 22 show the
//! vibration about the resting position instead. Here that is
//!
//! `v(t) = | (pc - pc_rigid)(t) - (pc - pc_rigid)_rest |` (m),
//!
//! with the rest shape the static equilibrium under gravity with the joints held at the
//! move's goal ([`static_configuration`]). Joint tracking errors do not enter `v`: both
//! terms are elastic displacements relative to the rigid arm at the same joint angles.

use flexarm_core::metrics::{end_effector_metrics, EndEffectorMetrics, ResidualThreshold};
use flexarm_core::model::arm::ArmModel;
use flexarm_core::sim::{static_configuration, Sample};

use crate::error::CliError;

/// Elastic vibration `v(t)` of each sample about the rest shape at `goal` (rad), in m.
pub fn elastic_vibration(
    model: &ArmModel,
    samples: &[Sample],
    goal: [f64; 2],
) -> Result<Vec<f64>, CliError> {
    let (q_rest, _) = static_configuration(model, goal).map_err(|e| {
        CliError::failure(format!(
            "rest shape at the goal {:?} rad: {e}",
            goal.map(|g| (g * 1e6).round() / 1e6)
        ))
    })?;
    let obs = model.dynamics.observe(&q_rest);
    let rest = obs.end_effector - obs.rigid_end_effector;
    let g = &model.dynamics.geometry;
    Ok(samples
        .iter()
        .map(|s| {
            let rigid = g.rigid_payload_position(s.theta[0], s.theta[1]);
            (0..3)
                .map(|i| (s.ee[i] - rigid[i] - rest[i]).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .collect())
}

/// Metrics of a vibration series `v` (m) sampled at `t` (s) for a move from `move_start`
/// to `move_end` (s): maximum, RMS, mean over the move, largest after the move and the
/// time after the move until `v` stays below `threshold` (m) — the definitions of
/// `flexarm_core::metrics::end_effector`, applied to `v` instead of `ee_dev`.
pub fn vibration_metrics(
    t: &[f64],
    v: &[f64],
    move_start: f64,
    move_end: f64,
    threshold: f64,
) -> Result<EndEffectorMetrics, CliError> {
    end_effector_metrics(
        t,
        v,
        move_start,
        move_end,
        ResidualThreshold::Absolute(threshold),
    )
    .map_err(|e| CliError::failure(format!("vibration metrics: {e}")))
}

/// RMS over `[from, to]` (s) of the part of `y` faster than a centred moving average of
/// width `window` (s): `y - mean(y over [t - window/2, t + window/2])`, in the units of
/// `y`. A sinusoid of period well under `window` passes nearly whole (RMS amplitude/sqrt 2);
/// anything slow compared with `window` is removed. Samples need not be uniform; the
/// average is over the samples inside the window.
pub fn high_frequency_rms(t: &[f64], y: &[f64], window: f64, from: f64, to: f64) -> Option<f64> {
    let n = t.len().min(y.len());
    let (mut lo, mut hi, mut sum) = (0usize, 0usize, 0.0);
    let (mut acc, mut count) = (0.0, 0usize);
    for k in 0..n {
        while hi < n && t[hi] <= t[k] + 0.5 * window {
            sum += y[hi];
            hi += 1;
        }
        while t[lo] < t[k] - 0.5 * window {
            sum -= y[lo];
            lo += 1;
        }
        if t[k] >= from && t[k] <= to {
            let fast = y[k] - sum / (hi - lo) as f64;
            acc += fast * fast;
            count += 1;
        }
    }
    (count > 0).then(|| (acc / count as f64).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::runner::{run_case, Case};

    #[test]
    fn a_held_pose_does_not_vibrate_and_a_move_starts_away_from_its_goal_rest() {
        // Holding the start pose from its static equilibrium: v(0) is round-off. Plain ijc
        // holds no torque at zero error, so the arm first sags onto its servos and v grows
        // (0.70 mm); with the gravity feedforward it stays at 0.35 um.
        let hold = |law: &str| {
            run_case(&Case::new(
                "hold",
                vec![
                    "trajectory.goal_deg=[15.0, 15.0]".into(),
                    "simulation.end_time=0.3".into(),
                    format!("control.kind=\"{law}\""),
                ],
            ))
            .unwrap()
        };
        let vmax =
            |r: &crate::study::runner::CaseResult| r.vibration.iter().copied().fold(0.0, f64::max);
        let (plain, fed) = (hold("ijc"), hold("ijc-gravity"));
        assert!(plain.vibration[0] < 1e-12 && fed.vibration[0] < 1e-12);
        assert!(vmax(&plain) > 1e-4, "{}", vmax(&plain));
        assert!(vmax(&fed) < 1e-5, "{}", vmax(&fed));
        // The default move: at t = 0 the arm rests in the start pose, whose sag differs
        // from the goal's, so v(0) is the change of the static shape (mm, not zero);
        // with damping the vibration dies out to well under a millimetre.
        let mv = run_case(&Case::new(
            "move",
            vec![
                "simulation.end_time=3.0".into(),
                "model.damping_ratio=0.05".into(),
            ],
        ))
        .unwrap();
        assert!(mv.vibration[0] > 1e-4, "v(0) = {}", mv.vibration[0]);
        let last = *mv.vibration.last().unwrap();
        assert!(last < 1e-5, "v(end) = {last}");
        assert_eq!(mv.vibration.len(), mv.samples.len());
    }

    #[test]
    fn high_frequency_part_keeps_fast_and_drops_slow_motion() {
        let t: Vec<f64> = (0..=5000).map(|k| k as f64 * 1e-4).collect();
        // 1 kHz sinusoid of amplitude 2 on a slow ramp and a 1 Hz swing.
        let y: Vec<f64> = t
            .iter()
            .map(|&x| {
                3.0 * x
                    + (2.0 * std::f64::consts::PI * x).sin()
                    + 2.0 * (2.0 * std::f64::consts::PI * 1000.0 * x).sin()
            })
            .collect();
        let r = high_frequency_rms(&t, &y, 0.02, 0.05, 0.45).unwrap();
        assert!((r - 2.0 / 2f64.sqrt()).abs() < 0.01, "{r}");
        let slow: Vec<f64> = t.iter().map(|&x| 3.0 * x + x * x).collect();
        let r = high_frequency_rms(&t, &slow, 0.02, 0.05, 0.45).unwrap();
        assert!(r < 1e-4, "{r}");
        assert_eq!(high_frequency_rms(&t, &y, 0.02, 2.0, 3.0), None);
    }
}
