//! The adaptor that presents an [`OdeSystem`] to diffsol as `OdeEquations`.
//!
//! diffsol's closure builder (`OdeBuilder::rhs_implicit`) takes a Jacobian-*vector* action and
//! assembles the dense Jacobian from `dim` such products (one per unit vector,
//! `NonLinearOpJacobian::_default_jacobian_inplace`). With an analytic dense Jacobian that
//! would cost `dim` full Jacobian evaluations per assembly, so this adaptor instead implements
//! diffsol's operator traits directly and overrides `jacobian_inplace` to call
//! [`OdeSystem::jacobian`] once, writing straight into the nalgebra matrix diffsol owns.

use std::cell::RefCell;

use diffsol::{
    ConstantOp, Matrix, NalgebraContext, NalgebraMat, NalgebraVec, NonLinearOp,
    NonLinearOpJacobian, OdeEquations, OdeEquationsRef, Op, ParameterisedOp, UnitCallable, Vector,
    VectorCommon,
};
use nalgebra::DMatrix;

use super::stats::Counters;
use super::system::OdeSystem;

/// diffsol's dense nalgebra matrix type.
pub(crate) type M = NalgebraMat<f64>;
/// diffsol's dense nalgebra vector type.
pub(crate) type V = NalgebraVec<f64>;

/// `x' = f(t, x)` with `x(t0) = x0`, no mass matrix, no parameters.
pub(crate) struct Equations<'s, S: OdeSystem + ?Sized> {
    system: &'s S,
    x0: V,
    n: usize,
    ctx: NalgebraContext,
    /// Scratch Jacobian for the (rarely used) Jacobian-vector product.
    jac_scratch: RefCell<DMatrix<f64>>,
    pub counters: Counters,
}

impl<'s, S: OdeSystem + ?Sized> Equations<'s, S> {
    pub fn new(system: &'s S, x0: &[f64]) -> Self {
        let n = x0.len();
        let ctx = NalgebraContext::default();
        Self {
            system,
            x0: V::from_slice(x0, ctx),
            n,
            ctx,
            jac_scratch: RefCell::new(DMatrix::zeros(n, n)),
            counters: Counters::default(),
        }
    }
}

/// The right-hand side operator handed to the solvers.
pub(crate) struct Rhs<'a, 's, S: OdeSystem + ?Sized> {
    eqn: &'a Equations<'s, S>,
}

/// The initial-condition operator (returns `x0`).
pub(crate) struct Init<'a, 's, S: OdeSystem + ?Sized> {
    eqn: &'a Equations<'s, S>,
}

macro_rules! impl_op {
    ($ty:ident) => {
        impl<S: OdeSystem + ?Sized> Op for $ty<'_, '_, S> {
            type T = f64;
            type V = V;
            type M = M;
            type C = NalgebraContext;
            fn context(&self) -> &Self::C {
                &self.eqn.ctx
            }
            fn nstates(&self) -> usize {
                self.eqn.n
            }
            fn nout(&self) -> usize {
                self.eqn.n
            }
            fn nparams(&self) -> usize {
                0
            }
        }
    };
}
impl_op!(Rhs);
impl_op!(Init);

impl<S: OdeSystem + ?Sized> NonLinearOp for Rhs<'_, '_, S> {
    fn call_inplace(&self, x: &V, t: f64, y: &mut V) {
        self.eqn.counters.bump_rhs();
        let x = x.inner().as_slice();
        let y = y.inner_mut().as_mut_slice();
        self.eqn.system.rhs(t, x, y);
    }
}

impl<S: OdeSystem + ?Sized> NonLinearOpJacobian for Rhs<'_, '_, S> {
    /// `y = J(t, x) v`, from one dense Jacobian evaluation (diffsol's dense solvers do not
    /// call this once `jacobian_inplace` is provided; it is here for completeness).
    fn jac_mul_inplace(&self, x: &V, t: f64, v: &V, y: &mut V) {
        self.eqn.counters.bump_jacobian();
        let mut jac = self.eqn.jac_scratch.borrow_mut();
        self.eqn.system.jacobian(t, x.inner().as_slice(), &mut jac);
        let v = v.inner().as_slice();
        let y = y.inner_mut().as_mut_slice();
        for (i, yi) in y.iter_mut().enumerate() {
            *yi = (0..v.len()).map(|j| jac[(i, j)] * v[j]).sum();
        }
    }

    /// One call of [`OdeSystem::jacobian`], written into diffsol's matrix in place.
    fn jacobian_inplace(&self, x: &V, t: f64, y: &mut M) {
        self.eqn.counters.bump_jacobian();
        let jac: &mut DMatrix<f64> = y.inner_mut();
        if jac.shape() != (self.eqn.n, self.eqn.n) {
            *jac = DMatrix::zeros(self.eqn.n, self.eqn.n);
        }
        self.eqn.system.jacobian(t, x.inner().as_slice(), jac);
    }
}

impl<S: OdeSystem + ?Sized> ConstantOp for Init<'_, '_, S> {
    fn call_inplace(&self, _t: f64, y: &mut V) {
        y.copy_from(&self.eqn.x0);
    }
}

impl<S: OdeSystem + ?Sized> Op for Equations<'_, S> {
    type T = f64;
    type V = V;
    type M = M;
    type C = NalgebraContext;
    fn context(&self) -> &Self::C {
        &self.ctx
    }
    fn nstates(&self) -> usize {
        self.n
    }
    fn nout(&self) -> usize {
        self.n
    }
    fn nparams(&self) -> usize {
        0
    }
}

/// The absent mass, root, output and reset operators are typed as diffsol's `UnitCallable`
/// and always `None`.
impl<'a, 's, S: OdeSystem + ?Sized> OdeEquationsRef<'a> for Equations<'s, S> {
    type Mass = ParameterisedOp<'a, UnitCallable<M>>;
    type Rhs = Rhs<'a, 's, S>;
    type Root = ParameterisedOp<'a, UnitCallable<M>>;
    type Init = Init<'a, 's, S>;
    type Out = ParameterisedOp<'a, UnitCallable<M>>;
    type Reset = ParameterisedOp<'a, UnitCallable<M>>;
}

impl<'s, S: OdeSystem + ?Sized> OdeEquations for Equations<'s, S> {
    fn rhs(&self) -> Rhs<'_, 's, S> {
        Rhs { eqn: self }
    }
    fn mass(&self) -> Option<ParameterisedOp<'_, UnitCallable<M>>> {
        None
    }
    fn root(&self) -> Option<ParameterisedOp<'_, UnitCallable<M>>> {
        None
    }
    fn out(&self) -> Option<ParameterisedOp<'_, UnitCallable<M>>> {
        None
    }
    fn reset(&self) -> Option<ParameterisedOp<'_, UnitCallable<M>>> {
        None
    }
    fn init(&self) -> Init<'_, 's, S> {
        Init { eqn: self }
    }
    fn set_params(&mut self, _p: &V) {}
    fn get_params(&self, _p: &mut V) {}
}
