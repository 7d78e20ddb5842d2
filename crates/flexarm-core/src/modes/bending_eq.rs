//! Dimensionless bending eigenproblem of a cantilever with a rigid tip body:
//! the frequency equation, its roots, and the un-normalized shape
//! `W(xi) = (cosh xi - cos xi) - s (sinh xi - sin xi)`, `xi = beta y`.
//!
//! The loads enter only through `mu = M_t / (rho_a l)` and `j = J_t / (rho_a l^3)`
//! (both dimensionless, >= 0, any finite size). The frequency equation
//! (see the module docs of [`super`] for its derivation) is evaluated as
//!
//! ```text
//! F(lambda) = [P + a' Q - b' R + a' b' T] / cosh(lambda),   a' = mu lambda, b' = j lambda^3
//! P = 1 + ch c,  Q = c sh - s ch,  R = sh c + s ch,  T = 1 - ch c
//! ```
//!
//! divided further by `(1 + a')(1 + b') > 0`, which does not move its roots but keeps
//! every term O(1) for huge loads (no overflow even for `mu = j = 1e300`). For
//! `lambda >= 1` the division by `cosh` is done analytically (`sech`, `tanh`), so
//! nothing overflows for large `lambda`; for `lambda < 1` the terms that cancel
//! (`Q ~ -2 lambda^3 / 3`, `T ~ lambda^4 / 6`) use the half-angle / series forms of
//! [`super::trig`].

use super::trig::{
    cosh_minus_cos, cosh_plus_cos, load_weights, one_minus_cosh_cos, scaled_cosh, scaled_sinh,
    sinh_minus_sin, sinh_plus_sin, SMALL_ARG,
};

/// Dimensionless tip loads of the bending problem.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct TipLoad {
    /// `mu = M_t / (rho_a l)`, tip mass over beam mass.
    pub mu: f64,
    /// `j = J_t / (rho_a l^3)`, tip rotary inertia over `rho_a l^3`.
    pub j: f64,
}

impl TipLoad {
    /// No tip body: the clamped-free cantilever.
    pub const FREE: TipLoad = TipLoad { mu: 0.0, j: 0.0 };

    fn is_free(&self) -> bool {
        self.mu == 0.0 && self.j == 0.0
    }
}

/// The scaled frequency function `F(lambda)` (see the file docs); its positive
/// roots are the eigenvalues `lambda_k = beta_k l`. `F(0) = 2 > 0`.
pub(crate) fn frequency_function(lambda: f64, load: TipLoad) -> f64 {
    let (a, a1) = load_weights(load.mu * lambda); // a = mu l / (1 + mu l), a1 = 1 - a
    let (b, b1) = load_weights(load.j * lambda * lambda * lambda);
    let (p, q, r, t) = if lambda < SMALL_ARG {
        let (ch, sh, c, s) = (lambda.cosh(), lambda.sinh(), lambda.cos(), lambda.sin());
        let q = 0.5
            * (cosh_plus_cos(lambda) * sinh_minus_sin(lambda)
                - cosh_minus_cos(lambda) * sinh_plus_sin(lambda));
        (
            (1.0 + ch * c) / ch,
            q / ch,
            (sh * c + s * ch) / ch,
            one_minus_cosh_cos(lambda) / ch,
        )
    } else {
        let e = (-lambda).exp();
        let sech = e / scaled_cosh(lambda);
        let th = lambda.tanh();
        let (c, s) = (lambda.cos(), lambda.sin());
        (sech + c, c * th - s, th * c + s, sech - c)
    };
    a1 * b1 * p + a * b1 * q - a1 * b * r + a * b * t
}

/// Shape coefficient of one eigenvalue: `W = C1(xi) - s S1(xi)` with
/// `C1 = cosh - cos`, `S1 = sinh - sin`, plus `q = (1 - s) exp(lambda)`, which the
/// large-argument evaluation needs (for large `lambda`, `1 - s ~ exp(-lambda)` and
/// must not be formed as a difference).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ShapeCoeff {
    /// Eigenvalue `lambda = beta l`.
    pub lambda: f64,
    /// `s = -C/A`, ratio of the `sinh - sin` to the `cosh - cos` coefficient.
    pub s: f64,
    /// `(1 - s) exp(lambda)`; only used (and only computed) for `lambda >= 1`.
    pub q: f64,
}

impl ShapeCoeff {
    /// Coefficients at an eigenvalue `lambda`.
    ///
    /// For the free tip the contract's `s = (cosh + cos)/(sinh + sin)` (moment
    /// condition) is used; with a tip body the shear condition
    /// `(S1 + mu lambda C1) A' + (C2 + mu lambda S1) = 0` is used, whose second entry is
    /// positive for every `lambda > 0`, so `s` is always well defined.
    pub(crate) fn new(lambda: f64, load: TipLoad) -> ShapeCoeff {
        let (a, a1) = load_weights(load.mu * lambda);
        if lambda < SMALL_ARG {
            let s = if load.is_free() {
                cosh_plus_cos(lambda) / sinh_plus_sin(lambda)
            } else {
                let (s1, c1) = (sinh_minus_sin(lambda), cosh_minus_cos(lambda));
                (a1 * s1 + a * c1) / (a1 * cosh_plus_cos(lambda) + a * s1)
            };
            return ShapeCoeff {
                lambda,
                s,
                q: (1.0 - s) * lambda.exp(),
            };
        }
        let e = (-lambda).exp();
        let (c, sn) = (lambda.cos(), lambda.sin());
        let (ech, esh) = (scaled_cosh(lambda), scaled_sinh(lambda));
        // exp(-lambda) times C1, S1, C2, S2
        let (c1, s1, c2, s2) = (ech - c * e, esh - sn * e, ech + c * e, esh + sn * e);
        let (s, q) = if load.is_free() {
            // 1 - s = (S2 - C2)/S2, S2 - C2 = sin - cos - exp(-lambda)
            (c2 / s2, (sn - c - e) / s2)
        } else {
            // 1 - s = [(C2 - S1) - mu lambda (C1 - S1)] / (C2 + mu lambda S1),
            // C2 - S1 = exp(-lambda) + cos + sin, C1 - S1 = exp(-lambda) + sin - cos
            let den = a1 * c2 + a * s1;
            (
                (a1 * s1 + a * c1) / den,
                (a1 * (e + c + sn) - a * (e + sn - c)) / den,
            )
        };
        ShapeCoeff { lambda, s, q }
    }

    /// `[W, W', W'', W''']` (derivatives with respect to `xi`) at `xi` in `[0, lambda]`.
    pub(crate) fn eval(&self, xi: f64) -> [f64; 4] {
        let s = self.s;
        if xi < SMALL_ARG {
            let (c1, s1) = (cosh_minus_cos(xi), sinh_minus_sin(xi));
            let (c2, s2) = (cosh_plus_cos(xi), sinh_plus_sin(xi));
            return [c1 - s * s1, s2 - s * c1, c2 - s * s2, s1 - s * c2];
        }
        // cosh xi - s sinh xi = ((1 - s) e^xi + (1 + s) e^-xi) / 2, with
        // (1 - s) e^xi = q e^(xi - lambda): no overflow, no cancellation.
        let up = self.q * (xi - self.lambda).exp();
        let down = (1.0 + s) * (-xi).exp();
        let (hp, hm) = (0.5 * (up + down), 0.5 * (up - down));
        let (c, sn) = (xi.cos(), xi.sin());
        [
            hp - c + s * sn,
            hm + sn + s * c,
            hp + c - s * sn,
            hm - sn - s * c,
        ]
    }
}

/// First `n` roots of [`frequency_function`], ascending.
///
/// All roots exceed the Dunkerley bound `lambda_1^4 >= 1 / (1/12 + mu/3 + j)`
/// (`1/12 = sum_k lambda_k^-4` of the clamped-free beam, `mu/3` and `j` the
/// flexibilities of the tip mass and inertia), and by Rayleigh's min-max principle
/// (a tip body only adds kinetic energy) `lambda_k <= lambda_k(clamped-free)
/// < (k - 1/2) pi + 0.31`. The scan runs over that interval with steps of at most
/// 1 % of `lambda` (and 0.01), refining up to 8 times if fewer than `n` sign
/// changes are seen.
pub(crate) fn eigenvalues(n: usize, load: TipLoad) -> Option<Vec<f64>> {
    if n == 0 {
        return Some(Vec::new());
    }
    let inv = 1.0 / 12.0 + load.mu / 3.0 + load.j;
    let start = 0.9 * inv.recip().sqrt().sqrt();
    let end = (n as f64 - 0.5) * std::f64::consts::PI + 0.35;
    let f = |x: f64| frequency_function(x, load);
    let (mut h_abs, mut h_rel) = (0.01, 0.01);
    for _ in 0..8 {
        match super::roots::scan_roots(f, start, end, n, h_abs, h_rel) {
            Ok(r) if r.len() == n => return Some(r),
            Ok(_) => {
                h_abs *= 0.25;
                h_rel *= 0.25;
            }
            Err(_) => return None,
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn free_function_is_sech_plus_cos() {
        for &x in &[0.1_f64, 0.9, 1.0, 1.8, 5.0, 30.0] {
            let direct = 1.0 / x.cosh() + x.cos();
            let v = frequency_function(x, TipLoad::FREE);
            assert!((v - direct).abs() < 1e-15, "x = {x}: {v} vs {direct}");
        }
        assert!(frequency_function(1e3, TipLoad::FREE).is_finite());
    }

    #[test]
    fn branches_agree_at_the_switch() {
        for &(mu, j) in &[(0.5, 0.1), (1e6, 1e6), (0.0, 3.0), (7.0, 0.0)] {
            let load = TipLoad { mu, j };
            let lo = frequency_function(SMALL_ARG * (1.0 - 1e-15), load);
            let hi = frequency_function(SMALL_ARG, load);
            assert!((lo - hi).abs() < 1e-13, "mu = {mu}, j = {j}: {lo} vs {hi}");
        }
    }

    #[test]
    fn shape_branches_agree_at_the_switch() {
        for &(mu, j) in &[(0.0, 0.0), (2.0, 0.1)] {
            let load = TipLoad { mu, j };
            let lam = eigenvalues(3, load).unwrap()[2];
            let c = ShapeCoeff::new(lam, load);
            let lo = c.eval(SMALL_ARG * (1.0 - 1e-15));
            let hi = c.eval(SMALL_ARG);
            for i in 0..4 {
                assert!((lo[i] - hi[i]).abs() < 1e-13, "{i}: {lo:?} vs {hi:?}");
            }
        }
    }
}
