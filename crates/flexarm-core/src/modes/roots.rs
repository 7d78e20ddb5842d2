//! Bracketed root finding: Brent's method on a sign-changing bracket, and a
//! grid scan that produces such brackets.
//!
//! # Why not a crate
//!
//! The candidates were `roots` 0.0.8 (`find_root_brent`) and `argmin`'s Brent.
//! `roots` follows the Wikipedia variant of Brent's method, returns the previous
//! iterate `c` (not the best end of the final bracket) when the bracket-width test
//! fires, and its convergence test also accepts `|f| < eps` in absolute terms,
//! which depends on how the frequency equation happens to be scaled; `argmin`
//! is a large optimization framework for a 60-line routine. So this file
//! implements Brent's original `zeroin` (R. P. Brent, *Algorithms for Minimization
//! without Derivatives*, 1973, ch. 4): inverse quadratic / secant steps with a
//! guaranteed bisection fallback, so it always converges on a valid bracket, to
//! `4 eps |x| + tol`. It is tested below on functions with known roots,
//! including roots at very small and very large `x` and at a bracket end.

/// Why a bracketed root search failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum RootFailure {
    /// `f(a)` and `f(b)` have the same sign (or one is NaN).
    NoSignChange,
    /// The iteration limit was reached (cannot happen for a continuous `f`).
    NoConvergence,
    /// `f` returned a non-finite value during a scan.
    NonFinite,
}

/// Brent's `zeroin`: a root of `f` in `[a, b]`, where `f(a)` and `f(b)` must
/// have opposite signs (or one of them be zero). `tol` is an absolute tolerance
/// on `x` added to the relative one `4 eps |x|`.
pub(crate) fn brent(f: impl Fn(f64) -> f64, a: f64, b: f64, tol: f64) -> Result<f64, RootFailure> {
    let (mut a, mut b) = (a, b);
    let (mut fa, mut fb) = (f(a), f(b));
    if fa == 0.0 {
        return Ok(a);
    }
    if fb == 0.0 {
        return Ok(b);
    }
    if !(fa.is_finite() && fb.is_finite()) || (fa > 0.0) == (fb > 0.0) {
        return Err(RootFailure::NoSignChange);
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..500 {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * tol;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 || fb == 0.0 {
            return Ok(b);
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                // secant step
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                // inverse quadratic interpolation
                let qa = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * qa * (qa - r) - (b - a) * (r - 1.0));
                q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * xm * q - (tol1 * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        fb = f(b);
        if !fb.is_finite() {
            return Err(RootFailure::NonFinite);
        }
    }
    Err(RootFailure::NoConvergence)
}

/// Scans `f` from `start` to `end` with steps `min(h_abs, h_rel x)` and returns
/// (at most) the first `n` roots, each refined by [`brent`]. A grid point where
/// `f` is exactly zero counts as a root. Fewer than `n` roots are returned if
/// the scan reaches `end` first (the caller then refines the grid: two roots in
/// one cell cancel their sign changes).
pub(crate) fn scan_roots(
    f: impl Fn(f64) -> f64,
    start: f64,
    end: f64,
    n: usize,
    h_abs: f64,
    h_rel: f64,
) -> Result<Vec<f64>, RootFailure> {
    let mut roots = Vec::with_capacity(n);
    let mut x = start;
    let mut fx = f(x);
    if !fx.is_finite() {
        return Err(RootFailure::NonFinite);
    }
    if fx == 0.0 && n > 0 {
        roots.push(x);
    }
    while roots.len() < n && x < end {
        let step = if x > 0.0 { h_abs.min(h_rel * x) } else { h_abs };
        let xn = (x + step).min(end);
        let fxn = f(xn);
        if !fxn.is_finite() {
            return Err(RootFailure::NonFinite);
        }
        if fxn == 0.0 {
            roots.push(xn);
        } else if fx != 0.0 && (fx > 0.0) != (fxn > 0.0) {
            roots.push(brent(&f, x, xn, 0.0)?);
        }
        x = xn;
        fx = fxn;
    }
    Ok(roots)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brent_finds_known_roots_to_round_off() {
        let r = brent(|x| x * x - 2.0, 0.0, 2.0, 0.0).unwrap();
        assert!((r - 2f64.sqrt()).abs() <= 4e-16, "{r}");
        let r = brent(|x| x.cos(), 1.0, 2.0, 0.0).unwrap();
        assert!((r - std::f64::consts::FRAC_PI_2).abs() <= 4e-16, "{r}");
        // tiny root: relative accuracy
        let r = brent(|x| x - 1e-9, 0.0, 1.0, 0.0).unwrap();
        assert!((r - 1e-9).abs() <= 1e-23, "{r}");
        // large root
        let r = brent(|x| (x - 1e6).tanh(), 0.0, 3e6, 0.0).unwrap();
        assert!((r - 1e6).abs() <= 1e-9, "{r}");
        // steep, almost discontinuous: bisection fallback still converges
        let r = brent(|x| (1e8 * (x - 0.3)).atan(), 0.0, 1.0, 0.0).unwrap();
        assert!((r - 0.3).abs() <= 1e-15, "{r}");
        // root at a bracket end
        assert_eq!(brent(|x| x - 1.0, 1.0, 3.0, 0.0), Ok(1.0));
    }

    #[test]
    fn brent_rejects_bad_brackets() {
        assert_eq!(
            brent(|x| x * x + 1.0, -1.0, 1.0, 0.0),
            Err(RootFailure::NoSignChange)
        );
        assert_eq!(
            brent(|_| f64::NAN, -1.0, 1.0, 0.0),
            Err(RootFailure::NoSignChange)
        );
    }

    #[test]
    fn scan_finds_first_n_roots_in_order() {
        let roots = scan_roots(|x| x.sin(), 0.5, 20.0, 4, 0.1, 0.1).unwrap();
        assert_eq!(roots.len(), 4);
        for (k, r) in roots.iter().enumerate() {
            let exact = (k + 1) as f64 * std::f64::consts::PI;
            assert!((r - exact).abs() < 1e-14, "root {k}: {r}");
        }
        // not enough roots before `end`
        let roots = scan_roots(|x| x.sin(), 0.5, 7.0, 4, 0.1, 0.1).unwrap();
        assert_eq!(roots.len(), 2);
        // a pair of roots inside one cell is missed by a coarse grid, found by a fine one
        let f = |x: f64| (x - 1.0) * (x - 1.001);
        assert_eq!(scan_roots(f, 0.0, 2.0, 2, 0.1, 1.0).unwrap().len(), 0);
        assert_eq!(scan_roots(f, 0.0, 2.0, 2, 1e-4, 1.0).unwrap().len(), 2);
        assert_eq!(
            scan_roots(|x| 1.0 / (x - 1.0), 0.0, 2.0, 1, 1.0, 1.0),
            Err(RootFailure::NonFinite)
        );
    }
}
