//! The two tapes of a model's compiled kernel (`kernel.rs`), traced from the generic
//! physics with the model's parameters as constants: the terms and free-arm forward dynamics,
//! and the inverse-dynamics derivatives with their solves (the layouts are in `kernel.rs`'s
//! module doc).

use num_dual::Dual;

use super::attached::triangle;
use super::cholesky;
use super::dynamics::Dynamics;
use super::inverse_dynamics::inverse_dynamics_at;
use super::mass_bias::Terms;
use crate::codegen::{trace, Tape, Traced};

/// The trace point: a generic state (no branch of the model depends on it), `k` blocks of
/// `n` values and `extra` more.
fn trace_point(n: usize, k: usize, extra: usize) -> Vec<f64> {
    (0..k * n + extra)
        .map(|i| 0.3 + 0.137 * (i % n) as f64 + 0.011 * (i / n) as f64)
        .collect()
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
