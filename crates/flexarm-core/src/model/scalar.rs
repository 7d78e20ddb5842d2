//! The scalar type every piece of physics is generic over.
//!
//! Kinematics, energies, mass matrix and bias forces are written once for any
//! [`Real`]: plain `f64` for simulation, and num-dual's forward-mode dual
//! numbers (possibly nested) wherever derivatives are needed. Derivatives are
//! therefore exact to round-off, never finite differences.

use nalgebra::{Matrix3, Vector3};
use num_dual::DualNum;

/// A real scalar or a (nested) dual number over `f64`.
pub trait Real: DualNum<Primitive = f64> + Copy + nalgebra::Scalar {}

impl<T: DualNum<Primitive = f64> + Copy + nalgebra::Scalar> Real for T {}

/// The constant `x` as a scalar of type `D`.
#[inline]
pub fn c<D: Real>(x: f64) -> D {
    D::from(x)
}

/// `R * ROTx(a)` given `sin a`, `cos a`, without a full matrix product.
#[inline]
pub fn mul_rot_x<D: Real>(r: &Matrix3<D>, s: D, co: D) -> Matrix3<D> {
    let c1 = r.column(1).into_owned();
    let c2 = r.column(2).into_owned();
    let mut out = *r;
    out.set_column(1, &(c1 * co + c2 * s));
    out.set_column(2, &(c2 * co - c1 * s));
    out
}

/// `R * ROTy(a)` given `sin a`, `cos a`, without a full matrix product.
#[inline]
pub fn mul_rot_y<D: Real>(r: &Matrix3<D>, s: D, co: D) -> Matrix3<D> {
    let c0 = r.column(0).into_owned();
    let c2 = r.column(2).into_owned();
    let mut out = *r;
    out.set_column(0, &(c0 * co - c2 * s));
    out.set_column(2, &(c0 * s + c2 * co));
    out
}

/// `ROTx(a)^T v` given `sin a`, `cos a`: `v` in the axes of a frame turned by `ROTx(a)`.
#[inline]
pub fn rot_x_transpose_mul<D: Real>(s: D, co: D, v: &Vector3<D>) -> Vector3<D> {
    Vector3::new(v.x, co * v.y + s * v.z, co * v.z - s * v.y)
}

/// `ROTy(a)^T v` given `sin a`, `cos a`.
#[inline]
pub fn rot_y_transpose_mul<D: Real>(s: D, co: D, v: &Vector3<D>) -> Vector3<D> {
    Vector3::new(co * v.x - s * v.z, v.y, s * v.x + co * v.z)
}

/// `ROTx(a)` from `docs/model.md` section 1.
#[inline]
pub fn rot_x<D: Real>(a: D) -> Matrix3<D> {
    let (s, co) = a.sin_cos();
    mul_rot_x(&Matrix3::identity(), s, co)
}

/// The vector `w` with `skew(w) = (A - A^T)/2` (the axial vector of A's antisymmetric part).
#[inline]
pub fn vee<D: Real>(a: &Matrix3<D>) -> Vector3<D> {
    let h = c::<D>(0.5);
    Vector3::new(
        (a[(2, 1)] - a[(1, 2)]) * h,
        (a[(0, 2)] - a[(2, 0)]) * h,
        (a[(1, 0)] - a[(0, 1)]) * h,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elementary_rotations_match_the_contract_matrices() {
        let a = 0.7_f64;
        let (s, co) = a.sin_cos();
        let rx = rot_x(a);
        let expect_x = Matrix3::new(1.0, 0.0, 0.0, 0.0, co, -s, 0.0, s, co);
        assert!((rx - expect_x).norm() < 1e-15);
        let ry = mul_rot_y(&Matrix3::identity(), s, co);
        let expect_y = Matrix3::new(co, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, co);
        assert!((ry - expect_y).norm() < 1e-15);
        let w = Vector3::new(0.3, -1.2, 2.0);
        assert!((vee(&w.cross_matrix()) - w).norm() < 1e-15);
        assert!((rot_x_transpose_mul(s, co, &w) - expect_x.transpose() * w).norm() < 1e-15);
        assert!((rot_y_transpose_mul(s, co, &w) - expect_y.transpose() * w).norm() < 1e-15);
    }
}
