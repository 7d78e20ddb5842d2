//! `auto` on a quick subset of the benchmark set (`flexarm_core::benchmark::cases`, shortened):
//! the method the probe picks must cost, over the whole run, at most 1.3 times the counted
//! work of the cheapest candidate (work counted as the probe counts it, so the test is
//! deterministic; `docs/integrators.md` has the wall times of the full set).

use flexarm_core::benchmark::cases::cases;
use flexarm_core::sim::{auto_probe_costs, simulate, MethodChoice, SimOptions, AUTO_CANDIDATES};

#[test]
fn auto_is_within_1_3_of_the_cheapest_candidate_on_the_quick_set() {
    for c in cases(true) {
        let n = c.model.dof();
        let costs = auto_probe_costs(n);
        let base = SimOptions {
            end_time: c.options.end_time.min(1.2),
            ..c.options.clone()
        };
        let work = |choice: MethodChoice| {
            let opts = SimOptions {
                method: choice,
                ..base.clone()
            };
            let r = simulate(&c.model, c.controller.as_ref(), &c.init, &opts).unwrap();
            assert!(
                r.status.is_complete(),
                "{} {choice:?}: {:?}",
                c.name,
                r.status
            );
            (r.method, costs.work(r.method, &r.stats))
        };
        let (chosen, _) = work(MethodChoice::Auto);
        let all: Vec<_> = AUTO_CANDIDATES
            .iter()
            .map(|&m| work(MethodChoice::Fixed(m)))
            .collect();
        let best = all.iter().map(|&(_, w)| w).fold(f64::INFINITY, f64::min);
        let mine = all.iter().find(|(m, _)| *m == chosen).unwrap().1;
        println!(
            "{}: auto -> {chosen}, work {mine:.0} vs cheapest {best:.0}; {all:?}",
            c.name
        );
        assert!(
            mine <= 1.3 * best,
            "{}: {chosen} costs {mine:.0}, cheapest {best:.0}",
            c.name
        );
    }
}
