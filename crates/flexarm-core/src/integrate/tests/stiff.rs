//! Robertson's stiff kinetics against the published reference values.

use super::problems::Robertson;
use crate::integrate::{integrate, Method, SolverOptions};

#[test]
fn robertson_reaches_the_reference_at_t40() {
    let opts = SolverOptions::with_tolerances(1e-6, 1e-10);
    let t = [0.0, 40.0];
    let mut implicit_steps = 0;
    for m in [
        Method::Bdf,
        Method::Esdirk34,
        Method::TrBdf2,
        Method::Radau5,
    ] {
        let s = integrate(&Robertson, m, &[1.0, 0.0, 0.0], &t, &opts).unwrap();
        assert!(s.status.is_complete(), "{m}: {:?}", s.status);
        let y = s.states.last().unwrap();
        for (i, (&yi, &ri)) in y.iter().zip(&Robertson::Y40).enumerate() {
            let rel = (yi - ri).abs() / ri;
            assert!(
                rel < 5e-5,
                "{m}: y{} = {yi:e}, reference {ri:e} (rel {rel:e})",
                i + 1
            );
        }
        println!("{m:9} {}", s.stats.counts_line());
        implicit_steps = implicit_steps.max(s.stats.steps);
    }
    let s = integrate(&Robertson, Method::Tsit45, &[1.0, 0.0, 0.0], &t, &opts).unwrap();
    assert!(s.status.is_complete(), "rk: {:?}", s.status);
    println!("rk        {}", s.stats.counts_line());
    assert!(
        s.stats.steps > 50 * implicit_steps,
        "explicit {} steps vs implicit {implicit_steps}",
        s.stats.steps
    );
}

#[test]
fn tight_bdf_agrees_with_reference_to_ten_digits() {
    let opts = SolverOptions::with_tolerances(1e-12, 1e-20);
    let s = integrate(
        &Robertson,
        Method::Bdf,
        &[1.0, 0.0, 0.0],
        &[0.0, 40.0],
        &opts,
    )
    .unwrap();
    let y = s.states.last().unwrap();
    for (&yi, &ri) in y.iter().zip(&Robertson::Y40) {
        assert!((yi - ri).abs() < 1e-9 * ri, "{yi:e} vs {ri:e}");
    }
}
