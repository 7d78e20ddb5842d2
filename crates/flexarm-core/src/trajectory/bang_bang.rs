//! The bang-bang move, exactly as the thesis prints it (chapter 3):
//!
//! ```text
//! theta_bb(t) = a t^2 / 2 + theta(0)                          0    <= t <= tf/2
//! theta_bb(t) = a tf t - a t^2 / 2 - a tf^2 / 4 + theta(0)    tf/2 <= t <= tf
//! ```
//!
//! with `t` measured from the start of the move, `tf` its duration (s) and
//! `a` the maximum acceleration (rad/s^2). For the move to end at the goal,
//! `theta(tf) - theta(0) = a tf^2 / 4`, so `a = 4 (goal - start) / tf^2`.
//! Then the rate is `a t` on the first half and `a (tf - t)` on the second
//! (continuous, peak `a tf / 2 = 2 (goal - start) / tf` at `tf/2`, zero at
//! both ends), and the acceleration is `+a` on the first half and `-a` on the
//! second: it jumps by `-2a` at `tf/2` (and from 0 to `a` at the start, from
//! `-a` to 0 at the end, where the move holds). At `t = tf/2` exactly the
//! second-half formula is used (acceleration `-a`).

use super::JointReference;

/// Peak `|acceleration| = 4 |goal - start| / tf^2`.
pub const PEAK_ACCELERATION_FACTOR: f64 = 4.0;

/// Displacement from the start (rad), rate (rad/s) and acceleration
/// (rad/s^2) at `t` (s) in `[0, tf]` of a bang-bang move of size `distance`
/// (rad, signed) and duration `tf` (s).
pub fn evaluate(distance: f64, tf: f64, t: f64) -> JointReference {
    let a = PEAK_ACCELERATION_FACTOR * distance / (tf * tf);
    if t < 0.5 * tf {
        JointReference {
            angle: a * t * t / 2.0,
            rate: a * t,
            acceleration: a,
        }
    } else {
        JointReference {
            angle: a * tf * t - a * t * t / 2.0 - a * tf * tf / 4.0,
            rate: a * (tf - t),
            acceleration: -a,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::checks;
    use super::super::{Move, Profile};

    const P: Profile = Profile::BangBang;

    #[test]
    fn starts_and_ends_at_rest_at_the_right_angles() {
        for (d, tf) in [(0.6, 1.0), (-1.2, 0.3), (3.0, 7.5)] {
            checks::rest_to_rest(P, d, tf, false);
            // the acceleration is +a at the start and -a at the end of the move
            let a = 4.0 * d / (tf * tf);
            assert_eq!(checks::at(P, d, tf, 0.0).acceleration, a);
            assert_eq!(checks::at(P, d, tf, tf).acceleration, -a);
        }
        let m = Move::new([0.1, 0.2], [0.7, -0.4], 1.3, P).unwrap();
        let e = m.reference(m.end_time() - 1e-12);
        for j in 0..2 {
            assert!((e.angle[j] - m.goal[j]).abs() < 1e-11);
            assert!(e.rate[j].abs() < 1e-10);
        }
    }

    #[test]
    fn equals_the_thesis_printed_formulas() {
        let (theta0, goal, tf) = (15f64.to_radians(), 45f64.to_radians(), 1.0);
        let a = 4.0 * (goal - theta0) / (tf * tf);
        let m = Move::new([theta0; 2], [goal; 2], tf, P).unwrap();
        for t in [0.0, 0.05, 0.2, 0.37, 0.5, 0.61, 0.8, 0.95, 1.0] {
            // written literally from the thesis text
            let thesis = if t <= tf / 2.0 {
                a * t.powi(2) / 2.0 + theta0
            } else {
                a * tf * t - a * t.powi(2) / 2.0 - a * tf.powi(2) / 4.0 + theta0
            };
            let r = m.reference(t).angle[0];
            assert!((r - thesis).abs() < 1e-15, "t={t}: {r} vs thesis {thesis}");
        }
        // both printed branches agree at tf/2 (the thesis's overlapping "<=")
        let t = tf / 2.0;
        let first = a * t.powi(2) / 2.0;
        let second = a * tf * t - a * t.powi(2) / 2.0 - a * tf.powi(2) / 4.0;
        assert!((first - second).abs() < 1e-15);
        // and the move ends at the goal: a tf^2/4 = goal - start
        assert!((a * tf * tf / 4.0 - (goal - theta0)).abs() < 1e-15);
    }

    #[test]
    fn angle_and_rate_continuous_acceleration_jumps_by_exactly_two_a() {
        let (d, tf) = (0.8, 2.0);
        let a = 4.0 * d / (tf * tf);
        let (l, r) = checks::limits(P, d, tf, tf / 2.0);
        assert!((l.angle - r.angle).abs() < 1e-9 * d);
        assert!((l.rate - r.rate).abs() < 1e-8 * d / tf);
        assert_eq!(l.acceleration, a);
        assert_eq!(r.acceleration, -a);
        // peak rate at the switch
        assert!((checks::at(P, d, tf, tf / 2.0).rate - 2.0 * d / tf).abs() < 1e-15);
        // through the whole move, angle and rate change by O(step) between samples
        let n = 4000;
        let h = tf / n as f64;
        for k in 0..n {
            let (p0, p1) = (
                checks::at(P, d, tf, k as f64 * h),
                checks::at(P, d, tf, (k + 1) as f64 * h),
            );
            assert!((p1.angle - p0.angle).abs() <= 2.0 * d / tf * h * 1.0001);
            assert!((p1.rate - p0.rate).abs() <= a * h * 1.0001);
        }
    }

    #[test]
    fn peak_acceleration_equals_four_d_over_tf_squared() {
        for (d, tf) in [(0.6, 1.0), (-2.0, 0.5)] {
            let peak = checks::sampled_peak(P, d, tf, 10_000);
            assert!((peak - 4.0 * d.abs() / (tf * tf)).abs() < 1e-12 * peak);
        }
    }

    #[test]
    fn rate_and_acceleration_are_the_derivatives() {
        for (d, tf) in [(0.6, 1.0), (-1.0, 0.4)] {
            checks::derivatives(P, d, tf, &[tf / 2.0], 200);
        }
    }

    #[test]
    fn held_goal_and_start_join_the_move() {
        let m = Move::new([0.0; 2], [1.0, -1.0], 1.0, P)
            .unwrap()
            .starting_at(2.0)
            .unwrap();
        let before = m.reference(2.0 - 1e-9);
        let after_start = m.reference(2.0 + 1e-9);
        for j in 0..2 {
            assert!((before.angle[j] - after_start.angle[j]).abs() < 1e-15);
            assert!((before.rate[j] - after_start.rate[j]).abs() < 1e-8);
        }
        let end = m.reference(3.0 - 1e-9);
        let held = m.reference(3.0 + 1e-9);
        for j in 0..2 {
            assert!((end.angle[j] - held.angle[j]).abs() < 1e-15);
            assert!((end.rate[j] - held.rate[j]).abs() < 1e-8);
        }
    }
}
