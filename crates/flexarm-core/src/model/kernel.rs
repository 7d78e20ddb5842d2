//! The model's terms and inverse-dynamics derivatives as compiled straight-line code.
//!
//! The generic physics (`mass_bias.rs`, `inverse_dynamics.rs`) is run once with the tracing
//! scalar of `codegen`, the model's parameters being constants of the trace, and the two
//! tapes are compiled:
//!
//! * **terms**: `[q; qdot] -> [M (lower triangle, row by row), coriolis, gravity, elastic,
//!   damping]`, what [`Dynamics::terms`] computes;
//! * **derivatives**: `[q; qdot; qddot] -> dr/dx`, the derivative of the inverse dynamics
//!   `r = M qddot + h` along each state coordinate (column by column, n values each), traced
//!   with first-order dual numbers seeded per column exactly as
//!   [`Dynamics::state_jacobian_driven`] does; hash-consing shares the primal part between
//!   the columns.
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

use super::dynamics::{Attached, Dynamics, Workspace};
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

/// The trace point: a generic state (no branch of the model depends on it).
fn trace_point(n: usize, k: usize) -> Vec<f64> {
    (0..k * n)
        .map(|i| 0.3 + 0.137 * (i % n) as f64 + 0.011 * (i / n) as f64)
        .collect()
}

/// The tape of [`Dynamics::terms`]: `[q; qdot]` to M's lower triangle and the four forces.
pub fn terms_tape(d: &Dynamics) -> Tape {
    let n = d.dof();
    trace(&trace_point(n, 2), |x, out| {
        let (q, qd) = x.split_at(n);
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
    })
}

/// The tape of the inverse-dynamics derivatives: `[q; qdot; qddot]` to `dr/dx_c` for each
/// state coordinate c (n values per column, columns in state order).
pub fn derivatives_tape(d: &Dynamics) -> Tape {
    let n = d.dof();
    trace(&trace_point(n, 3), |x, out| {
        let (q, rest) = x.split_at(n);
        let (qd, qdd) = rest.split_at(n);
        let zero = Traced::constant(0.0);
        let one = Traced::constant(1.0);
        let mut t = Terms::<Dual<Traced>>::new(n);
        let qdd: Vec<Dual<Traced>> = qdd.iter().map(|&a| Dual::new(a, zero)).collect();
        let mut qs = vec![Dual::new(zero, zero); n];
        let mut qds = qs.clone();
        let mut r = qs.clone();
        let (g, md, ed) = (&d.geometry, &d.mass, &d.elastic);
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
        }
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

    /// M and the parts of h at (q, qdot) into `ws.terms`: compiled when a kernel is attached.
    pub(super) fn terms_in(&self, q: &[f64], qd: &[f64], ws: &mut Workspace) {
        let Workspace {
            kernel,
            kx,
            ky,
            terms,
            ..
        } = ws;
        let Some(k) = self.attached(kernel) else {
            self.terms(q, qd, terms);
            return;
        };
        let n = self.dof();
        kx[..n].copy_from_slice(q);
        kx[n..2 * n].copy_from_slice(qd);
        k.terms.call(kx, ky);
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
    }

    /// With a kernel attached: the inverse-dynamics derivatives at (q, qdot, qddot) into
    /// `ws.ky` (`dr_r/dx_c` at `c * n + r`), and true; false without a kernel.
    pub(super) fn derivatives_in(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        ws: &mut Workspace,
    ) -> bool {
        let Workspace { kernel, kx, ky, .. } = ws;
        let Some(k) = self.attached(kernel) else {
            return false;
        };
        let n = self.dof();
        kx[..n].copy_from_slice(q);
        kx[n..2 * n].copy_from_slice(qd);
        kx[2 * n..3 * n].copy_from_slice(&qdd[..n]);
        k.derivatives.call(kx, ky);
        true
    }
}
