//! The state vector handed to the `differential-equations` Radau IIA solver (`radau5`), and
//! the right-hand side and exact Jacobian it calls.
//!
//! The crate's `radau5` (0.7) builds some of its work vectors and its error scale with
//! `State::zeros()` instead of `zeros_like(y0)`. For `Vec<f64>`, `zeros()` is the empty vector,
//! so a `Vec` state panics on the first step ("State length mismatch"). [`RunVec`] is a
//! `Vec<f64>` whose `zeros()` has the length of the run in progress, set by [`RunDim`] for the
//! duration of one run on this thread; everything else delegates to the vector.

use std::cell::Cell;

use differential_equations::linalg::Matrix;
use differential_equations::ode::ODE;
use differential_equations::traits::State;

use super::erk_driver::Counted;
use super::system::OdeSystem;

thread_local! {
    /// Length of [`RunVec::zeros`] on this thread (0 outside a run).
    static RUN_DIM: Cell<usize> = const { Cell::new(0) };
}

/// Sets the length of [`RunVec::zeros`] for as long as it lives (restores the previous one on
/// drop, also when the run unwinds).
pub(crate) struct RunDim {
    previous: usize,
}

impl RunDim {
    /// From now on `RunVec::zeros()` has `n` components.
    pub fn set(n: usize) -> Self {
        Self {
            previous: RUN_DIM.with(|d| d.replace(n)),
        }
    }
}

impl Drop for RunDim {
    fn drop(&mut self) {
        RUN_DIM.with(|d| d.set(self.previous));
    }
}

/// A state of the run's length (see the module notes).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct RunVec(pub Vec<f64>);

impl AsRef<[f64]> for RunVec {
    fn as_ref(&self) -> &[f64] {
        &self.0
    }
}

impl State<f64> for RunVec {
    fn len(&self) -> usize {
        self.0.len()
    }

    fn get_component(&self, index: usize) -> f64 {
        self.0[index]
    }

    fn set_component(&mut self, index: usize, value: f64) {
        self.0[index] = value;
    }

    fn map_components_mut<F>(&mut self, mut f: F)
    where
        F: FnMut(usize, &mut f64),
    {
        for (i, v) in self.0.iter_mut().enumerate() {
            f(i, v);
        }
    }

    fn zeros_like(&self) -> Self {
        Self(vec![0.0; self.0.len()])
    }

    fn zeros() -> Self {
        Self(vec![0.0; RUN_DIM.with(Cell::get)])
    }

    fn mul_add_assign(&mut self, alpha: f64, other: &Self) {
        assert_eq!(self.0.len(), other.0.len(), "State length mismatch");
        for (s, o) in self.0.iter_mut().zip(&other.0) {
            *s += alpha * o;
        }
    }

    fn scale_mut(&mut self, alpha: f64) {
        for s in &mut self.0 {
            *s *= alpha;
        }
    }
}

impl<S: OdeSystem + ?Sized> ODE<f64, RunVec> for Counted<'_, S> {
    fn diff(&self, t: f64, y: &RunVec, dydt: &mut RunVec) {
        self.count_rhs();
        self.system().rhs(t, &y.0, &mut dydt.0);
    }

    /// The system's own dense Jacobian ([`OdeSystem::jacobian`]), copied into the crate's
    /// row-major matrix.
    fn jacobian(&self, t: f64, y: &RunVec, j: &mut Matrix<f64>) {
        let n = y.0.len();
        let mut m = self.jacobian_buffer(n);
        self.system().jacobian(t, &y.0, &mut m);
        for r in 0..n {
            for c in 0..n {
                j[(r, c)] = m[(r, c)];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zeros_has_the_run_length_only_inside_the_run() {
        assert_eq!(RunVec::zeros().0.len(), 0);
        {
            let _outer = RunDim::set(12);
            assert_eq!(RunVec::zeros().0, vec![0.0; 12]);
            {
                let _inner = RunDim::set(3);
                assert_eq!(RunVec::zeros().0.len(), 3);
            }
            assert_eq!(RunVec::zeros().0.len(), 12);
        }
        assert_eq!(RunVec::zeros().0.len(), 0);
    }
}
