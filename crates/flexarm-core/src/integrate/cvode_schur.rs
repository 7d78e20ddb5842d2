//! A direct linear solver for CVODE's Newton matrix of a second-order system, by its Schur
//! complement (used by `cvode_driver.rs` when [`OdeSystem::second_order`] says so).
//!
//! For a state `x = [p; v]` with `p' = v`, the Jacobian is `J = [[0, D], [A, B]]` with `D`
//! the identity (or a diagonal with zeros where a coordinate is held fixed), so CVODE's
//! Newton matrix is
//!
//! ```text
//! N = I - gamma J = [[I, C], [N21, N22]],   C = -gamma D (diagonal).
//! ```
//!
//! With the identity in the top-left block, `N x = b` reduces exactly to the half-size
//! system `S x2 = b2 - N21 b1` with `S = N22 - N21 C`, and then `x1 = b1 - C x2`. The setup
//! forms `S` (m^2 products) and factors it (LU with partial pivoting, nalgebra), instead of
//! factoring the full `2m x 2m` matrix: about 8 x fewer operations for the factor and 4 x
//! fewer for each solve. The setup checks the structure on the matrix CVODE formed (the
//! identity and the diagonal are exact there: `1 - gamma 0` and `-gamma d`), and factors the
//! full matrix instead when it does not hold, so the solver is correct for any matrix.
//!
//! The factorization is nalgebra's LU with partial pivoting done in place on preallocated
//! storage (`gauss_step` / `gauss_step_swap`, the elimination steps `nalgebra::LU::new` is
//! made of, public but hidden from nalgebra's docs; diffsol's reusable LU uses them the same
//! way), so neither a setup nor a solve allocates.

use std::ffi::{c_int, c_long, c_void};
use std::panic::{catch_unwind, AssertUnwindSafe};

use nalgebra::linalg::{gauss_step, gauss_step_swap};
use nalgebra::{DMatrix, DVector};
use sundials_sys as sun;

/// Positive (recoverable) flag of a failed factorization: CVODE retries with a smaller step.
const FACTOR_FAILED: c_int = sun::SUNLS_LUFACT_FAIL as c_int;
/// Positive (recoverable) flag of a failed solve.
const SOLVE_FAILED: c_int = sun::SUNLS_PACKAGE_FAIL_REC as c_int;
/// Unrecoverable flag (a panic caught at the C boundary).
const UNRECOVERABLE: c_int = -1;

/// A square matrix factored in place as `P A = L U` (unit lower L below the diagonal, U on
/// and above it), with its row swaps.
struct Factor {
    lu: DMatrix<f64>,
    swaps: Vec<(usize, usize)>,
}

impl Factor {
    fn new(n: usize) -> Self {
        Self {
            lu: DMatrix::zeros(n, n),
            swaps: Vec::with_capacity(n),
        }
    }

    /// Factors `lu` in place (as `nalgebra::LU::new`); false if a pivot is zero.
    fn factor(&mut self) -> bool {
        self.swaps.clear();
        let n = self.lu.ncols();
        let mut regular = true;
        for i in 0..n {
            let p = self.lu.view_range(i.., i).icamax() + i;
            let diag = self.lu[(p, i)];
            if diag == 0.0 {
                regular = false;
                continue;
            }
            if p != i {
                self.swaps.push((i, p));
                self.lu.columns_range_mut(..i).swap_rows(i, p);
                gauss_step_swap(&mut self.lu, diag, i, p);
            } else {
                gauss_step(&mut self.lu, diag, i);
            }
        }
        regular
    }

    /// Solves in place (as `nalgebra::LU::solve_mut`); false if U is singular.
    fn solve<S: nalgebra::StorageMut<f64, nalgebra::Dyn>>(
        &self,
        b: &mut nalgebra::Matrix<f64, nalgebra::Dyn, nalgebra::U1, S>,
    ) -> bool {
        for &(i, p) in &self.swaps {
            b.swap_rows(i, p);
        }
        let _ = self.lu.solve_lower_triangular_with_diag_mut(b, 1.0);
        self.lu.solve_upper_triangular_mut(b)
    }
}

/// The solver's state, behind CVODE's `content` pointer.
struct Content {
    /// Full dimension (2m).
    n: usize,
    /// The factor of `S` (m x m), used after a reduced setup.
    half: Factor,
    /// The factor of the whole matrix, used after a setup without the structure.
    full: Factor,
    /// Whether the last setup reduced the system (None before the first setup).
    reduced: Option<bool>,
    /// `N21` of the last reduced setup (m x m).
    n21: DMatrix<f64>,
    /// The diagonal of `C` of the last reduced setup.
    c: DVector<f64>,
    /// Scratch for the right-hand side (length n).
    rhs: DVector<f64>,
    /// Flag of the last setup or solve.
    last: c_int,
}

impl Content {
    fn new(n: usize) -> Self {
        let m = n / 2;
        Self {
            n,
            half: Factor::new(m),
            full: Factor::new(n),
            reduced: None,
            n21: DMatrix::zeros(m, m),
            c: DVector::zeros(m),
            rhs: DVector::zeros(n),
            last: 0,
        }
    }

    /// Whether the column-major `n x n` matrix `a` has the identity in its top-left half
    /// block and a diagonal in its top-right one (then `c` holds that diagonal).
    fn split(&mut self, a: &[f64]) -> bool {
        let n = self.n;
        let m = n / 2;
        if !n.is_multiple_of(2) || m == 0 {
            return false;
        }
        for j in 0..m {
            for i in 0..m {
                let want = if i == j { 1.0 } else { 0.0 };
                if a[i + j * n] != want || (i != j && a[i + (m + j) * n] != 0.0) {
                    return false;
                }
            }
            self.c[j] = a[j + (m + j) * n];
        }
        true
    }

    /// Factors `a` (column-major, `n x n`); returns CVODE's flag.
    fn setup(&mut self, a: &[f64]) -> c_int {
        let n = self.n;
        let m = n / 2;
        let reduced = self.split(a);
        self.reduced = Some(reduced);
        let regular = if reduced {
            for k in 0..m {
                for i in 0..m {
                    self.n21[(i, k)] = a[m + i + k * n];
                }
            }
            // S = N22 - N21 C with C diagonal
            for j in 0..m {
                for i in 0..m {
                    self.half.lu[(i, j)] = a[m + i + (m + j) * n] - self.n21[(i, j)] * self.c[j];
                }
            }
            self.half.factor()
        } else {
            self.full.lu.as_mut_slice().copy_from_slice(a);
            self.full.factor()
        };
        if regular {
            0
        } else {
            FACTOR_FAILED
        }
    }

    /// Solves with the last factor in place: `rhs` holds `b` on entry and `N^-1 b` on return
    /// (no allocation); returns CVODE's flag.
    fn solve_in_place(&mut self) -> c_int {
        let ok = match self.reduced {
            None => false,
            Some(false) => self.full.solve(&mut self.rhs),
            Some(true) => {
                let m = self.n / 2;
                // rhs = [b1; b2] -> [b1; b2 - N21 b1] -> [b1; x2] -> [b1 - C x2; x2]
                let (mut top, mut bottom) = self.rhs.rows_range_pair_mut(..m, m..);
                bottom.gemv(-1.0, &self.n21, &top, 1.0);
                let ok = self.half.solve(&mut bottom);
                for i in 0..m {
                    top[i] -= self.c[i] * bottom[i];
                }
                ok
            }
        };
        if ok {
            0
        } else {
            SOLVE_FAILED
        }
    }
}

/// The solver's content.
///
/// # Safety
/// `s` is a solver made by [`new_solver`] and not yet freed.
unsafe fn content<'a>(s: sun::SUNLinearSolver) -> &'a mut Content {
    &mut *((*s).content as *mut Content)
}

/// A dense matrix's data as a column-major slice of `n x n`.
///
/// # Safety
/// `a` is a live dense SUNMatrix of `n` columns and rows.
unsafe fn matrix_data<'a>(a: sun::SUNMatrix, n: usize) -> &'a [f64] {
    std::slice::from_raw_parts(sun::SUNDenseMatrix_Data(a), n * n)
}

unsafe extern "C" fn get_type(_s: sun::SUNLinearSolver) -> sun::SUNLinearSolver_Type {
    sun::SUNLinearSolver_Type_SUNLINEARSOLVER_DIRECT
}

unsafe extern "C" fn get_id(_s: sun::SUNLinearSolver) -> sun::SUNLinearSolver_ID {
    sun::SUNLinearSolver_ID_SUNLINEARSOLVER_CUSTOM
}

unsafe extern "C" fn setup(s: sun::SUNLinearSolver, a: sun::SUNMatrix) -> c_int {
    let c = content(s);
    let data = matrix_data(a, c.n);
    let flag = catch_unwind(AssertUnwindSafe(|| c.setup(data))).unwrap_or(UNRECOVERABLE);
    c.last = flag;
    flag
}

unsafe extern "C" fn solve(
    s: sun::SUNLinearSolver,
    _a: sun::SUNMatrix,
    x: sun::N_Vector,
    b: sun::N_Vector,
    _tol: f64,
) -> c_int {
    let c = content(s);
    let n = c.n;
    // b is read in full before x is written (CVODE may pass one vector for both)
    c.rhs
        .as_mut_slice()
        .copy_from_slice(std::slice::from_raw_parts(sun::N_VGetArrayPointer(b), n));
    let flag = catch_unwind(AssertUnwindSafe(|| c.solve_in_place())).unwrap_or(UNRECOVERABLE);
    if flag == 0 {
        std::slice::from_raw_parts_mut(sun::N_VGetArrayPointer(x), n)
            .copy_from_slice(c.rhs.as_slice());
    }
    c.last = flag;
    flag
}

unsafe extern "C" fn last_flag(s: sun::SUNLinearSolver) -> sun::sunindextype {
    sun::sunindextype::from(content(s).last)
}

/// The storage of [`Content`]: both factors, `N21`, `C` and the scratch vector (reals); the
/// row swaps of both factors (integers, two per swap).
unsafe extern "C" fn space(s: sun::SUNLinearSolver, real: *mut c_long, int: *mut c_long) -> c_int {
    let n = content(s).n as c_long;
    let m = n / 2;
    *real = n * n + 2 * m * m + m + n;
    *int = 2 * (n + m);
    0
}

unsafe extern "C" fn free(s: sun::SUNLinearSolver) -> c_int {
    if s.is_null() {
        return 0;
    }
    if !(*s).content.is_null() {
        drop(Box::from_raw((*s).content as *mut Content));
        (*s).content = std::ptr::null_mut();
    }
    sun::SUNLinSolFreeEmpty(s);
    0
}

/// A new solver for systems of dimension `n` in context `ctx` (null if SUNDIALS cannot
/// allocate it); `SUNLinSolFree` frees it.
///
/// # Safety
/// `ctx` is a live SUNDIALS context.
pub(super) unsafe fn new_solver(ctx: sun::SUNContext, n: usize) -> sun::SUNLinearSolver {
    let s = sun::SUNLinSolNewEmpty(ctx);
    if s.is_null() {
        return s;
    }
    let ops = &mut *(*s).ops;
    ops.gettype = Some(get_type);
    ops.getid = Some(get_id);
    ops.setup = Some(setup);
    ops.solve = Some(solve);
    ops.lastflag = Some(last_flag);
    ops.space = Some(space);
    ops.free = Some(free);
    (*s).content = Box::into_raw(Box::new(Content::new(n))) as *mut c_void;
    s
}

#[cfg(test)]
mod tests {
    use super::Content;
    use nalgebra::{DMatrix, DVector};

    /// A Newton matrix `I - gamma J` of a second-order system with `n/2` positions, the
    /// joint at `fixed` held (its row of `J`'s top-right block zero).
    fn newton_matrix(n: usize, gamma: f64, fixed: Option<usize>) -> DMatrix<f64> {
        let m = n / 2;
        let mut j = DMatrix::from_fn(n, n, |i, k| {
            if i < m {
                0.0
            } else {
                ((i * 7 + k * 3) % 11) as f64 - 5.0 + if i == k { -30.0 } else { 0.0 }
            }
        });
        for i in 0..m {
            j[(i, m + i)] = if Some(i) == fixed { 0.0 } else { 1.0 };
        }
        DMatrix::identity(n, n) - j * gamma
    }

    fn solve(c: &mut Content, a: &DMatrix<f64>, b: &DVector<f64>) -> DVector<f64> {
        assert_eq!(c.setup(a.as_slice()), 0);
        c.rhs.copy_from(b);
        assert_eq!(c.solve_in_place(), 0);
        c.rhs.clone()
    }

    /// The reduced solve equals the full LU solve to round-off, with and without a held
    /// coordinate; a matrix without the structure takes the full factor and is solved too.
    #[test]
    fn the_schur_complement_solves_the_newton_system() {
        for (n, fixed) in [(12, None), (12, Some(1)), (4, None)] {
            let a = newton_matrix(n, 0.013, fixed);
            let b = DVector::from_fn(n, |i, _| 1.0 + 0.3 * i as f64);
            let want = a.clone().lu().solve(&b).unwrap();
            let mut c = Content::new(n);
            let x = solve(&mut c, &a, &b);
            assert_eq!(c.reduced, Some(true), "n {n}: the structure is seen");
            assert!((&x - &want).norm() < 1e-13 * want.norm(), "n {n} {fixed:?}");
            assert!((&a * &x - &b).norm() < 1e-12 * b.norm());
        }
        let mut a = newton_matrix(12, 0.013, None);
        a[(0, 1)] = 0.25; // not the identity any more
        let b = DVector::from_fn(12, |i, _| 2.0 - 0.1 * i as f64);
        let mut c = Content::new(12);
        let x = solve(&mut c, &a, &b);
        assert_eq!(c.reduced, Some(false));
        assert!((&a * &x - &b).norm() < 1e-12 * b.norm());
    }

    /// A singular reduced matrix is a recoverable setup failure, not a panic.
    #[test]
    fn a_singular_matrix_is_a_recoverable_failure() {
        let mut a = newton_matrix(6, 0.01, None);
        for i in 3..6 {
            for k in 0..6 {
                a[(i, k)] = 0.0;
            }
        }
        let mut c = Content::new(6);
        assert!(c.setup(a.as_slice()) > 0);
    }
}
