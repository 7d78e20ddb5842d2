//! The [`OdeSystem`] trait: the first-order system `x' = f(t, x)` that the integrators solve.

use nalgebra::DMatrix;

/// A first-order system `x' = f(t, x)` with `x` of fixed dimension [`OdeSystem::dim`].
///
/// Time `t` is in seconds; the units of `x` are the implementor's (for the arm, joint angles in
/// rad, modal amplitudes in m, and their rates per second).
///
/// # Why `&self`
///
/// diffsol evaluates the right-hand side and the Jacobian through `&self` operators
/// (`NonLinearOp::call_inplace(&self, ..)`), from several places of one solver at once (the
/// Newton iteration, the error estimate, the initial-step heuristic). The trait therefore takes
/// `&self`: implementors keep their scratch space behind interior mutability (`RefCell`,
/// `Cell`), which makes a system `!Sync` but costs nothing per call. `rhs` must not allocate.
pub trait OdeSystem {
    /// Dimension `n` of the state `x` (and of `dx`).
    fn dim(&self) -> usize;

    /// Evaluates `dx = f(t, x)` at time `t` (s). Both slices have length [`OdeSystem::dim`];
    /// `dx` is in units of `x` per second. Must not allocate.
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]);

    /// Writes the dense Jacobian `df/dx` (`dim x dim`, column-major, units 1/s for a
    /// homogeneous state) at `(t, x)` into `jac`.
    ///
    /// The default is [`finite_difference_jacobian`]: forward differences with step
    /// `h_j = sqrt(eps) * max(|x_j|, 1)`, costing `dim + 1` calls of [`OdeSystem::rhs`] (those
    /// calls are *not* included in `SolverStats::rhs_evals`, which counts the solver's own
    /// calls). Override it with the analytic Jacobian wherever one is available.
    fn jacobian(&self, t: f64, x: &[f64], jac: &mut DMatrix<f64>) {
        finite_difference_jacobian(self, t, x, jac);
    }

    /// Whether the state is `x = [p; v]` with `p' = v` for its first `dim / 2` components
    /// (a second-order system in first-order form), so that the Jacobian's top half is
    /// `[0, D]` with `D` diagonal (the identity, or zeros where a coordinate is held). The
    /// `adams` driver then solves its Newton systems by the half-size Schur complement
    /// (`integrate/cvode_schur.rs`; it checks the structure on every matrix and falls back to
    /// the full factor). The default is `false`.
    fn second_order(&self) -> bool {
        false
    }

    /// Optional check called after each accepted step with the new time `t` (s) and state
    /// `x`. Returning `Err(reason)` ends the run with `Status::Failed` at `t` (e.g. a singular
    /// mass matrix was detected). The default accepts every state.
    fn check(&self, _t: f64, _x: &[f64]) -> Result<(), String> {
        Ok(())
    }
}

/// Relative step of the forward-difference Jacobian, `sqrt(f64::EPSILON)` (about 1.5e-8).
pub const FD_RELATIVE_STEP: f64 = 1.490_116_119_384_765_6e-8;

/// Forward-difference Jacobian of `system` at `(t, x)`, written into `jac`.
///
/// Column `j` is `(f(t, x + h_j e_j) - f(t, x)) / h_j` with
/// `h_j = FD_RELATIVE_STEP * max(|x_j|, 1)`, rounded so that `x_j + h_j` is exactly
/// representable. Costs `dim + 1` right-hand-side calls and allocates three vectors of length
/// `dim` (the Jacobian is evaluated rarely, unlike `rhs`). `jac` is resized to `dim x dim` if
/// its shape is wrong; the error of the approximation is `O(h_j)` times the second derivative.
pub fn finite_difference_jacobian<S: OdeSystem + ?Sized>(
    system: &S,
    t: f64,
    x: &[f64],
    jac: &mut DMatrix<f64>,
) {
    let n = system.dim();
    if jac.shape() != (n, n) {
        *jac = DMatrix::zeros(n, n);
    }
    if x.len() != n {
        jac.fill(f64::NAN);
        return;
    }
    let mut f0 = vec![0.0; n];
    let mut f1 = vec![0.0; n];
    let mut xp = x.to_vec();
    system.rhs(t, x, &mut f0);
    for j in 0..n {
        let xj = x[j];
        let h = FD_RELATIVE_STEP * xj.abs().max(1.0);
        xp[j] = xj + h;
        let h_exact = xp[j] - xj;
        system.rhs(t, &xp, &mut f1);
        for i in 0..n {
            jac[(i, j)] = (f1[i] - f0[i]) / h_exact;
        }
        xp[j] = xj;
    }
}
