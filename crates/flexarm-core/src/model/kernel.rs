//! The model's forward dynamics and state-Jacobian derivatives as compiled straight-line code.
//!
//! The generic physics (`mass_bias.rs`, `inverse_dynamics.rs`, `cholesky.rs`) is run once
//! with the tracing scalar of `codegen`, the model's parameters being constants of the
//! trace, and the two tapes are compiled:
//!
//! * **terms**: `[q; qdot; tau1; tau2] -> [M (lower triangle, row by row), coriolis, gravity,
//!   elastic, damping, qddot, L]`: what [`Dynamics::terms`] computes, then the forward
//!   dynamics of the free arm (no joint driven or locked) `qddot = M^-1 (Q - h)` with the
//!   Cholesky factor `M = L L^T` (L's lower triangle column by column) and its two solves,
//!   traced from `cholesky.rs`, which performs nalgebra's operations in nalgebra's order;
//! * **derivatives**: `[q; qdot; qddot; L] -> [dr/dx, M^-1 (-dr/dx)]`, the derivative of the
//!   inverse dynamics `r = M qddot + h` along each state coordinate (column by column, n
//!   values each), traced with first-order dual numbers seeded per column exactly as
//!   [`Dynamics::state_jacobian_driven`] does (hash-consing shares the primal part between
//!   the columns), then each column solved with the factor L of the forward call: the
//!   acceleration rows of the state Jacobian of the free arm.
//!
//! The free arm uses the solved outputs; a driven or locked joint (and a factor the compiled
//! code finds not positive definite, or a non-finite acceleration) takes the general route:
//! the terms and `dr/dx` outputs, nalgebra's factorization of the partitioned matrix and its
//! solves. Both routes give the generic code's bits (`tests/kernel.rs`).
//!
//! A kernel belongs to the one model it was traced from: [`Dynamics::attach_kernel`] checks
//! that, and a workspace uses its kernel only with the very `Dynamics` value it was attached
//! with (same address), falling back to the generic code otherwise. Since the fields of
//! `Dynamics` are public, a model changed in place after the attachment is not detected:
//! attach after the model is final (the simulation does, with the model borrowed for the
//! whole run).

//! **The derivatives tape is compiled when it pays** (measured in docs/integrators.md,
//! "Compiling the derivatives when they pay"): it is five to six times the terms' size and
//! serves one call per Jacobian, so a kernel starts with the terms only, the first
//! [`JACOBIANS_BEFORE_COMPILE`] Jacobians of its model (over every workspace it is attached to)
//! take the dual-number passes, and the next one traces and compiles the derivatives. An
//! explicit run never compiles them; the switch is invisible in the results, since both
//! routes give the same bits.
//!
//! **And compiled again, thoroughly, when that pays.** The derivatives are first compiled with
//! Cranelift's single-pass register allocator ([`Allocation::Fast`]): about a quarter of the
//! backtracking allocator's compile time, but code that spills more and runs about 1.4 x
//! longer per Jacobian. After [`JACOBIANS_BEFORE_RECOMPILE`] Jacobians with that code (over
//! every workspace), the next one compiles the tape again with the backtracking allocator,
//! which then serves: the break-even of the extra compile time against the time it saves per
//! Jacobian (docs/integrators.md, "The derivatives compiled again"). The two codes perform
//! the same operations in the same order, so the bits are the same.

use std::fmt;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::Instant;

use super::attached::{Attached, Derivatives, LazyDerivatives};
use super::dynamics::{Dynamics, Workspace};
use super::inertia::MAX_DOF;
use crate::codegen::{Allocation, Compiled, JitError, Tape};

use super::attached::{terms_layout, triangle};
pub use super::kernel_tapes::{derivatives_tape, terms_tape};

/// Jacobians a kernel lets the dual-number passes compute before it compiles its derivatives
/// tape: the break-even of the compile time against the time the compiled derivatives save per
/// Jacobian, on the fall's and the thesis arm's models (docs/integrators.md).
pub const JACOBIANS_BEFORE_COMPILE: usize = 500;

/// Jacobians a kernel takes with its quickly compiled derivatives before it compiles them again
/// with the backtracking register allocator (module doc): the break-even of the extra compile
/// time against the time saved per Jacobian, on the fall's and the thesis arm's models
/// (docs/integrators.md).
pub const JACOBIANS_BEFORE_RECOMPILE: usize = 20_000;

/// The compiled terms and (once they pay) derivatives of one model.
pub struct Kernel {
    model: Dynamics,
    terms: Arc<Compiled>,
    terms_info: TapeInfo,
    derivatives: OnceLock<Result<(Arc<Compiled>, TapeInfo), JitError>>,
    generic_jacobians: AtomicUsize,
    /// The derivatives compiled again with the backtracking allocator (module doc).
    thorough: OnceLock<Result<(Arc<Compiled>, TapeInfo), JitError>>,
    fast_jacobians: AtomicUsize,
}

/// Size and costs of one compiled tape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TapeInfo {
    /// Nodes of the tape (inputs and constants included).
    pub nodes: usize,
    /// Time to trace it (s).
    pub trace_s: f64,
    /// Time to compile it (s).
    pub compile_s: f64,
}

/// Sizes and costs of a kernel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KernelInfo {
    /// The terms tape.
    pub terms: TapeInfo,
    /// The derivatives tape, once compiled: the code that serves (the thorough compile once
    /// made, module doc).
    pub derivatives: Option<TapeInfo>,
    /// Whether the derivatives that serve are the thorough compile.
    pub derivatives_thorough: bool,
}

/// Why a kernel could not be made or attached.
#[derive(Clone, Debug, PartialEq)]
pub enum KernelError {
    /// The host's code generator failed (e.g. an unsupported host).
    Compile(JitError),
    /// The kernel was traced from another model.
    OtherModel,
}

impl fmt::Display for KernelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Compile(e) => e.fmt(f),
            Self::OtherModel => f.write_str("the kernel was traced from another model"),
        }
    }
}

impl std::error::Error for KernelError {}

impl fmt::Debug for Kernel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Kernel")
            .field("dof", &self.model.dof())
            .field("info", &self.info())
            .finish_non_exhaustive()
    }
}

/// Traces and compiles one tape.
fn compile(
    trace: impl FnOnce() -> Tape,
    allocation: Allocation,
) -> Result<(Compiled, TapeInfo), JitError> {
    let start = Instant::now();
    let tape = trace();
    let traced = Instant::now();
    let compiled = Compiled::with_allocation(&tape, allocation)?;
    let info = TapeInfo {
        nodes: tape.len(),
        trace_s: (traced - start).as_secs_f64(),
        compile_s: traced.elapsed().as_secs_f64(),
    };
    Ok((compiled, info))
}

impl Kernel {
    /// Traces and compiles the terms of `d`; the derivatives follow when they pay (module
    /// doc) or on [`compile_derivatives`](Self::compile_derivatives).
    pub fn new(d: &Dynamics) -> Result<Self, KernelError> {
        let (terms, terms_info) =
            compile(|| terms_tape(d), Allocation::Thorough).map_err(KernelError::Compile)?;
        Ok(Self {
            model: d.clone(),
            terms: Arc::new(terms),
            terms_info,
            derivatives: OnceLock::new(),
            generic_jacobians: AtomicUsize::new(0),
            thorough: OnceLock::new(),
            fast_jacobians: AtomicUsize::new(0),
        })
    }

    /// Traces and compiles the derivatives now, if not yet done (a no-op after that; an
    /// error if their compilation failed, in which case the dual-number passes keep serving).
    pub fn compile_derivatives(&self) -> Result<(), KernelError> {
        // The derivatives are called once per Jacobian: the fast allocation saves most of the
        // compile time.
        self.compile_derivatives_into(&self.derivatives, Allocation::Fast)
    }

    /// Compiles the derivatives again with the backtracking register allocator now, if not
    /// yet done (module doc); from then on they serve every workspace this kernel is attached
    /// to. An error if the compilation failed, in which case the first compile keeps serving.
    pub fn compile_derivatives_thoroughly(&self) -> Result<(), KernelError> {
        self.compile_derivatives_into(&self.thorough, Allocation::Thorough)
    }

    /// Traces and compiles the derivatives with `allocation` into `cell`, if it is empty.
    fn compile_derivatives_into(
        &self,
        cell: &OnceLock<Result<(Arc<Compiled>, TapeInfo), JitError>>,
        allocation: Allocation,
    ) -> Result<(), KernelError> {
        let done = cell.get_or_init(|| {
            compile(|| derivatives_tape(&self.model), allocation)
                .map(|(c, info)| (Arc::new(c), info))
        });
        done.as_ref()
            .map(|_| ())
            .map_err(|e| KernelError::Compile(e.clone()))
    }

    /// The thorough compile of the derivatives, if made.
    fn thorough_derivatives(&self) -> Option<&(Arc<Compiled>, TapeInfo)> {
        self.thorough.get()?.as_ref().ok()
    }

    /// The compiled derivatives that serve and their sizes and costs, if compiled.
    fn compiled_derivatives(&self) -> Option<&(Arc<Compiled>, TapeInfo)> {
        self.thorough_derivatives()
            .or_else(|| self.derivatives.get()?.as_ref().ok())
    }

    /// The compiled derivatives that serve, if compiled.
    fn derivatives(&self) -> Option<Arc<Compiled>> {
        self.compiled_derivatives().map(|d| d.0.clone())
    }

    /// Sizes and costs.
    pub fn info(&self) -> KernelInfo {
        KernelInfo {
            terms: self.terms_info,
            derivatives: self.compiled_derivatives().map(|d| d.1),
            derivatives_thorough: self.thorough_derivatives().is_some(),
        }
    }

    /// Whether this kernel was traced from a model equal to `d`.
    pub fn is_for(&self, d: &Dynamics) -> bool {
        self.model == *d
    }

    /// The kernel of `d` from a small process-wide cache (made and kept when missing), so
    /// that the runs of one model in a study or sweep compile it once.
    pub fn shared(d: &Dynamics) -> Result<Arc<Self>, KernelError> {
        const KEEP: usize = 8;
        static CACHE: Mutex<Vec<Arc<Kernel>>> = Mutex::new(Vec::new());
        let find = |c: &Vec<Arc<Kernel>>| c.iter().find(|k| k.is_for(d)).cloned();
        if let Some(k) = CACHE.lock().ok().and_then(|c| find(&c)) {
            return Ok(k);
        }
        let k = Arc::new(Self::new(d)?);
        if let Ok(mut c) = CACHE.lock() {
            if let Some(old) = find(&c) {
                return Ok(old);
            }
            if c.len() >= KEEP {
                c.remove(0);
            }
            c.push(k.clone());
        }
        Ok(k)
    }
}

impl LazyDerivatives for Kernel {
    /// The derivatives are compiled on the Jacobian after the first
    /// [`JACOBIANS_BEFORE_COMPILE`].
    fn after_generic_jacobian(&self) -> Option<Arc<Compiled>> {
        let count = self.generic_jacobians.fetch_add(1, Ordering::Relaxed) + 1;
        if count > JACOBIANS_BEFORE_COMPILE {
            // A failed compilation leaves the dual-number passes serving, as without a kernel.
            let _ = self.compile_derivatives();
        }
        self.derivatives()
    }

    /// The derivatives are compiled again on the Jacobian after the first
    /// [`JACOBIANS_BEFORE_RECOMPILE`] with the first compile.
    fn after_compiled_jacobian(&self) -> Option<Arc<Compiled>> {
        let count = self.fast_jacobians.fetch_add(1, Ordering::Relaxed) + 1;
        if count > JACOBIANS_BEFORE_RECOMPILE {
            // A failed compilation leaves the first compile serving.
            let _ = self.compile_derivatives_thoroughly();
        }
        self.thorough_derivatives().map(|d| d.0.clone())
    }
}

impl Dynamics {
    /// Lets `ws` evaluate this model with `kernel` (checked: it must have been traced from a
    /// model equal to this one). The workspace then uses it only with this very value.
    pub fn attach_kernel(
        &self,
        ws: &mut Workspace,
        kernel: Arc<Kernel>,
    ) -> Result<(), KernelError> {
        if !kernel.is_for(self) {
            return Err(KernelError::OtherModel);
        }
        ws.kernel = Some(Attached {
            terms: kernel.terms.clone(),
            derivatives: kernel.derivatives(),
            thorough: kernel.thorough_derivatives().is_some(),
            kernel,
            owner: self as *const Dynamics as usize,
        });
        Ok(())
    }

    /// The kernel attached to `ws` for this very model, if any.
    fn attached<'w>(&self, kernel: &'w Option<Attached>) -> Option<&'w Attached> {
        let a = kernel.as_ref()?;
        (a.owner == self as *const Dynamics as usize).then_some(a)
    }

    /// M and the parts of h at (q, qdot) into `ws.terms`: compiled when a kernel is attached
    /// (a forward call of the free arm with a kernel does not unpack them).
    pub fn terms_into(&self, q: &[f64], qd: &[f64], ws: &mut Workspace) {
        // The factor of the last forward call stays for `solve_mass`.
        ws.take_factor();
        let mut unused = [0.0; MAX_DOF];
        self.forward_compiled(q, qd, [0.0; 2], false, ws, &mut unused);
    }

    /// The forward dynamics at (q, qdot, tau) from the compiled code into `qdd`, and true,
    /// when a kernel is attached, `free` (no joint driven or locked), and the compiled
    /// factor's pivots are positive and qddot finite: the factor is then left in `ws` for
    /// [`solve_mass`](Self::solve_mass) and the Jacobian. Otherwise false, with M and the
    /// parts of h at (q, qdot) in `ws.terms` (compiled or generic) for the general route,
    /// which also reports a singular mass matrix.
    pub(super) fn forward_compiled(
        &self,
        q: &[f64],
        qd: &[f64],
        tau: [f64; 2],
        free: bool,
        ws: &mut Workspace,
        qdd: &mut [f64],
    ) -> bool {
        ws.fused = false;
        let Workspace {
            kernel,
            kx,
            ky,
            terms,
            ..
        } = ws;
        let Some(k) = self.attached(kernel) else {
            self.terms(q, qd, terms);
            return false;
        };
        let n = self.dof();
        kx[..n].copy_from_slice(q);
        kx[n..2 * n].copy_from_slice(qd);
        kx[2 * n..2 * n + 2].copy_from_slice(&tau);
        k.terms.call(kx, ky);
        let (at_qdd, at_l) = terms_layout(n);
        if free {
            let acc = &ky[at_qdd..at_qdd + n];
            let mut pivot = at_l;
            let positive = (0..n).all(|j| {
                let ok = ky[pivot] > 0.0;
                pivot += n - j;
                ok
            });
            if positive && acc.iter().all(|a| a.is_finite()) {
                qdd[..n].copy_from_slice(acc);
                ws.fused = true;
                ws.factor_pending = true;
                ws.locked = [false; 2];
                return true;
            }
        }
        let mut y = ky.iter().copied();
        for j in 0..n {
            for i in 0..=j {
                let v = y.next().unwrap_or(f64::NAN);
                terms.mass[(j, i)] = v;
                terms.mass[(i, j)] = v;
            }
        }
        for part in [
            &mut terms.coriolis,
            &mut terms.gravity,
            &mut terms.elastic,
            &mut terms.damping,
        ] {
            for v in part.iter_mut() {
                *v = y.next().unwrap_or(f64::NAN);
            }
        }
        false
    }

    /// With a kernel attached whose derivatives are compiled (or now compile, module doc): the
    /// inverse-dynamics derivatives at (q, qdot, qddot) into `ws.ky`, and after a compiled
    /// forward call of the free arm at this state also their solves (module doc).
    /// [`Derivatives::Generic`] otherwise, with the factor of a compiled forward call moved
    /// where the dual-number passes' solves find it.
    pub(super) fn derivatives_in(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        ws: &mut Workspace,
    ) -> Derivatives {
        let owner = self as *const Dynamics as usize;
        let derivatives = match ws.kernel.as_mut() {
            Some(a) if a.owner == owner => {
                if a.derivatives.is_none() {
                    a.derivatives = a.kernel.after_generic_jacobian();
                } else if !a.thorough {
                    if let Some(t) = a.kernel.after_compiled_jacobian() {
                        a.derivatives = Some(t);
                        a.thorough = true;
                    }
                }
                a.derivatives.clone()
            }
            _ => None,
        };
        let n = self.dof();
        let fused = ws.fused;
        if fused && derivatives.is_some() {
            // The factor of the compiled forward call is an input of the compiled solves.
            let at = terms_layout(n).1;
            let (kx, ky) = (&mut ws.kx, &ws.ky);
            kx[3 * n..3 * n + triangle(n)].copy_from_slice(&ky[at..at + triangle(n)]);
        }
        // And into `chol` (where the solves find it) before the derivatives overwrite `ky`.
        ws.take_factor();
        let Some(derivatives) = derivatives else {
            return Derivatives::Generic;
        };
        let (kx, ky) = (&mut ws.kx, &mut ws.ky);
        kx[..n].copy_from_slice(q);
        kx[n..2 * n].copy_from_slice(qd);
        kx[2 * n..3 * n].copy_from_slice(&qdd[..n]);
        derivatives.call(kx, ky);
        if fused {
            Derivatives::Solved(2 * n * n)
        } else {
            Derivatives::Raw
        }
    }
}

impl Workspace {
    /// Moves the factor a compiled forward call left in `ky` into `chol` (nalgebra's
    /// storage, lower triangle), where the solves find it.
    pub(super) fn take_factor(&mut self) {
        if !self.factor_pending {
            return;
        }
        self.factor_pending = false;
        let n = self.rhs.len();
        let mut m = self.factor_storage();
        let mut at = terms_layout(n).1;
        for j in 0..n {
            for i in j..n {
                m[(i, j)] = self.ky[at];
                at += 1;
            }
        }
        self.chol = Some(nalgebra::Cholesky::pack_dirty(m));
    }
}
