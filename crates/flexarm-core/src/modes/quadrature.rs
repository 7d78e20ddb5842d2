//! Gauss-Legendre quadrature on `[0, length]`.
//!
//! Nodes and weights on `[-1, 1]` come from the `gauss-quad` crate (Bogaert's
//! O(n) algorithm, accurate to a few ulp for every degree) and are mapped once to
//! `y = l (x + 1) / 2`, `w_y = l w_x / 2`. An `n`-node rule is exact for
//! polynomials of degree `2n - 1`; for the mode-shape integrands (entire
//! functions that grow like `exp(2 lambda y / l)` and oscillate like
//! `cos(2 lambda y / l)`) the error falls off faster than geometrically once
//! `n` exceeds about `lambda_max`.

use super::{check_positive, ModeError, DEFAULT_QUADRATURE_NODES};
use gauss_quad::legendre::GaussLegendre;
use std::num::NonZeroUsize;

/// A Gauss-Legendre rule on `[0, length]` (m).
#[derive(Clone, Debug, PartialEq)]
pub struct Quadrature {
    length: f64,
    /// node positions y_i (m), ascending
    points: Vec<f64>,
    /// weights w_i (m), summing to `length`
    weights: Vec<f64>,
}

impl Quadrature {
    /// An `nodes`-point Gauss-Legendre rule on `[0, length]`, `length` in m.
    ///
    /// Errors: `length` not finite and > 0, `nodes == 0`.
    pub fn new(length: f64, nodes: usize) -> Result<Self, ModeError> {
        let length = check_positive("integration length (m)", length)?;
        let degree = NonZeroUsize::new(nodes).ok_or(ModeError::NoQuadratureNodes)?;
        let rule = GaussLegendre::new(degree);
        let mut pairs: Vec<(f64, f64)> = rule
            .iter()
            .map(|&(x, w)| (0.5 * length * (x + 1.0), 0.5 * length * w))
            .collect();
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
        let (points, weights) = pairs.into_iter().unzip();
        Ok(Quadrature {
            length,
            points,
            weights,
        })
    }

    /// A rule with [`Quadrature::nodes_for_eigenvalue`]`(lambda_max)` nodes.
    pub fn for_eigenvalue(length: f64, lambda_max: f64) -> Result<Self, ModeError> {
        Self::new(length, Self::nodes_for_eigenvalue(lambda_max))
    }

    /// A node count (dimensionless) that integrates products of shapes with
    /// eigenvalues up to `lambda_max` (dimensionless) to round-off: at least
    /// [`DEFAULT_QUADRATURE_NODES`], and `1.5 lambda_max + 24` beyond that (the rule
    /// of thumb behind the default, which covers `lambda_6 = 17.28`). NaN or infinity gives the
    /// default.
    pub fn nodes_for_eigenvalue(lambda_max: f64) -> usize {
        let extra = (1.5 * lambda_max.max(0.0) + 24.0).ceil();
        if extra.is_finite() && extra < 1e6 {
            DEFAULT_QUADRATURE_NODES.max(extra as usize)
        } else if extra.is_finite() {
            1_000_000
        } else {
            DEFAULT_QUADRATURE_NODES
        }
    }

    /// Number of nodes (dimensionless count).
    pub fn nodes(&self) -> usize {
        self.points.len()
    }

    /// Length of the interval (m).
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Node positions `y_i` (m), ascending, inside `(0, length)`.
    pub fn points(&self) -> &[f64] {
        &self.points
    }

    /// Weights `w_i` (m); they sum to `length`.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// `int_0^l f(y) dy ~ sum_i w_i f(y_i)` (units of `f` times m).
    pub fn integrate(&self, f: impl Fn(f64) -> f64) -> f64 {
        self.points
            .iter()
            .zip(&self.weights)
            .map(|(&y, &w)| w * f(y))
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_for_polynomials_up_to_degree_2n_minus_1() {
        let l = 0.7;
        for n in [1usize, 2, 5, 16, DEFAULT_QUADRATURE_NODES] {
            let q = Quadrature::new(l, n).unwrap();
            assert_eq!(q.nodes(), n);
            for p in 0..(2 * n as i32) {
                let exact = l.powi(p + 1) / f64::from(p + 1);
                let v = q.integrate(|y| y.powi(p));
                assert!(
                    (v - exact).abs() <= 1e-14 * exact,
                    "n = {n}, degree {p}: {v} vs {exact}"
                );
            }
            assert!(q.points().iter().all(|&y| y > 0.0 && y < l));
        }
    }

    #[test]
    fn smooth_integrands_and_errors() {
        let q = Quadrature::new(2.0, 30).unwrap();
        let v = q.integrate(|y| (3.0 * y).exp());
        let exact = ((6.0f64).exp() - 1.0) / 3.0;
        assert!((v - exact).abs() < 1e-14 * exact, "{v} vs {exact}");
        assert_eq!(Quadrature::new(1.0, 0), Err(ModeError::NoQuadratureNodes));
        assert!(Quadrature::new(0.0, 4).is_err());
        assert!(Quadrature::new(f64::NAN, 4).is_err());
        assert!(Quadrature::new(-1.0, 4).is_err());
        assert_eq!(
            Quadrature::nodes_for_eigenvalue(16.0),
            DEFAULT_QUADRATURE_NODES
        );
        assert_eq!(Quadrature::nodes_for_eigenvalue(100.0), 174);
        assert_eq!(
            Quadrature::nodes_for_eigenvalue(f64::NAN),
            DEFAULT_QUADRATURE_NODES
        );
        assert_eq!(Quadrature::for_eigenvalue(1.0, 40.0).unwrap().nodes(), 84);
    }
}
