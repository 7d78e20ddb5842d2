//! Checks every profile's tests use: rest-to-rest, continuity, peak
//! acceleration and derivatives by central differences.

use super::{JointReference, Profile};

/// Displacement profile of `p` for distance `d` (rad) and duration `tf` (s).
pub fn at(p: Profile, d: f64, tf: f64, t: f64) -> JointReference {
    p.evaluate(d, tf, t)
}

/// Starts at 0 at rest, ends at `d` at rest (rad, rad/s, and rad/s^2 at both ends).
pub fn rest_to_rest(p: Profile, d: f64, tf: f64, end_acc_zero: bool) {
    let s = at(p, d, tf, 0.0);
    let e = at(p, d, tf, tf);
    assert_eq!(s.angle, 0.0, "{p}: start angle");
    assert_eq!(s.rate, 0.0, "{p}: start rate");
    assert!(
        (e.angle - d).abs() < 1e-14 * d.abs().max(1.0),
        "{p}: end angle {}",
        e.angle
    );
    assert!(
        e.rate.abs() < 1e-13 * d.abs().max(1.0) / tf,
        "{p}: end rate {}",
        e.rate
    );
    if end_acc_zero {
        assert_eq!(s.acceleration, 0.0, "{p}: start acceleration");
        assert!(
            e.acceleration.abs() < 1e-12 * d.abs() / (tf * tf),
            "{p}: end acc"
        );
    }
}

/// Left and right limits at `ts` (s): returns (left, right).
pub fn limits(p: Profile, d: f64, tf: f64, ts: f64) -> (JointReference, JointReference) {
    let h = 1e-10 * tf;
    (at(p, d, tf, ts - h), at(p, d, tf, ts + h))
}

/// Peak |acceleration| sampled at `n + 1` points (rad/s^2).
pub fn sampled_peak(p: Profile, d: f64, tf: f64, n: usize) -> f64 {
    (0..=n)
        .map(|k| at(p, d, tf, tf * k as f64 / n as f64).acceleration.abs())
        .fold(0.0, f64::max)
}

/// rate = d angle/dt and acceleration = d rate/dt by central differences at
/// `n` interior points, skipping those within `2h` of any `switch` (s).
pub fn derivatives(p: Profile, d: f64, tf: f64, switches: &[f64], n: usize) {
    let h = 1e-5 * tf;
    let scale_v = d.abs() / tf;
    let scale_a = d.abs() / (tf * tf);
    for k in 1..n {
        let t = tf * k as f64 / n as f64;
        if switches.iter().any(|s| (t - s).abs() < 2.0 * h) {
            continue;
        }
        let (m, c, pl) = (at(p, d, tf, t - h), at(p, d, tf, t), at(p, d, tf, t + h));
        let v = (pl.angle - m.angle) / (2.0 * h);
        let a = (pl.rate - m.rate) / (2.0 * h);
        assert!(
            (v - c.rate).abs() < 1e-7 * scale_v,
            "{p} t={t}: rate {} vs {v}",
            c.rate
        );
        assert!(
            (a - c.acceleration).abs() < 1e-6 * scale_a,
            "{p} t={t}: acceleration {} vs {a}",
            c.acceleration
        );
    }
}
