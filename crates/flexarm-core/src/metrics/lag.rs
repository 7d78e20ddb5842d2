//! Lag: the time shift that best aligns a joint's response with its reference.
//!
//! ## Definition
//!
//! For a shift `tau` (s) let
//!
//! ```text
//! J(tau) = sqrt( mean over samples k with t0 <= t[k] <= t0 + T of
//!                (theta[k] - theta_ref(t[k] - tau))^2 )          (rad)
//! ```
//!
//! where `theta_ref(.)` is the sampled reference interpolated linearly
//! between samples and held at its first and last samples outside the record
//! (a reference that starts at rest before the record and holds its goal
//! after it), `t0` the start of the move and `T` its duration. The lag is the
//! `tau` in `[0, tau_max]` minimizing `J` (`tau_max` defaults to `T`), and
//! `J` there is reported as the residual RMS error. A lag of 0 means the
//! response is best aligned with the reference unshifted (a response that
//! leads is reported as 0).
//!
//! ## Method
//!
//! `J` is evaluated on a uniform grid of `tau` whose step is at most the
//! smallest sample interval (between 50 and 1000 grid intervals); the grid
//! minimum is then refined by golden-section search on the bracket formed by
//! its two neighbours, to `1e-9 tau_max`. (On the grid a shift is dropped as
//! soon as its partial sum of squares shows it cannot beat the best so far,
//! which changes no result.) This finds the global minimum on
//! the grid's resolution and converges within the bracket; the answer
//! resolves the true delay of a shifted copy to well within one sample step.

use super::series::Forward;
use super::{check_param, check_series, MetricsError};

/// The best-aligning time shift and the residual error there.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Lag {
    /// The shift `tau` minimizing the RMS of `theta(t) - theta_ref(t - tau)`
    /// over the move window (s, in `[0, tau_max]`).
    pub lag: f64,
    /// That RMS at the best shift (rad).
    pub rms_error: f64,
    /// The same RMS with no shift, `J(0)` (rad), for comparison.
    pub rms_error_unshifted: f64,
}

/// RMS of `theta[k] - theta_ref(t[k] - tau)` over the samples `window` (rad).
fn rms_at(t: &[f64], theta: &[f64], theta_ref: &[f64], window: &[usize], tau: f64) -> f64 {
    rms_below(t, theta, theta_ref, window, tau, f64::INFINITY).unwrap_or(f64::INFINITY)
}

/// [`rms_at`], or `None` as soon as it is sure not to be below `bound`: the sum of squares
/// only grows (each rounded addition of a non-negative term is monotone), so an RMS of the
/// partial sum at or above `bound` means the whole one is too. The sum is the one `rms_at`
/// forms, term by term in the same order, so a value returned has its bits.
fn rms_below(
    t: &[f64],
    theta: &[f64],
    theta_ref: &[f64],
    window: &[usize],
    tau: f64,
    bound: f64,
) -> Option<f64> {
    // The window's times increase, so the shifted queries do too.
    let mut reference = Forward::new(t, theta_ref);
    let len = window.len() as f64;
    let mut sum = 0.0;
    for (m, &k) in window.iter().enumerate() {
        let e = theta[k] - reference.at(t[k] - tau);
        sum += e * e;
        if m % 64 == 63 && (sum / len).sqrt() >= bound {
            return None;
        }
    }
    Some((sum / len).sqrt())
}

/// Golden-section minimization of `f` on `[a, b]` to width `tol`.
fn golden_section(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64, tol: f64) -> f64 {
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let mut c = b - r * (b - a);
    let mut d = a + r * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    while b - a > tol {
        if fc <= fd {
            (b, d, fd) = (d, c, fc);
            c = b - r * (b - a);
            fc = f(c);
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + r * (b - a);
            fd = f(d);
        }
    }
    0.5 * (a + b)
}

/// The lag of `theta` (rad) behind `theta_ref` (rad), both sampled at `t`
/// (s), over the move window `[t0, t0 + duration]` (s), searched in
/// `[0, tau_max]` (s; `None` means `duration`). See the module docs for the
/// definition. `None` when fewer than two samples fall in the window (too
/// short a record to align anything).
pub fn best_lag(
    t: &[f64],
    theta: &[f64],
    theta_ref: &[f64],
    t0: f64,
    duration: f64,
    tau_max: Option<f64>,
) -> Result<Option<Lag>, MetricsError> {
    check_series(t, &[("theta", theta), ("theta_ref", theta_ref)])?;
    check_param("t0", t0, false, "s")?;
    check_param("duration", duration, true, "s")?;
    let tau_max = tau_max.unwrap_or(duration);
    check_param("tau_max", tau_max, true, "s")?;
    let window: Vec<usize> = (0..t.len())
        .filter(|&k| t[k] >= t0 && t[k] <= t0 + duration)
        .collect();
    if window.len() < 2 {
        return Ok(None);
    }
    let min_dt = t
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min);
    let n = ((tau_max / min_dt).ceil() as usize).clamp(50, 1000);
    let j = |tau: f64| rms_at(t, theta, theta_ref, &window, tau);
    let step = tau_max / n as f64;
    let (mut i_best, mut j_best) = (0, f64::INFINITY);
    for i in 0..=n {
        // A shift whose RMS cannot beat the best so far is dropped part way.
        let v = rms_below(t, theta, theta_ref, &window, i as f64 * step, j_best);
        if let Some(v) = v.filter(|&v| v < j_best) {
            (i_best, j_best) = (i, v);
        }
    }
    let lo = i_best.saturating_sub(1) as f64 * step;
    let hi = ((i_best + 1).min(n)) as f64 * step;
    let mut lag = golden_section(j, lo, hi, 1e-9 * tau_max);
    let mut rms_error = j(lag);
    if j_best < rms_error {
        (lag, rms_error) = (i_best as f64 * step, j_best);
    }
    Ok(Some(Lag {
        lag,
        rms_error,
        rms_error_unshifted: j(0.0),
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trajectory::{Move, Profile};

    /// A reference move sampled at `dt`, and the same reference delayed by `delay`.
    fn delayed(profile: Profile, dt: f64, delay: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let m = Move::new([0.2, 0.0], [1.0, 0.0], 1.0, profile)
            .unwrap()
            .starting_at(0.5)
            .unwrap();
        let n = (3.0 / dt).round() as usize;
        let t: Vec<f64> = (0..=n).map(|k| k as f64 * dt).collect();
        let r: Vec<f64> = t.iter().map(|&x| m.reference(x).angle[0]).collect();
        let y: Vec<f64> = t.iter().map(|&x| m.reference(x - delay).angle[0]).collect();
        (t, r, y)
    }

    #[test]
    fn a_shift_is_dropped_only_when_its_rms_is_not_below_the_bound() {
        let (t, r, y) = delayed(Profile::Ramp, 1e-3, 0.0371);
        let window: Vec<usize> = (500..1500).collect();
        let (mut dropped, mut kept) = (0, 0);
        for i in 0..40 {
            let tau = 0.005 * i as f64;
            let full = rms_at(&t, &y, &r, &window, tau);
            for bound in [0.0, 0.5 * full, full, 1.5 * full, f64::INFINITY] {
                match rms_below(&t, &y, &r, &window, tau, bound) {
                    Some(v) => {
                        assert_eq!(v.to_bits(), full.to_bits(), "tau {tau}");
                        kept += 1;
                    }
                    None => {
                        assert!(full >= bound, "tau {tau}: {full} dropped at {bound}");
                        dropped += 1;
                    }
                }
            }
        }
        assert!(dropped > 40 && kept > 40, "dropped {dropped}, kept {kept}");
    }

    #[test]
    fn recovers_the_delay_of_a_shifted_copy() {
        for profile in Profile::ALL {
            for (dt, delay) in [(1e-3, 0.0371), (5e-3, 0.1234), (2e-3, 0.0)] {
                let (t, r, y) = delayed(profile, dt, delay);
                let lag = best_lag(&t, &y, &r, 0.5, 1.0, None).unwrap().unwrap();
                assert!(
                    (lag.lag - delay).abs() < dt,
                    "{profile} dt={dt}: lag {} vs {delay}",
                    lag.lag
                );
                // the residual is interpolation error only, tiny next to the unshifted one
                assert!(lag.rms_error < 1e-3 * lag.rms_error_unshifted.max(1e-3));
                if delay > 0.0 {
                    assert!(lag.rms_error_unshifted > 1e-3);
                }
            }
        }
    }

    #[test]
    fn a_delay_on_the_grid_is_recovered_closely() {
        let (t, r, y) = delayed(Profile::Quintic, 1e-3, 0.05);
        let lag = best_lag(&t, &y, &r, 0.5, 1.0, None).unwrap().unwrap();
        assert!((lag.lag - 0.05).abs() < 1e-6, "lag {}", lag.lag);
        assert!(lag.rms_error < 1e-9);
    }

    #[test]
    fn golden_section_finds_a_parabola_minimum() {
        let x = golden_section(|x| (x - 0.3).powi(2), 0.0, 1.0, 1e-12);
        assert!((x - 0.3).abs() < 1e-9);
    }

    #[test]
    fn too_short_a_window_gives_none_and_bad_inputs_error() {
        let t = [0.0, 1.0, 2.0];
        let y = [0.0, 1.0, 1.0];
        assert_eq!(best_lag(&t, &y, &y, 0.2, 0.5, None).unwrap(), None);
        assert!(best_lag(&t, &y, &y, 0.0, -1.0, None).is_err());
        assert!(best_lag(&t, &y[..2], &y, 0.0, 1.0, None).is_err());
    }
}
