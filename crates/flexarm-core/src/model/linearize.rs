//! Linearization about a configuration with the joints locked.
//!
//! With theta1 and theta2 held, the elastic coordinates x obey
//! `M_ee xddot + K_ee x = 0` for small motions about the configuration, where
//! `M_ee` is the elastic block of M and `K_ee` the elastic block of the Hessian of
//! the potential energy (strain energy plus gravity), taken by AD. The natural
//! frequencies solve `K_ee v = omega^2 M_ee v`.

use nalgebra::{DMatrix, DVector, SymmetricEigen};
use num_dual::Dual64;

use super::dynamics::{Dynamics, DynamicsError};
use super::mass_bias::Terms;

/// Locked-joint linear model of the elastic coordinates.
#[derive(Clone, Debug)]
pub struct LockedLinearization {
    /// Elastic block of the mass matrix (SI per coordinate pair).
    pub mass: DMatrix<f64>,
    /// Elastic block of the potential's Hessian (SI per coordinate pair).
    pub stiffness: DMatrix<f64>,
    /// Natural frequencies, ascending (rad/s); a negative value -w flags an unstable
    /// direction with growth rate w (gravity stronger than stiffness).
    pub omega: Vec<f64>,
    /// Mode vectors (columns, M-normalized) in the elastic coordinates.
    pub vectors: DMatrix<f64>,
}

impl Dynamics {
    /// Elastic rows of the potential's gradient (gravity + strain, SI) and its Hessian
    /// with respect to the elastic coordinates, at q, by dual numbers.
    pub fn elastic_potential_derivatives(&self, q: &[f64]) -> (DVector<f64>, DMatrix<f64>) {
        let n = self.dof();
        let ne = n - 2;
        let mut terms = Terms::<Dual64>::new(n);
        let qd = vec![Dual64::from(0.0); n];
        let mut grad = DVector::zeros(ne);
        let mut hess = DMatrix::zeros(ne, ne);
        for j in 0..ne {
            let qs: Vec<Dual64> = (0..n)
                .map(|i| Dual64::new(q[i], if i == j + 2 { 1.0 } else { 0.0 }))
                .collect();
            self.terms(&qs, &qd, &mut terms);
            for i in 0..ne {
                hess[(i, j)] = terms.gravity[i + 2].eps + terms.elastic[i + 2].eps;
                grad[i] = terms.gravity[i + 2].re + terms.elastic[i + 2].re;
            }
        }
        (grad, hess)
    }

    /// Linearizes about the configuration `q` (elastic coordinates included) at rest.
    pub fn linearize_locked(&self, q: &[f64]) -> Result<LockedLinearization, DynamicsError> {
        let n = self.dof();
        let ne = n - 2;
        let (_, stiffness) = self.elastic_potential_derivatives(q);
        let mut terms = Terms::<f64>::new(n);
        self.terms(q, &vec![0.0; n], &mut terms);
        let mass = terms.mass.view((2, 2), (ne, ne)).into_owned();
        let stiffness = (&stiffness + stiffness.transpose()) * 0.5;
        if ne == 0 {
            return Ok(LockedLinearization {
                mass,
                stiffness,
                omega: vec![],
                vectors: DMatrix::zeros(0, 0),
            });
        }
        let chol = mass.clone().cholesky().ok_or(DynamicsError::SingularMass)?;
        let l_inv = chol.l().try_inverse().ok_or(DynamicsError::SingularMass)?;
        let a = &l_inv * &stiffness * l_inv.transpose();
        let eig = SymmetricEigen::new((&a + a.transpose()) * 0.5);
        let mut order: Vec<usize> = (0..ne).collect();
        order.sort_by(|&x, &y| eig.eigenvalues[x].total_cmp(&eig.eigenvalues[y]));
        let omega = order
            .iter()
            .map(|&k| {
                let l = eig.eigenvalues[k];
                l.signum() * l.abs().sqrt()
            })
            .collect();
        let mut vectors = DMatrix::zeros(ne, ne);
        for (c, &k) in order.iter().enumerate() {
            let v = l_inv.transpose() * eig.eigenvectors.column(k);
            vectors.set_column(c, &v);
        }
        Ok(LockedLinearization {
            mass,
            stiffness,
            omega,
            vectors,
        })
    }
}
