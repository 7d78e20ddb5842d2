//! Pinned solver statistics: any change in diffsol or in the driver shows up here.
//!
//! Run: oscillator `w = 10` rad/s, `x0 = [1, 0]`, one period sampled at 21 times,
//! `rtol = 1e-6`, `atol = 1e-8`, no max step. On a mismatch the test prints the new table;
//! update `EXPECTED` only after checking why the counts moved.

use super::problems::{linspace, Oscillator};
use crate::integrate::{integrate, Method, SolverOptions};

const EXPECTED: &str = "\
bdf: steps=119 rejected=3 (err=3 newton_fail=0) newton_iters=138 rhs=141 jac=3 lu=23
esdirk34: steps=136 rejected=2 (err=1 newton_fail=1) newton_iters=495 rhs=498 jac=3 lu=17
trbdf2: steps=453 rejected=22 (err=22 newton_fail=0) newton_iters=1135 rhs=1138 jac=10 lu=55
rk: steps=36 rejected=6 (err=6 newton_fail=0) newton_iters=0 rhs=255 jac=0 lu=0
vern8: steps=10 rejected=0 (err=0 newton_fail=0) newton_iters=0 rhs=214 jac=0 lu=0
";

#[test]
fn oscillator_statistics_are_pinned() {
    let osc = Oscillator::undamped(10.0);
    let t = linspace(0.0, 2.0 * std::f64::consts::PI / osc.w, 21);
    let mut table = String::new();
    for m in Method::ALL {
        let s = integrate(&osc, m, &[1.0, 0.0], &t, &SolverOptions::default()).unwrap();
        assert!(s.status.is_complete());
        table += &format!("{m}: {}\n", s.stats.counts_line());
    }
    assert_eq!(table, EXPECTED, "statistics changed; new table:\n{table}");
}
