//! The ramped-acceleration move made rest-to-rest (`docs/control.md`).
//!
//! The thesis (chapter 3) prints, for `0 <= t <= tf`,
//!
//! ```text
//! theta_ramp(t) = a t^3 / (3 tf) + theta(0)                              0    <= t <= tf/2
//! theta_ramp(t) = a (t^2 - t^3/(3 tf) - t tf/2 + tf^2/12) + theta(0)     tf/2 <= t <= tf
//! ```
//!
//! whose acceleration is the triangle `2 a t / tf` rising from 0 to `a` at
//! `tf/2`, then `2 a (1 - t/tf)` falling back to 0 at `tf`. Its rate there is
//! `a tf / 2`, the peak: the printed interval ends at peak velocity, not at
//! rest.
//!
//! ## Rest to rest
//!
//! For a move of duration `T` from `start` to `goal` (`D = goal - start`),
//! the printed polynomial `p` is used with `tf = h = T/2` over the first half
//! of the move and mirrored (point-symmetric about the midpoint) over the
//! second half. With `tau` the time since the move began:
//!
//! ```text
//! 0    <= tau <= h/2: theta = a tau^3/(3h)                       rate = a tau^2/h           acc = 2 a tau/h
//! h/2  <= tau <= h:   theta = a (tau^2 - tau^3/(3h) - tau h/2 + h^2/12)
//!                                                                rate = a (2 tau - tau^2/h - h/2)
//!                                                                acc = 2 a (1 - tau/h)
//! h    <= tau <= T:   theta = D - p(T - tau)                     rate = p'(T - tau)         acc = -p''(T - tau)
//! ```
//!
//! (angles relative to `start`). The pieces join with continuous angle, rate
//! and acceleration: at `h/2` all give `a h^2/24`, `a h/4`, `a`; at `h` the
//! first half reaches `p(h) = a h^2/4`, `p'(h) = a h/2`, `p''(h) = 0`, and the
//! mirror gives `D - a h^2/4`, `a h/2`, 0. Continuity of the angle at the
//! midpoint requires `a h^2/4 = D/2`, so
//!
//! ```text
//! a = 2 D / h^2 = 8 D / T^2.
//! ```
//!
//! The acceleration is then two triangles, `0 -> a -> 0` over `[0, T/2]` and
//! `0 -> -a -> 0` over `[T/2, T]`, peak `|a| = 8 |D| / T^2` at `T/4` and
//! `3T/4`; it is zero at both ends, so it is continuous with the held start
//! and goal too. The jerk is piecewise constant, `±2a/h = ±32 D / T^3`,
//! switching at `T/4`, `T/2`, `3T/4`. The peak rate is `a h/2 = 2 D / T` at
//! `T/2` (the same as bang-bang's for the same `D` and `T`).

use super::JointReference;

/// Peak `|acceleration| = 8 |goal - start| / T^2`.
pub const PEAK_ACCELERATION_FACTOR: f64 = 8.0;

/// The thesis's polynomial `p` with `tf = h` (s), peak acceleration `a`
/// (rad/s^2), at `t` in `[0, h]` (s).
fn thesis_half(a: f64, h: f64, t: f64) -> JointReference {
    if t < 0.5 * h {
        JointReference {
            angle: a * t * t * t / (3.0 * h),
            rate: a * t * t / h,
            acceleration: 2.0 * a * t / h,
        }
    } else {
        JointReference {
            angle: a * (t * t - t * t * t / (3.0 * h) - t * h / 2.0 + h * h / 12.0),
            rate: a * (2.0 * t - t * t / h - h / 2.0),
            acceleration: 2.0 * a * (1.0 - t / h),
        }
    }
}

/// Displacement from the start (rad), rate (rad/s) and acceleration
/// (rad/s^2) at `tau` (s) in `[0, duration]` of a rest-to-rest ramp move of
/// size `distance` (rad, signed).
pub fn evaluate(distance: f64, duration: f64, tau: f64) -> JointReference {
    let h = 0.5 * duration;
    let a = PEAK_ACCELERATION_FACTOR * distance / (duration * duration);
    if tau <= h {
        thesis_half(a, h, tau)
    } else {
        let m = thesis_half(a, h, duration - tau);
        JointReference {
            angle: distance - m.angle,
            rate: m.rate,
            acceleration: -m.acceleration,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::checks;
    use super::super::{Move, Profile};

    const P: Profile = Profile::Ramp;

    #[test]
    fn starts_and_ends_at_rest_at_the_right_angles() {
        for (d, tf) in [(0.6, 1.0), (-1.2, 0.3), (3.0, 7.5)] {
            checks::rest_to_rest(P, d, tf, true);
        }
        let m = Move::new([0.1, 0.2], [0.7, -0.4], 1.3, P).unwrap();
        assert_eq!(m.reference(1.3).angle, m.goal);
        let e = m.reference(1.3 - 1e-9);
        for j in 0..2 {
            assert!((e.angle[j] - m.goal[j]).abs() < 1e-15);
            assert!(e.rate[j].abs() < 1e-15);
            assert!(e.acceleration[j].abs() < 1e-7);
        }
    }

    #[test]
    fn first_half_is_the_thesis_polynomial() {
        let (theta0, goal, big_t) = (15f64.to_radians(), 45f64.to_radians(), 1.0);
        let tf = big_t / 2.0; // the thesis's interval is the first half of the move
        let a = 8.0 * (goal - theta0) / (big_t * big_t);
        let m = Move::new([theta0; 2], [goal; 2], big_t, P).unwrap();
        for t in [0.0, 0.04, 0.1, 0.2, 0.25, 0.3, 0.41, 0.5] {
            let thesis = if t <= tf / 2.0 {
                a * t.powi(3) / (3.0 * tf) + theta0
            } else {
                a * (t.powi(2) - t.powi(3) / (3.0 * tf) - t * tf / 2.0 + tf.powi(2) / 12.0) + theta0
            };
            let r = m.reference(t).angle[0];
            assert!((r - thesis).abs() < 1e-15, "t={t}: {r} vs thesis {thesis}");
        }
        // the printed interval ends at peak velocity a tf/2, not at rest
        let mid = m.reference(tf);
        assert!((mid.rate[0] - a * tf / 2.0).abs() < 1e-14);
        assert!(mid.acceleration[0].abs() < 1e-14);
        // second half mirrors the first: theta(T - t) = goal + theta0 - theta(t)
        for t in [0.1, 0.3, 0.45] {
            let (l, r) = (m.reference(t), m.reference(big_t - t));
            assert!((r.angle[0] - (goal + theta0 - l.angle[0])).abs() < 1e-15);
            assert!((r.rate[0] - l.rate[0]).abs() < 1e-14);
            assert!((r.acceleration[0] + l.acceleration[0]).abs() < 1e-13);
        }
    }

    #[test]
    fn angle_rate_and_acceleration_are_continuous() {
        let (d, tf) = (0.8, 2.0);
        let a = 8.0 * d / (tf * tf);
        for ts in [0.25 * tf, 0.5 * tf, 0.75 * tf] {
            let (l, r) = checks::limits(P, d, tf, ts);
            assert!((l.angle - r.angle).abs() < 1e-9 * d, "angle at {ts}");
            assert!((l.rate - r.rate).abs() < 1e-8 * d / tf, "rate at {ts}");
            assert!(
                (l.acceleration - r.acceleration).abs() < 1e-7 * a,
                "acceleration at {ts}: {} vs {}",
                l.acceleration,
                r.acceleration
            );
        }
        // jerk is +-32 D / T^3: the acceleration changes by at most that times the step
        let n = 4000;
        let h = tf / n as f64;
        let jerk = 32.0 * d / tf.powi(3);
        for k in 0..n {
            let (p0, p1) = (
                checks::at(P, d, tf, k as f64 * h),
                checks::at(P, d, tf, (k + 1) as f64 * h),
            );
            let da = (p1.acceleration - p0.acceleration).abs();
            assert!(da <= jerk * h * (1.0 + 1e-9), "k={k}: {da}");
        }
    }

    #[test]
    fn peak_acceleration_equals_eight_d_over_t_squared() {
        for (d, tf) in [(0.6, 1.0), (-2.0, 0.5)] {
            let peak = checks::sampled_peak(P, d, tf, 10_000);
            let expect = 8.0 * d.abs() / (tf * tf);
            assert!((peak - expect).abs() < 1e-12 * expect, "{peak} vs {expect}");
            let at_quarter = checks::at(P, d, tf, tf / 4.0).acceleration;
            assert!((at_quarter - 8.0 * d / (tf * tf)).abs() < 1e-12 * expect);
            let at_three_quarters = checks::at(P, d, tf, 0.75 * tf).acceleration;
            assert!((at_three_quarters + 8.0 * d / (tf * tf)).abs() < 1e-12 * expect);
        }
    }

    #[test]
    fn rate_and_acceleration_are_the_derivatives() {
        for (d, tf) in [(0.6, 1.0), (-1.0, 0.4)] {
            checks::derivatives(P, d, tf, &[0.25 * tf, 0.5 * tf, 0.75 * tf], 200);
        }
    }
}
