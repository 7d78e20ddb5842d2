//! `auto` on a quick subset of the benchmark set (`flexarm_core::benchmark::cases`, shortened
//! to 1.2 s, the stiff case to 0.6 s): the method the probe picks must meet the tolerance,
//! and the whole `auto` run (the probe's work, plus the chosen method's own run unless its
//! probe completed the run) must cost at most 1.3 times the counted work of the cheapest
//! candidate that meets it; `auto`'s output must be the chosen method's own run, bit for bit,
//! whether its probe was the run or it ran again. A run meets
//! the tolerance when it completes with its joint angles within `100 rtol` rad of a tight
//! reference (`rk`, rtol 1e-10). Work is counted with the probe's own weights
//! (`sim::auto_probe_costs`: RHS + Jacobians + LU factorizations + per-step work, in RHS
//! evaluations), so the test is deterministic; `docs/integrators.md` has the wall times of
//! the full set. The candidates are those of the build (`sim::AUTO_CANDIDATES`): with a CVODE
//! feature `adams` too, which is the cheapest on three of the four runs (half `bdf`'s work on
//! the fall), so the bound holds there only if `auto` races it.

use flexarm_core::benchmark::cases::cases;
use flexarm_core::integrate::{Method, SolverOptions};
use flexarm_core::sim::{
    auto_method_probe_into, auto_probe_costs, simulate, MethodChoice, SimOptions, SimResult,
    AUTO_CANDIDATES,
};

fn joint_error(r: &SimResult, reference: &SimResult) -> f64 {
    r.samples
        .iter()
        .zip(&reference.samples)
        .fold(0.0_f64, |a, (s, t)| {
            a.max((s.theta[0] - t.theta[0]).abs())
                .max((s.theta[1] - t.theta[1]).abs())
        })
}

#[test]
fn auto_is_within_1_3_of_the_cheapest_accurate_candidate_on_the_quick_set() {
    for c in cases(true) {
        let costs = auto_probe_costs(c.model.dof());
        // the stiff case is cut at 0.6 s, past the transient at 0.32-0.36 s that stalls the
        // implicit methods inside the probe's window (its explicit runs cost seconds)
        let cut = if c.name.contains("x1000") { 0.6 } else { 1.2 };
        let base = SimOptions {
            end_time: c.options.end_time.min(cut),
            ..c.options.clone()
        };
        let sim = |choice: MethodChoice, solver: &SolverOptions| {
            let opts = SimOptions {
                method: choice,
                solver: solver.clone(),
                ..base.clone()
            };
            let r = simulate(&c.model, c.controller.as_ref(), &c.init, &opts).unwrap();
            assert!(
                r.status.is_complete(),
                "{} {choice:?}: {:?}",
                c.name,
                r.status
            );
            r
        };
        let tight = SolverOptions {
            max_steps: 2_000_000,
            ..SolverOptions::with_tolerances(1e-10, 1e-12)
        };
        let reference = sim(MethodChoice::Fixed(Method::Tsit45), &tight);
        let bound = 100.0 * base.solver.rtol;
        let rate = |choice: MethodChoice| {
            let r = sim(choice, &base.solver);
            let e = joint_error(&r, &reference);
            (r.method, costs.work(r.method, &r.stats), e)
        };
        let auto = sim(MethodChoice::Auto, &base.solver);
        let chosen = auto.method;
        let e_chosen = joint_error(&auto, &reference);
        let (pick, _, probes) = auto_method_probe_into(
            &c.model,
            c.controller.as_ref(),
            &c.init,
            &base.output_times(),
            &base.solver,
            &mut (),
        );
        assert_eq!(pick, chosen, "{}: the probe alone picks the same", c.name);
        let probe_work: f64 = probes.iter().map(|r| r.work).sum();
        let probe_was_run = probes
            .iter()
            .any(|r| r.method == chosen && r.run_stats.is_some());
        let all: Vec<_> = AUTO_CANDIDATES
            .iter()
            .map(|&m| rate(MethodChoice::Fixed(m)))
            .collect();
        let own = sim(MethodChoice::Fixed(chosen), &base.solver);
        assert!(
            // (samples compared as printed: the unused columns are NaN)
            auto.states == own.states
                && format!("{:?}", auto.samples) == format!("{:?}", own.samples),
            "{}: auto's output is not {chosen}'s own run",
            c.name
        );
        let best = all
            .iter()
            .filter(|&&(_, _, e)| e <= bound)
            .map(|&(_, w, _)| w)
            .fold(f64::INFINITY, f64::min);
        let mine = all.iter().find(|(m, ..)| *m == chosen).unwrap().1;
        let whole = probe_work + if probe_was_run { 0.0 } else { mine };
        println!(
            "{}: auto -> {chosen}, whole auto run {whole:.0} (probe {probe_work:.0}{}) vs cheapest accurate {best:.0}: {:.2} x; {all:?}",
            c.name,
            if probe_was_run { ", was the run" } else { ", then the run" },
            whole / best
        );
        assert!(
            e_chosen <= bound,
            "{}: {chosen} misses the tolerance: joint error {e_chosen:.2e} rad > {bound:.1e}",
            c.name
        );
        assert!(
            whole <= 1.3 * best,
            "{}: the whole auto run ({chosen}) costs {whole:.0}, cheapest accurate {best:.0}",
            c.name
        );
    }
}

/// The 3-mode eccentric move over its whole 1.5 s (a long study: about 5 s of runs when
/// idle): `bdf` is cheap over the first steps but 3 to 4 x dearer than `esdirk34` over the
/// run. The probe's growing window must see it: `auto`'s pick within 1.3 x the counted work
/// of the cheaper of the two (both meet the tolerance, docs/integrators.md; `rk` costs
/// more than both and takes longest, so it is left out here).
#[test]
#[ignore = "long study: two whole runs of the 3-mode case (about 5 s idle)"]
fn auto_sees_the_later_stiffness_of_the_3_mode_case() {
    let c = cases(false)
        .into_iter()
        .find(|c| c.name.contains("3 modes"))
        .expect("the 3-mode case is in the set");
    let costs = auto_probe_costs(c.model.dof());
    let run = |choice: MethodChoice| {
        let opts = SimOptions {
            method: choice,
            ..c.options.clone()
        };
        let r = simulate(&c.model, c.controller.as_ref(), &c.init, &opts).unwrap();
        assert!(r.status.is_complete(), "{choice:?}: {:?}", r.status);
        (r.method, costs.work(r.method, &r.stats))
    };
    let (chosen, _) = run(MethodChoice::Auto);
    let bdf = run(MethodChoice::Fixed(Method::Bdf)).1;
    let esdirk = run(MethodChoice::Fixed(Method::Esdirk34)).1;
    let mine = match chosen {
        Method::Bdf => bdf,
        Method::Esdirk34 => esdirk,
        other => panic!("auto picked {other}"),
    };
    println!("auto -> {chosen}: bdf {bdf:.0}, esdirk34 {esdirk:.0}");
    assert!(
        mine <= 1.3 * bdf.min(esdirk),
        "{chosen}: {mine:.0} against bdf {bdf:.0}, esdirk34 {esdirk:.0}"
    );
}
