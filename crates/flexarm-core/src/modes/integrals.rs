//! Modal integrals of the bending and torsion fields: everything the energies
//! (`docs/model.md` section 4) need from the shapes.
//!
//! Bending: the kinetic energy of `rho_a |dp/dt|^2` over a link is a quadratic form
//! in the coefficients of the basis `[1, y, phi_1, .., phi_K]` (rigid translation,
//! rigid rotation times `y`, elastic deflection), so the Gram matrix of that basis,
//! the curvature matrix and the tip slopes are all that is needed. Torsion: the basis
//! `[1, gamma_1, .., gamma_K]` (the rigid angular rate about the link axis and the
//! elastic twist rates) and the twist-rate matrix.
//!
//! All matrices are symmetric by construction (each entry is computed once and
//! mirrored).

use super::{BendingModes, Quadrature, TorsionModes};
use nalgebra::DMatrix;

/// Modal integrals of a bending field (the energies need only these).
#[derive(Clone, Debug, PartialEq)]
pub struct BendingIntegrals {
    /// (K+2)x(K+2) Gram matrix `G[a][b] = int_0^l b_a(y) b_b(y) dy` over the basis
    /// `b = [1, y, phi_1, .., phi_K]` (units m^(1 + p_a + p_b), where `p = 0` for
    /// `1` and the shapes and `p = 1` for `y`; no `rho_a` factor).
    pub gram: DMatrix<f64>,
    /// KxK: `int_0^l phi_j'' phi_k'' dy` (1/m^3); times `EI` the stiffness matrix.
    pub curvature: DMatrix<f64>,
    /// `phi_k'(l)` (1/m), the tip slope of each shape.
    pub tip_slope: Vec<f64>,
}

/// Modal integrals of a torsion field.
#[derive(Clone, Debug, PartialEq)]
pub struct TorsionIntegrals {
    /// (K+1)x(K+1) Gram matrix over the basis `[1, gamma_1, .., gamma_K]` (m; no
    /// `rho_ip` factor).
    pub gram: DMatrix<f64>,
    /// KxK: `int_0^l gamma_j' gamma_k' dy` (1/m); times `GJ` the stiffness matrix.
    pub twist_rate: DMatrix<f64>,
}

/// Symmetric matrix `int f_a f_b` from basis values tabulated at the nodes
/// (`table[i][a]` = value of basis function `a` at node `i`).
fn gram_from_table(q: &Quadrature, table: &[Vec<f64>], size: usize) -> DMatrix<f64> {
    let mut g = DMatrix::zeros(size, size);
    for a in 0..size {
        for b in a..size {
            let v: f64 = table
                .iter()
                .zip(q.weights())
                .map(|(row, w)| w * row[a] * row[b])
                .sum();
            g[(a, b)] = v;
            g[(b, a)] = v;
        }
    }
    g
}

impl BendingModes {
    /// The modal integrals of these shapes with the rule `q`. `q` should span the
    /// same length as the shapes (nodes beyond the link give NaN entries).
    pub fn integrals(&self, q: &Quadrature) -> BendingIntegrals {
        let k = self.len();
        let mut values = Vec::with_capacity(q.nodes());
        let mut curv = Vec::with_capacity(q.nodes());
        for &y in q.points() {
            let mut row = Vec::with_capacity(k + 2);
            row.push(1.0);
            row.push(y);
            let mut crow = Vec::with_capacity(k);
            for m in 0..k {
                let [phi, _, d2] = self.eval(m, y);
                row.push(phi);
                crow.push(d2);
            }
            values.push(row);
            curv.push(crow);
        }
        BendingIntegrals {
            gram: gram_from_table(q, &values, k + 2),
            curvature: gram_from_table(q, &curv, k),
            tip_slope: (0..k).map(|m| self.eval(m, self.length())[1]).collect(),
        }
    }
}

impl TorsionModes {
    /// The modal integrals of these shapes with the rule `q` (same length as the
    /// shapes; nodes beyond the link give NaN entries).
    pub fn integrals(&self, q: &Quadrature) -> TorsionIntegrals {
        let k = self.len();
        let mut values = Vec::with_capacity(q.nodes());
        let mut rates = Vec::with_capacity(q.nodes());
        for &y in q.points() {
            let mut row = Vec::with_capacity(k + 1);
            row.push(1.0);
            let mut rrow = Vec::with_capacity(k);
            for m in 0..k {
                let [g, d1] = self.eval(m, y);
                row.push(g);
                rrow.push(d1);
            }
            values.push(row);
            rates.push(rrow);
        }
        TorsionIntegrals {
            gram: gram_from_table(q, &values, k + 1),
            twist_rate: gram_from_table(q, &rates, k),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::DEFAULT_QUADRATURE_NODES;
    use super::*;

    fn rel_diff(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
        (a - b).amax() / a.amax()
    }

    #[test]
    fn default_nodes_converged_for_six_modes() {
        let l = 0.9;
        let q1 = Quadrature::new(l, DEFAULT_QUADRATURE_NODES).unwrap();
        let q2 = Quadrature::new(l, 2 * DEFAULT_QUADRATURE_NODES).unwrap();
        let sets = [
            BendingModes::clamped_free(l, 6).unwrap(),
            BendingModes::clamped_loaded(l, 2.0, 0.7, 0.01, 6).unwrap(),
        ];
        for b in &sets {
            let (i1, i2) = (b.integrals(&q1), b.integrals(&q2));
            let (dg, dc) = (
                rel_diff(&i1.gram, &i2.gram),
                rel_diff(&i1.curvature, &i2.curvature),
            );
            assert!(
                dg < 1e-13,
                "bending gram: {DEFAULT_QUADRATURE_NODES} vs {} nodes differ by {dg:e}",
                2 * DEFAULT_QUADRATURE_NODES
            );
            assert!(dc < 1e-13, "bending curvature differs by {dc:e}");
            // entry-wise relative check as well, on the diagonal
            for m in 0..8 {
                let (a, c) = (i1.gram[(m, m)], i2.gram[(m, m)]);
                assert!(
                    (a - c).abs() <= 1e-13 * c.abs(),
                    "gram[{m}][{m}]: {a} vs {c}"
                );
            }
        }
        // the comparison can fail: 16 nodes are visibly short of converged for 6 modes
        // (measured 1.4e-7 on the Gram matrix), 24 are already at round-off (3e-16)
        let b = &sets[0];
        let coarse = b.integrals(&Quadrature::new(l, 16).unwrap());
        let fine = b.integrals(&Quadrature::new(l, 24).unwrap());
        let reference = b.integrals(&q2);
        assert!(rel_diff(&reference.gram, &coarse.gram) > 1e-9);
        assert!(rel_diff(&reference.gram, &fine.gram) < 1e-14);
        let t = TorsionModes::clamped_loaded(l, 0.3, 0.05, 6).unwrap();
        let (t1, t2) = (t.integrals(&q1), t.integrals(&q2));
        assert!(rel_diff(&t1.gram, &t2.gram) < 1e-13);
        assert!(rel_diff(&t1.twist_rate, &t2.twist_rate) < 1e-13);
    }

    #[test]
    fn closed_form_integrals() {
        let l = 1.3;
        let q = Quadrature::new(l, DEFAULT_QUADRATURE_NODES).unwrap();
        let b = BendingModes::clamped_free(l, 6).unwrap();
        let i = b.integrals(&q);
        assert!((i.gram[(0, 0)] - l).abs() < 1e-15);
        assert!((i.gram[(0, 1)] - l * l / 2.0).abs() < 1e-15);
        assert!((i.gram[(1, 1)] - l * l * l / 3.0).abs() < 1e-15);
        for (k, &lam) in b.eigenvalues().iter().enumerate() {
            // With the textbook shape X (X(l) = 2 (-1)^(k+1)): int X^2 = l, int X''^2 = beta^4 l,
            // int X = 2 s l / lambda, int y X = 2 l^2 / lambda^2. Tip-normalized phi = X / X(l).
            let tip = 2.0 * if k % 2 == 0 { 1.0 } else { -1.0 };
            let s = (lam.cosh() + lam.cos()) / (lam.sinh() + lam.sin());
            let beta = lam / l;
            let checks = [
                (i.gram[(k + 2, k + 2)], l / (tip * tip), "int phi^2"),
                (
                    i.curvature[(k, k)],
                    beta.powi(4) * l / (tip * tip),
                    "int phi''^2",
                ),
                (i.gram[(0, k + 2)], 2.0 * s * l / lam / tip, "int phi"),
                (
                    i.gram[(1, k + 2)],
                    2.0 * l * l / (lam * lam) / tip,
                    "int y phi",
                ),
            ];
            for (v, exact, what) in checks {
                assert!(
                    (v - exact).abs() <= 2e-13 * exact.abs(),
                    "mode {k}: {what} = {v}, exact {exact}"
                );
            }
            // orthogonality of the clamped-free shapes
            for m in 0..k {
                assert!(i.gram[(k + 2, m + 2)].abs() < 1e-13, "int phi_{k} phi_{m}");
                assert!(i.curvature[(k, m)].abs() < 1e-12 * i.curvature[(k, k)]);
            }
        }
        let t = TorsionModes::clamped_free(l, 4).unwrap();
        let ti = t.integrals(&q);
        for k in 0..4 {
            let beta = t.eigenvalues()[k] / l;
            assert!(
                (ti.gram[(k + 1, k + 1)] - l / 2.0).abs() < 1e-14,
                "int gamma^2"
            );
            assert!((ti.twist_rate[(k, k)] - beta * beta * l / 2.0).abs() < 1e-13 * beta * beta);
            // int_0^l gamma_k = (-1)^k / beta (tip-normalized sign)
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            assert!((ti.gram[(0, k + 1)] - sign / beta).abs() < 1e-14);
        }
    }
}
