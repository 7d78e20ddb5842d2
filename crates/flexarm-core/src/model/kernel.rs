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

use std::fmt;
use std::sync::{Arc, Mutex};
use std::time::Instant;

use num_dual::Dual;

use super::cholesky;
use super::dynamics::{Attached, Derivatives, Dynamics, Workspace};
use super::inertia::MAX_DOF;
use super::inverse_dynamics::inverse_dynamics_at;
use super::mass_bias::Terms;
use crate::codegen::{trace, Allocation, Compiled, JitError, Tape, Traced};

/// The compiled terms and derivatives of one model.
pub struct Kernel {
    model: Dynamics,
    terms: Arc<Compiled>,
    derivatives: Arc<Compiled>,
    info: KernelInfo,
}

/// Sizes and costs of a kernel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KernelInfo {
    /// Nodes of the terms tape (inputs and constants included).
    pub terms_nodes: usize,
    /// Nodes of the derivatives tape.
    pub derivatives_nodes: usize,
    /// Time to trace both tapes (s).
    pub trace_s: f64,
    /// Time to compile both tapes (s).
    pub compile_s: f64,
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
            .field("info", &self.info)
            .finish_non_exhaustive()
    }
}

/// The trace point: a generic state (no branch of the model depends on it), `k` blocks of
/// `n` values and `extra` more.
fn trace_point(n: usize, k: usize, extra: usize) -> Vec<f64> {
    (0..k * n + extra)
        .map(|i| 0.3 + 0.137 * (i % n) as f64 + 0.011 * (i / n) as f64)
        .collect()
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

/// The tape of [`Dynamics::terms`] and the free arm's forward dynamics: `[q; qdot; tau1;
/// tau2]` to M's lower triangle, the four forces, qddot and the factor L (module doc).
pub fn terms_tape(d: &Dynamics) -> Tape {
    let n = d.dof();
    trace(&trace_point(n, 2, 2), |x, out| {
        let (q, rest) = x.split_at(n);
        let (qd, tau) = rest.split_at(n);
        let mut t = Terms::<Traced>::new(n);
        d.terms(q, qd, &mut t);
        for j in 0..n {
            for k in 0..=j {
                out.push(t.mass[(j, k)]);
            }
        }
        for part in [&t.coriolis, &t.gravity, &t.elastic, &t.damping] {
            out.extend(part.iter().copied());
        }
        // As `forward_driven` with no joint driven: Q - h, then nalgebra's Cholesky solve.
        let mut rhs = nalgebra::DVector::from_element(n, Traced::constant(0.0));
        t.bias_into(&mut rhs);
        rhs.neg_mut();
        for j in 0..2 {
            rhs[j] += tau[j];
        }
        let mut l = t.mass.as_slice().to_vec();
        cholesky::factor(&mut l, n);
        let b = rhs.as_mut_slice();
        cholesky::solve(&l, n, b);
        out.extend(b.iter().copied());
        for j in 0..n {
            out.extend_from_slice(&l[j + j * n..(j + 1) * n]);
        }
    })
}

/// The tape of the inverse-dynamics derivatives: `[q; qdot; qddot; L]` to `dr/dx_c` for each
/// state coordinate c (n values per column, columns in state order), then the same columns
/// times `-M^-1` with the factor L (lower triangle column by column) of the terms tape.
pub fn derivatives_tape(d: &Dynamics) -> Tape {
    let n = d.dof();
    trace(&trace_point(n, 3, triangle(n)), |x, out| {
        let (q, rest) = x.split_at(n);
        let (qd, rest) = rest.split_at(n);
        let (qdd, packed) = rest.split_at(n);
        let zero = Traced::constant(0.0);
        let one = Traced::constant(1.0);
        let mut t = Terms::<Dual<Traced>>::new(n);
        let qdd: Vec<Dual<Traced>> = qdd.iter().map(|&a| Dual::new(a, zero)).collect();
        let mut qs = vec![Dual::new(zero, zero); n];
        let mut qds = qs.clone();
        let mut r = qs.clone();
        let (g, md, ed) = (&d.geometry, &d.mass, &d.elastic);
        let mut l = vec![zero; n * n];
        let mut from = packed.iter();
        for j in 0..n {
            for v in &mut l[j + j * n..(j + 1) * n] {
                *v = *from.next().expect("the factor's inputs");
            }
        }
        let mut solved = Vec::with_capacity(2 * n * n);
        let mut b = vec![zero; n];
        for dir in 0..2 * n {
            for i in 0..n {
                qs[i] = Dual::new(q[i], if dir == i { one } else { zero });
                qds[i] = Dual::new(qd[i], if dir == n + i { one } else { zero });
            }
            let same_q = dir > n;
            inverse_dynamics_at(
                g, md, ed, d.gravity, &qs, &qds, &qdd, &mut t, &mut r, same_q,
            );
            out.extend(r.iter().map(|v| v.eps));
            // As `state_jacobian_driven` with no joint driven: -dr/dx, then the solve.
            for (bi, ri) in b.iter_mut().zip(&r) {
                *bi = -ri.eps;
            }
            cholesky::solve(&l, n, &mut b);
            solved.extend_from_slice(&b);
        }
        out.extend(solved);
    })
}

impl Kernel {
    /// Traces and compiles the kernel of `d`.
    pub fn new(d: &Dynamics) -> Result<Self, KernelError> {
        let start = Instant::now();
        let (terms, derivatives) = (terms_tape(d), derivatives_tape(d));
        let traced = Instant::now();
        let compiled_terms = Compiled::new(&terms).map_err(KernelError::Compile)?;
        // The derivatives are five to six times the terms' size and are called once per
        // Jacobian: the fast allocation saves most of the compile time.
        let compiled_derivatives = Compiled::with_allocation(&derivatives, Allocation::Fast)
            .map_err(KernelError::Compile)?;
        let info = KernelInfo {
            terms_nodes: terms.len(),
            derivatives_nodes: derivatives.len(),
            trace_s: (traced - start).as_secs_f64(),
            compile_s: traced.elapsed().as_secs_f64(),
        };
        Ok(Self {
            model: d.clone(),
            terms: Arc::new(compiled_terms),
            derivatives: Arc::new(compiled_derivatives),
            info,
        })
    }

    /// Sizes and costs.
    pub fn info(&self) -> KernelInfo {
        self.info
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
            derivatives: kernel.derivatives.clone(),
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

    /// With a kernel attached: the inverse-dynamics derivatives at (q, qdot, qddot) into
    /// `ws.ky`, and after a compiled forward call of the free arm at this state also their
    /// solves (module doc); [`Derivatives::Generic`] without a kernel.
    pub(super) fn derivatives_in(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        ws: &mut Workspace,
    ) -> Derivatives {
        if self.attached(&ws.kernel).is_none() {
            return Derivatives::Generic;
        }
        let n = self.dof();
        let fused = ws.fused;
        if fused {
            let at = terms_layout(n).1;
            let (kx, ky) = (&mut ws.kx, &ws.ky);
            kx[3 * n..3 * n + triangle(n)].copy_from_slice(&ky[at..at + triangle(n)]);
            ws.take_factor();
        }
        let Workspace { kernel, kx, ky, .. } = ws;
        let Some(k) = self.attached(kernel) else {
            return Derivatives::Generic;
        };
        kx[..n].copy_from_slice(q);
        kx[n..2 * n].copy_from_slice(qd);
        kx[2 * n..3 * n].copy_from_slice(&qdd[..n]);
        k.derivatives.call(kx, ky);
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
