//! Cancellation-free combinations of hyperbolic and circular functions.
//!
//! The cantilever shapes are built from `cosh x -/+ cos x` and `sinh x -/+ sin x`.
//! Near `x = 0` the differences lose all their digits if computed naively
//! (`sinh x - sin x ~ x^3 / 3`), and for large `x` the hyperbolic parts overflow
//! (`cosh 710 = inf`) or swamp the circular ones. This file gives the pieces
//! in forms that keep full relative accuracy:
//!
//! - small arguments: Taylor series / half-angle identities;
//! - large arguments: everything multiplied by `exp(-x)` ("scaled" values).
//!
//! All arguments are dimensionless (`x = beta y`).

/// Below this argument the series / half-angle forms are used.
pub(crate) const SMALL_ARG: f64 = 1.0;

/// `cosh x - cos x = 2 sinh^2(x/2) + 2 sin^2(x/2)`: a sum of two non-negative
/// terms, accurate to round-off for every `x` (overflows only where `cosh` does).
pub(crate) fn cosh_minus_cos(x: f64) -> f64 {
    let (sh, s) = ((0.5 * x).sinh(), (0.5 * x).sin());
    2.0 * (sh * sh + s * s)
}

/// `cosh x + cos x`, no cancellation for `x >= 0` (it is >= 1 + cos x + x^2/2 > 0).
pub(crate) fn cosh_plus_cos(x: f64) -> f64 {
    x.cosh() + x.cos()
}

/// `sinh x + sin x`, no cancellation for `x >= 0`.
pub(crate) fn sinh_plus_sin(x: f64) -> f64 {
    x.sinh() + x.sin()
}

/// `sinh x - sin x = 2 (x^3/3! + x^7/7! + x^11/11! + ...)`; the series is summed
/// for `|x| < 2`, where the direct difference would cancel.
pub(crate) fn sinh_minus_sin(x: f64) -> f64 {
    if x.abs() >= 2.0 {
        return x.sinh() - x.sin();
    }
    let x4 = x * x * x * x;
    let mut term = x * x * x / 6.0;
    let mut sum = term;
    let mut n = 3.0;
    for _ in 0..20 {
        term *= x4 / ((n + 1.0) * (n + 2.0) * (n + 3.0) * (n + 4.0));
        n += 4.0;
        sum += term;
        if term.abs() <= 0.25 * f64::EPSILON * sum.abs() {
            break;
        }
    }
    2.0 * sum
}

/// `1 - cosh x cos x`, accurate near `x = 0` (where it is `x^4 / 6`):
/// with `u = x/2`, `1 - cosh x cos x = 4 sinh^2 u sin^2 u - 2 (sinh u - sin u)(sinh u + sin u)`.
pub(crate) fn one_minus_cosh_cos(x: f64) -> f64 {
    let u = 0.5 * x;
    let (sh, s) = (u.sinh(), u.sin());
    4.0 * sh * sh * s * s - 2.0 * sinh_minus_sin(u) * (sh + s)
}

/// `exp(-x) cosh x = (1 + exp(-2x)) / 2`, finite for all `x >= 0`.
pub(crate) fn scaled_cosh(x: f64) -> f64 {
    0.5 * (1.0 + (-2.0 * x).exp())
}

/// `exp(-x) sinh x = -expm1(-2x) / 2`, finite and accurate for all `x >= 0`.
pub(crate) fn scaled_sinh(x: f64) -> f64 {
    -0.5 * (-2.0 * x).exp_m1()
}

/// `(a / (1 + a), 1 / (1 + a))` for `a >= 0` (possibly `+inf`), without overflow.
pub(crate) fn load_weights(a: f64) -> (f64, f64) {
    if a > 1.0 {
        let r = 1.0 / a;
        (1.0 / (1.0 + r), r / (1.0 + r))
    } else {
        (a / (1.0 + a), 1.0 / (1.0 + a))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference by plain Taylor series of sinh and sin separately, summed in
    /// an order that is exact enough for |x| <= 0.5 when compared to the
    /// analytic leading term.
    #[test]
    fn sinh_minus_sin_small_and_continuous() {
        for &x in &[1e-8_f64, 1e-4, 1e-2, 0.3] {
            let lead = x.powi(3) / 3.0 + x.powi(7) / 2520.0 + x.powi(11) / 19_958_400.0;
            let v = sinh_minus_sin(x);
            assert!((v - lead).abs() <= 1e-15 * lead, "x = {x}: {v} vs {lead}");
        }
        // continuity at the switch x = 2 (direct difference is accurate there)
        let below = sinh_minus_sin(2.0 - 1e-12);
        let above = sinh_minus_sin(2.0);
        assert!((below - above).abs() < 1e-11, "{below} vs {above}");
        assert!((sinh_minus_sin(1.5) - (1.5f64.sinh() - 1.5f64.sin())).abs() < 1e-15);
    }

    #[test]
    fn half_angle_forms_match_direct_values() {
        for &x in &[0.5_f64, 1.0, 3.0, 7.0, 15.0] {
            let direct = x.cosh() - x.cos();
            assert!((cosh_minus_cos(x) - direct).abs() <= 1e-14 * direct.abs());
            let d2 = 1.0 - x.cosh() * x.cos();
            assert!(
                (one_minus_cosh_cos(x) - d2).abs() <= 1e-13 * x.cosh(),
                "x = {x}: {} vs {d2}",
                one_minus_cosh_cos(x)
            );
        }
        // small x: 1 - cosh x cos x = x^4/6 - x^8/2520 + ...
        for &x in &[1e-6_f64, 1e-3, 0.05] {
            let lead = x.powi(4) / 6.0 - x.powi(8) / 2520.0;
            let v = one_minus_cosh_cos(x);
            assert!((v - lead).abs() <= 1e-14 * lead, "x = {x}: {v} vs {lead}");
            let c1 = x * x + x.powi(6) / 360.0;
            assert!((cosh_minus_cos(x) - c1).abs() <= 1e-15 * c1);
        }
    }

    #[test]
    fn scaled_hyperbolics_and_weights() {
        for &x in &[0.0_f64, 1e-9, 0.7, 20.0, 800.0] {
            let e = (-x).exp();
            if x < 700.0 {
                assert!((scaled_cosh(x) - e * x.cosh()).abs() <= 1e-15);
                assert!((scaled_sinh(x) - e * x.sinh()).abs() <= 1e-15 * (1.0 + x));
            }
            assert!(scaled_cosh(x).is_finite() && scaled_sinh(x).is_finite());
        }
        assert!((scaled_sinh(1e-9) - (1e-9 - 1e-18)).abs() < 1e-24);
        assert_eq!(load_weights(0.0), (0.0, 1.0));
        assert_eq!(load_weights(f64::INFINITY), (1.0, 0.0));
        let (a, b) = load_weights(3.0);
        assert!((a - 0.75).abs() < 1e-16 && (b - 0.25).abs() < 1e-16);
    }
}
