//! Section 7: the stiff solvers against the explicit one on the same runs (the thesis's
//! chapter-4 finding that Runge-Kutta "is not well suited for this problem at all" and
//! Gear's method proceeds "much more quickly").

use super::cases::{case, Arm, Plan};
use super::claims::{Claim, Verdict};
use super::results::Results;
use super::writer::Writer;
use crate::error::CliError;
use crate::study::markdown::num;
use crate::study::runner::{Case, CaseResult};

/// Methods compared; the first is the reference of the agreement columns.
pub const METHODS: [&str; 4] = ["esdirk34", "bdf", "trbdf2", "rk"];

/// Simulated time of the comparison runs (s): the move and 3 s after it.
pub const END_TIME: f64 = 4.0;

fn masses(plan: &Plan) -> Vec<f64> {
    let mut v = vec![plan.masses[0]];
    if plan.showcase_mass != plan.masses[0] {
        v.push(plan.showcase_mass);
    }
    v
}

fn method_case(plan: &Plan, m: f64, method: &str) -> Case {
    let c = case(plan, Arm::Eccentric, m)
        .with(format!("simulation.end_time={END_TIME:?}"))
        .with(format!("simulation.method=\"{method}\""))
        .with("simulation.max_steps=2000000");
    Case {
        name: format!("{}-{method}-{END_TIME}s", c.name),
        ..c
    }
}

/// The comparison runs: eccentric payloads by every method.
pub fn cases(plan: &Plan) -> Vec<Case> {
    masses(plan)
        .into_iter()
        .flat_map(|m| METHODS.iter().map(move |meth| method_case(plan, m, meth)))
        .collect()
}

/// Largest |a - b| of a sample quantity over the common samples.
fn max_diff(a: &CaseResult, b: &CaseResult, f: impl Fn(&flexarm_core::sim::Sample) -> f64) -> f64 {
    a.samples
        .iter()
        .zip(&b.samples)
        .map(|(x, y)| (f(x) - f(y)).abs())
        .fold(0.0, f64::max)
}

/// Section 7.
pub fn section(w: &mut Writer) -> Result<(), CliError> {
    w.md.heading(
        2,
        "7. Stiff against explicit integration (thesis chapter 4)",
    );
    let plan = w.plan;
    let mut rows = Vec::new();
    let (mut rk_costlier, mut bdf_cheaper, mut n) = (0, 0, 0);
    let mut ratios = Vec::new();
    let mut worst: f64 = 0.0;
    for m in masses(plan) {
        let runs: Vec<&CaseResult> = METHODS
            .iter()
            .map(|meth| w.res.get(&method_case(plan, m, meth)))
            .collect::<Result<_, _>>()?;
        let reference = runs[0];
        for (meth, r) in METHODS.iter().zip(&runs) {
            let st = &r.summary.stats;
            let dth = 1e3
                * max_diff(r, reference, |s| s.theta[0])
                    .max(max_diff(r, reference, |s| s.theta[1]));
            let dw = 1e3 * max_diff(r, reference, |s| s.w_tip[1]);
            if r.complete() {
                worst = worst.max(dth);
            }
            rows.push(vec![
                format!("{m}"),
                meth.to_string(),
                r.summary.status.clone(),
                st.steps.to_string(),
                st.rejected_steps.to_string(),
                st.rhs_evals.to_string(),
                st.jacobian_evals.to_string(),
                st.lu_factorizations.to_string(),
                num(Some(dth), 2),
                num(Some(dw), 2),
            ]);
        }
        let rhs = |k: usize| runs[k].summary.stats.rhs_evals;
        n += 1;
        rk_costlier += usize::from(rhs(3) > rhs(0));
        bdf_cheaper += usize::from(rhs(1) < rhs(3));
        ratios.push(rhs(3) as f64 / rhs(1) as f64);
    }
    w.md.para(&format!(
        "The eccentric payloads of section 3 for the move and {} s after it, rtol 1e-6, atol \
         1e-8, by each of flexarm's integrators (docs/integrators.md): esdirk34 (L-stable \
         ESDIRK), bdf (variable-order BDF, Gear's method as the thesis \
         used it), trbdf2 and rk (explicit Tsitouras 5(4)). The last two columns are the \
         largest differences from esdirk34 in the joint angles and in link 2's tip \
         deflection: the methods agree to {} mrad. Wall times are in the timing section.",
        END_TIME - 1.0,
        num(Some(worst), 2)
    ));
    w.md.table(
        &[
            "payload (kg)",
            "method",
            "status",
            "steps",
            "rejected",
            "RHS evals",
            "Jacobians",
            "LU",
            "max |d theta| (mrad)",
            "max |d w2| (mm)",
        ],
        &rows,
    );
    let m0 = plan.masses[0];
    // The runs of section 3 use `auto`: name the method it picked with its step count.
    let steps = |arm| -> Result<String, CliError> {
        let s = &w.res.get(&case(plan, arm, m0))?.summary;
        Ok(format!("{} steps ({})", s.stats.steps, s.solver.method))
    };
    let (ecc, cen) = (steps(Arm::Eccentric)?, steps(Arm::Centred)?);
    let why = format!(
        "the eccentric payload excites the arm's fast elastic modes (up to 1407 rad/s with \
         the joints locked, `flexarm modes`) above the tolerance, and they ring undamped for \
         the whole record: `auto` takes {ecc} for the {m0} kg eccentric run against \
         {cen} centred. Every method must then follow them, and an implicit step costs more \
         than an explicit one. The stiff methods win where the fast modes are stiffer or \
         damped (stiffness study, docs/integrators.md)"
    );
    w.claims.push(Claim::new(
        "Explicit Runge-Kutta is not well suited to these stiff equations; a stiff method is much faster (chapter 4, line 672)",
        format!("rk needs more right-hand-side evaluations than esdirk34 in {rk_costlier} of {n} runs (table above)"),
        Verdict::from_count(rk_costlier, n),
        &why,
    ));
    w.claims.push(Claim::new(
        "Gear's method proceeds much more quickly than Runge-Kutta (chapter 4, line 672)",
        format!(
            "bdf needs fewer right-hand-side evaluations than rk in {bdf_cheaper} of {n} runs (rk / bdf: {})",
            ratios.iter().map(|r| num(Some(*r), 3)).collect::<Vec<_>>().join(", ")
        ),
        Verdict::from_count(bdf_cheaper, n),
        "variable-order BDF (orders 3 to 5) is not stable near the imaginary axis, where the undamped link vibrations sit, so it takes small steps there (docs/integrators.md); L-stable one-step methods are the stiff solvers that pay off here",
    ));
    Ok(())
}

/// One line of the timing section: the comparison runs' wall times.
pub fn timing_line(res: &Results) -> String {
    let parts: Vec<String> = res
        .all()
        .filter(|r| r.case.name.ends_with(&format!("-{END_TIME}s")))
        .map(|r| format!("{} {:.3} s", r.case.name, r.summary.stats.wall_time_s))
        .collect();
    format!(
        "integrator comparison (section 7), integration wall time: {}",
        parts.join(", ")
    )
}
