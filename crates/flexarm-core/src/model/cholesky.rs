//! The Cholesky factorization `M = L L^T` of the mass matrix and its two triangular solves,
//! generic over the scalar, so that the compiled kernel (`model::kernel`) can trace them.
//!
//! The routines perform exactly the floating-point operations of nalgebra 0.35's
//! `Cholesky::new` and `Cholesky::solve_mut` on a dynamically sized matrix, in the same order
//! (the `axpy` updates `y = a x c + b y` with `c = b = 1`, which are exact, written as
//! `y = a x + y`; the `dotc` of the back substitution with its eight accumulators for vectors
//! of eight or more entries), so on `f64` they give nalgebra's bits (checked against nalgebra
//! in the tests below). The factor is checked nowhere: a non-positive pivot gives a NaN or an
//! infinity in the factor and the solution, which the caller detects.
//!
//! Storage is column-major `n x n` (nalgebra's); only the lower triangle is read and written.

use super::scalar::Real;

/// Factors the symmetric positive definite `a` (column-major `n x n`, lower triangle read) in
/// place into its lower Cholesky factor L.
pub fn factor<S: Real>(a: &mut [S], n: usize) {
    for j in 0..n {
        for k in 0..j {
            let f = -a[j + k * n];
            for i in j..n {
                a[i + j * n] = f * a[i + k * n] + a[i + j * n];
            }
        }
        let d = a[j + j * n].sqrt();
        a[j + j * n] = d;
        for i in j + 1..n {
            a[i + j * n] /= d;
        }
    }
}

/// Solves `L L^T x = b` in place with the factor of [`factor`].
pub fn solve<S: Real>(l: &[S], n: usize, b: &mut [S]) {
    // L y = b.
    for i in 0..n {
        let coeff = b[i] / l[i + i * n];
        b[i] = coeff;
        let f = -coeff;
        for k in i + 1..n {
            b[k] = f * l[k + i * n] + b[k];
        }
    }
    // L^T x = y.
    for i in (0..n).rev() {
        let dot = dot(&l[i + 1 + i * n..(i + 1) * n], &b[i + 1..n]);
        b[i] = (b[i] - dot) / l[i + i * n];
    }
}

/// `x . y` summed as nalgebra's `dotx` does on dynamically sized vectors: eight
/// accumulators over the blocks of eight, combined pairwise, then the rest in order.
fn dot<S: Real>(x: &[S], y: &[S]) -> S {
    let m = x.len();
    let mut res = S::zero();
    let mut acc = [S::zero(); 8];
    let mut i = 0;
    while m - i >= 8 {
        for (k, a) in acc.iter_mut().enumerate() {
            *a += x[i + k] * y[i + k];
        }
        i += 8;
    }
    res += acc[0] + acc[4];
    res += acc[1] + acc[5];
    res += acc[2] + acc[6];
    res += acc[3] + acc[7];
    for k in i..m {
        res += x[k] * y[k];
    }
    res
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Cholesky, DMatrix, DVector};

    /// The bits, a zero's sign dropped.
    fn bits(x: f64) -> u64 {
        if x == 0.0 {
            0
        } else {
            x.to_bits()
        }
    }

    /// A random symmetric positive definite matrix of size n (deterministic).
    fn spd(n: usize, seed: u64) -> DMatrix<f64> {
        let mut s = seed;
        let mut next = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let b = DMatrix::from_fn(n, n, |_, _| next());
        let mut m = &b * b.transpose();
        for i in 0..n {
            m[(i, i)] += 0.1 + next().abs();
        }
        m
    }

    #[test]
    fn factor_and_solve_give_nalgebras_bits() {
        // Sizes below and above 8 and 16 cover every branch of the dot product.
        for n in 1..=18 {
            for seed in 0..4 {
                let m = spd(n, 100 * n as u64 + seed);
                let ch = Cholesky::new(m.clone()).expect("positive definite");
                let mut a = m.as_slice().to_vec();
                factor(&mut a, n);
                let want = ch.l_dirty();
                for j in 0..n {
                    for i in j..n {
                        assert_eq!(bits(a[i + j * n]), bits(want[(i, j)]), "n {n} L[{i},{j}]");
                    }
                }
                let rhs = DVector::from_fn(n, |i, _| (i as f64 * 0.7).sin() + 0.2);
                let mut x = rhs.clone();
                ch.solve_mut(&mut x);
                let mut y = rhs.as_slice().to_vec();
                solve(&a, n, &mut y);
                for i in 0..n {
                    assert_eq!(bits(y[i]), bits(x[i]), "n {n} x[{i}]");
                }
            }
        }
    }

    #[test]
    fn a_non_positive_pivot_shows_as_a_non_finite_solution() {
        let mut m = spd(5, 7);
        m[(2, 2)] = -1.0;
        assert!(Cholesky::new(m.clone()).is_none());
        let mut a = m.as_slice().to_vec();
        factor(&mut a, 5);
        let mut y = vec![1.0; 5];
        solve(&a, 5, &mut y);
        assert!(y.iter().any(|v| !v.is_finite()));
    }
}
