//! What a workspace holds of the compiled kernel attached to it (`kernel.rs`): the compiled
//! functions, the kernel for its derivatives compiled when they pay, and the model's address;
//! and the layout of the kernel's input and output buffers.

use std::fmt;
use std::sync::Arc;

use crate::codegen::Compiled;

/// The source of a kernel's derivatives: compiled only after the Jacobians that pay for them
/// (`Kernel`, `kernel.rs`).
pub(super) trait LazyDerivatives: fmt::Debug + Send + Sync {
    /// Counts one Jacobian taken by the dual-number passes, compiles the derivatives when
    /// they now pay, and returns them if they are compiled.
    fn after_generic_jacobian(&self) -> Option<Arc<Compiled>>;

    /// Counts one Jacobian taken with the first compile of the derivatives, compiles them
    /// again thoroughly when that now pays, and returns that compile if it is made.
    fn after_compiled_jacobian(&self) -> Option<Arc<Compiled>>;
}

/// The compiled functions of a kernel attached to a workspace ([`Dynamics::attach_kernel`]),
/// with the address of the model they were attached for.
#[derive(Clone, Debug)]
pub(super) struct Attached {
    pub(super) terms: Arc<Compiled>,
    /// The kernel's derivatives, once compiled.
    pub(super) derivatives: Option<Arc<Compiled>>,
    /// Whether `derivatives` is their thorough compile (`kernel.rs`).
    pub(super) thorough: bool,
    /// The kernel itself, which counts the Jacobians taken without them and compiles them.
    pub(super) kernel: Arc<dyn LazyDerivatives>,
    pub(super) owner: usize,
}

/// What `Dynamics::derivatives_in` (`model::kernel`) left in `ws.ky`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Derivatives {
    /// Nothing: no kernel, the dual-number passes serve.
    Generic,
    /// `dr_r/dx_c` at `c * n + r`.
    Raw,
    /// Also the acceleration rows of the state Jacobian, `d qddot_r/dx_c` at the offset
    /// plus `c * n + r`.
    Solved(usize),
}

/// Entries of a lower triangle of size n.
pub(super) fn triangle(n: usize) -> usize {
    n * (n + 1) / 2
}

/// Where the outputs of the terms tape start: (qddot, L); the forces follow M's triangle.
pub(super) fn terms_layout(n: usize) -> (usize, usize) {
    let qdd = triangle(n) + 4 * n;
    (qdd, qdd + n)
}

/// Length of the kernel input and output buffers of a model with `n` coordinates.
pub(super) fn buffer_lengths(n: usize) -> (usize, usize) {
    let tri = triangle(n);
    (3 * n + tri, (2 * tri + 5 * n).max(4 * n * n))
}
