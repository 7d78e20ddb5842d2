//! The two high-order explicit pairs at tight tolerances, and the measured cause of `vern8`'s
//! step count there: the local error of one step against the analytic oscillator.

use super::problems::{linspace, Oscillator};
use crate::integrate::{integrate, Method, SolverOptions};

/// Error of one step of size `h` (s) from `x0 = [1, 0]`, scaled by the amplitudes. The
/// tolerances are loose, so the first step is accepted as it is.
fn one_step_error(osc: &Oscillator, m: Method, h: f64) -> f64 {
    let opts = SolverOptions {
        initial_step: Some(h),
        ..SolverOptions::with_tolerances(0.5, 0.5)
    };
    let s = integrate(osc, m, &[1.0, 0.0], &[0.0, h], &opts).unwrap();
    assert!(s.status.is_complete(), "{m}: {:?}", s.status);
    assert_eq!(s.stats.steps, 1, "{m}: one step expected");
    osc.scaled_error(h, s.states.last().unwrap())
}

/// An order-p method's local error falls as `(h w)^(p+1)`; the order-9 pair reaches the
/// rounding level. The crate's Verner 8(7) does not: its weights reach 1.5e4, and in double
/// precision its order conditions 2 and 3 are off by 1.1e-10 and 1.8e-11, which leaves a
/// local error of about 1e-10 (h w)^2 (measured 3.0e-12 at h w = 0.1 and 3.2e-13 at 0.05,
/// where an eighth-order step would give 1e-16). If a crate release fixes the coefficients,
/// this test fails and the `vern8` notes in `docs/integrators.md` and `method.rs` must change.
#[test]
fn local_error_order_of_the_high_order_pairs() {
    let osc = Oscillator::undamped(10.0);
    let err = |m: Method, hw: f64| one_step_error(&osc, m, hw / osc.w);
    let (v9_coarse, v9_fine) = (err(Method::Vern9, 0.4), err(Method::Vern9, 0.1));
    println!("vern9 one-step error: {v9_coarse:.2e} at h w = 0.4, {v9_fine:.2e} at 0.1");
    assert!(v9_coarse < 1e-11, "vern9 at h w = 0.4: {v9_coarse:e}");
    assert!(v9_fine < 1e-15, "vern9 at h w = 0.1: {v9_fine:e}");
    let v8: Vec<f64> = [0.4, 0.1, 0.05].map(|hw| err(Method::Vern8, hw)).to_vec();
    println!("vern8 one-step error at h w = 0.4, 0.1, 0.05: {v8:?}");
    assert!(v8[0] < 1e-9, "vern8 at h w = 0.4: {:e}", v8[0]);
    assert!(
        v8[1] > 1e-13 && v8[2] > 1e-14,
        "vern8's low-order defect is gone ({v8:?}): update its documentation"
    );
}

/// Ten periods of the `w = 10` oscillator from rtol 1e-6 to 1e-12 (atol = rtol / 100): `vern9`
/// stays within 100 x rtol and its step count grows about as `rtol^(-1/9)` (measured 4.5 x
/// over the six decades on one period, where `vern8` needs 42 x and misses 1e-10 by 40 x).
#[test]
fn vern9_keeps_its_order_at_tight_tolerances() {
    let osc = Oscillator::undamped(10.0);
    let t_end = 10.0 * 2.0 * std::f64::consts::PI / osc.w;
    let t = linspace(0.0, t_end, 41);
    let mut steps = Vec::new();
    for rtol in [1e-6, 1e-8, 1e-10, 1e-12] {
        let opts = SolverOptions::with_tolerances(rtol, rtol * 1e-2);
        let s = integrate(&osc, Method::Vern9, &[1.0, 0.0], &t, &opts).unwrap();
        assert!(s.status.is_complete(), "rtol {rtol:e}: {:?}", s.status);
        let err = s
            .times
            .iter()
            .zip(&s.states)
            .map(|(&t, x)| osc.scaled_error(t, x))
            .fold(0.0, f64::max);
        println!(
            "vern9 rtol {rtol:e}: error {err:.2e} {}",
            s.stats.counts_line()
        );
        assert!(err < 100.0 * rtol, "rtol {rtol:e}: error {err:e}");
        steps.push(s.stats.steps);
    }
    // 1e6^(1/9) = 4.6; allow twice that
    assert!(
        steps[3] < 10 * steps[0],
        "steps {steps:?} grow faster than an order-9 method's"
    );
}
