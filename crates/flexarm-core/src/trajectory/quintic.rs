//! The minimum-jerk (quintic) move, beyond the thesis.
//!
//! With `tau = t / T` the normalized time of a move of duration `T` (s) and
//! size `D = goal - start` (rad):
//!
//! ```text
//! s(tau)   = 10 tau^3 - 15 tau^4 + 6 tau^5          theta = start + D s(tau)
//! s'(tau)  = 30 tau^2 - 60 tau^3 + 30 tau^4         rate  = D s'(tau) / T
//! s''(tau) = 60 tau - 180 tau^2 + 120 tau^3         acc   = D s''(tau) / T^2
//! ```
//!
//! `s`, `s'` and `s''` are 0 at `tau = 0`, and `1, 0, 0` at `tau = 1`: angle,
//! rate and acceleration are continuous everywhere, including where the move
//! joins the held start and goal (the jerk `60 D / T^3` at both ends is
//! not). The peak rate is `s'(1/2) = 15/8`, i.e. `1.875 D / T`. The
//! acceleration peaks where `s''' = 60 - 360 tau + 360 tau^2 = 0`, at
//! `tau = (3 -+ sqrt 3)/6`, with `|s''| = 10 / sqrt 3 = 5.7735`, so peak
//! `|acceleration| = (10 / sqrt 3) |D| / T^2`.

use super::JointReference;

/// Peak `|acceleration| = (10 / sqrt 3) |goal - start| / T^2`; `10 / sqrt 3`.
pub const PEAK_ACCELERATION_FACTOR: f64 = 5.773_502_691_896_258;

/// Displacement from the start (rad), rate (rad/s) and acceleration
/// (rad/s^2) at `t` (s) in `[0, duration]` of a quintic move of size
/// `distance` (rad, signed).
pub fn evaluate(distance: f64, duration: f64, t: f64) -> JointReference {
    let x = t / duration;
    let x2 = x * x;
    let x3 = x2 * x;
    JointReference {
        angle: distance * x3 * (10.0 - 15.0 * x + 6.0 * x2),
        rate: distance * 30.0 * x2 * (1.0 - 2.0 * x + x2) / duration,
        acceleration: distance * 60.0 * x * (1.0 - 3.0 * x + 2.0 * x2) / (duration * duration),
    }
}

#[cfg(test)]
mod tests {
    use super::super::checks;
    use super::super::{Move, Profile};
    use super::*;

    const P: Profile = Profile::Quintic;

    #[test]
    fn factor_is_ten_over_root_three() {
        assert!((PEAK_ACCELERATION_FACTOR - 10.0 / 3f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn starts_and_ends_at_rest_at_the_right_angles() {
        for (d, tf) in [(0.6, 1.0), (-1.2, 0.3), (3.0, 7.5)] {
            checks::rest_to_rest(P, d, tf, true);
        }
        let m = Move::new([0.1, 0.2], [0.7, -0.4], 1.3, P).unwrap();
        let e = m.reference(1.3 - 1e-9);
        for j in 0..2 {
            assert!((e.angle[j] - m.goal[j]).abs() < 1e-15);
            assert!(e.rate[j].abs() < 1e-14);
            assert!(e.acceleration[j].abs() < 1e-6);
        }
    }

    #[test]
    fn equals_the_polynomial_written_out() {
        let (theta0, goal, tf) = (0.3, -0.9, 2.0);
        let m = Move::new([theta0; 2], [goal; 2], tf, P).unwrap();
        for t in [0.0, 0.2, 0.5, 1.0, 1.33, 1.9, 2.0] {
            let tau: f64 = t / tf;
            let s = 10.0 * tau.powi(3) - 15.0 * tau.powi(4) + 6.0 * tau.powi(5);
            let r = m.reference(t).angle[0];
            assert!((r - (theta0 + (goal - theta0) * s)).abs() < 1e-14, "t={t}");
        }
        // peak rate 15/8 D / T at the midpoint
        let mid = m.reference(1.0).rate[0];
        assert!((mid - 1.875 * (goal - theta0) / tf).abs() < 1e-14);
    }

    #[test]
    fn angle_rate_and_acceleration_are_continuous() {
        let (d, tf) = (0.8, 2.0);
        let n = 4000;
        let h = tf / n as f64;
        let (vmax, amax, jmax) = (
            1.875 * d / tf,
            PEAK_ACCELERATION_FACTOR * d / tf.powi(2),
            60.0 * d / tf.powi(3),
        );
        for k in 0..n {
            let (p0, p1) = (
                checks::at(P, d, tf, k as f64 * h),
                checks::at(P, d, tf, (k + 1) as f64 * h),
            );
            assert!((p1.angle - p0.angle).abs() <= vmax * h * (1.0 + 1e-9));
            assert!((p1.rate - p0.rate).abs() <= amax * h * (1.0 + 1e-9));
            // |s'''| <= 60 on [0, 1]
            assert!((p1.acceleration - p0.acceleration).abs() <= jmax * h * (1.0 + 1e-9));
        }
        let m = Move::new([0.0; 2], [d; 2], tf, P)
            .unwrap()
            .starting_at(1.0)
            .unwrap();
        for ts in [1.0, 3.0] {
            let (l, r) = (m.reference(ts - 1e-9), m.reference(ts + 1e-9));
            assert!(
                (l.acceleration[0] - r.acceleration[0]).abs() < 1e-7,
                "acc at {ts}"
            );
        }
    }

    #[test]
    fn peak_acceleration_equals_its_formula() {
        for (d, tf) in [(0.6, 1.0), (-2.0, 0.5)] {
            let peak = checks::sampled_peak(P, d, tf, 100_000);
            let expect = 10.0 / 3f64.sqrt() * d.abs() / (tf * tf);
            assert!((peak - expect).abs() < 1e-8 * expect, "{peak} vs {expect}");
            let t1 = (3.0 - 3f64.sqrt()) / 6.0 * tf;
            let at_t1 = checks::at(P, d, tf, t1).acceleration;
            assert!((at_t1 - expect * d.signum()).abs() < 1e-12 * expect);
        }
    }

    #[test]
    fn rate_and_acceleration_are_the_derivatives() {
        for (d, tf) in [(0.6, 1.0), (-1.0, 0.4)] {
            checks::derivatives(P, d, tf, &[], 200);
        }
    }

    #[test]
    fn jerk_at_the_ends_is_60_d_over_t_cubed_and_shape_is_symmetric() {
        let (d, tf) = (0.8, 2.0);
        let h = 1e-6 * tf;
        let j0 =
            (checks::at(P, d, tf, h).acceleration - checks::at(P, d, tf, 0.0).acceleration) / h;
        let j1 =
            (checks::at(P, d, tf, tf).acceleration - checks::at(P, d, tf, tf - h).acceleration) / h;
        assert!((j0 - 60.0 * d / tf.powi(3)).abs() < 1e-3 * j0.abs(), "{j0}");
        assert!((j1 - 60.0 * d / tf.powi(3)).abs() < 1e-3 * j1.abs(), "{j1}");
        for k in 1..20 {
            let t = tf * k as f64 / 40.0;
            let (l, r) = (checks::at(P, d, tf, t), checks::at(P, d, tf, tf - t));
            assert!((l.angle + r.angle - d).abs() < 1e-15);
            assert!((l.rate - r.rate).abs() < 1e-14);
            assert!((l.acceleration + r.acceleration).abs() < 1e-13);
        }
    }
}
