//! Section 4: structural damping (thesis figures 24 to 26), and the bisection for the
//! damping ratio each eccentric payload needs.
//!
//! Criterion (figure 26): the smallest damping ratio zeta, on every elastic coordinate,
//! for which the eccentric payload's end-effector vibration stays within 1 mm no later
//! after the move than the same payload's does when centred and undamped. It is found by
//! bisection on [0, `Plan::max_damping_ratio`], assuming the settling time falls as zeta
//! grows; the answer is the upper end of the final bracket, so it meets the criterion.

use super::cases::{case, damped, Arm, Plan};
use super::claims::{Claim, Verdict};
use super::measures::{ee_residual_rms, ee_settling, joint_disturbance};

use super::writer::Writer;
use crate::error::CliError;
use crate::plot::{Chart, Series};
use crate::study::figures::{difference, payload_color, vibration_mm};
use crate::study::markdown::num;
use crate::study::runner::{run_case, Case, CaseResult};

/// Damping ratio of the showcase runs of figures 24 and 25 (dimensionless).
pub const SHOWCASE_ZETA: f64 = 0.02;

/// The showcase payload, eccentric, with [`SHOWCASE_ZETA`].
pub fn showcase_case(plan: &Plan) -> Case {
    damped(plan, Arm::Eccentric, plan.showcase_mass, SHOWCASE_ZETA)
}

/// The damping ratio one payload needs.
#[derive(Clone, Debug, PartialEq)]
pub enum Need {
    /// The centred payload's vibration does not settle within the record: no target.
    NoTarget,
    /// The undamped eccentric payload already settles as soon as the centred one.
    None,
    /// Found: the ratio, and the settling time (s) it gives.
    Ratio(f64, f64),
    /// Even the bracket's upper end does not meet the criterion.
    AboveMax,
}

/// The result for one payload mass.
#[derive(Clone, Debug, PartialEq)]
pub struct Required {
    /// Payload mass (kg).
    pub mass: f64,
    /// Centred, undamped settling time after the move (s), the target.
    pub target: Option<f64>,
    /// Eccentric, undamped settling time after the move (s).
    pub undamped: Option<f64>,
    /// The answer.
    pub need: Need,
}

/// The required damping ratio of the payload `mass`, with every run it took: its centred
/// and eccentric undamped runs (the target and the undamped settling time), then, if the
/// eccentric payload settles later, the bracket's upper end and `plan.bisection_steps`
/// bisection steps, one run each, in sequence (each step needs the one before). `tick` is
/// called after each run. The payloads' chains are independent and run in parallel.
pub fn required_ratio(
    plan: &Plan,
    mass: f64,
    tick: &(dyn Fn() + Sync),
) -> Result<(Required, Vec<CaseResult>), CliError> {
    let mut runs = Vec::new();
    let mut run = |c: &Case| -> Result<Option<f64>, CliError> {
        let r = run_case(c)?;
        tick();
        let settling = ee_settling(&r);
        runs.push(r);
        Ok(settling)
    };
    let target = run(&case(plan, Arm::Centred, mass))?;
    let undamped = run(&case(plan, Arm::Eccentric, mass))?;
    let meets = |s: Option<f64>, t: f64| s.is_some_and(|s| s <= t);
    let need = match (target, undamped) {
        (None, _) => Need::NoTarget,
        (Some(t), Some(u)) if u <= t => Need::None,
        (Some(t), _)
            if !meets(
                run(&damped(plan, Arm::Eccentric, mass, plan.max_damping_ratio))?,
                t,
            ) =>
        {
            Need::AboveMax
        }
        (Some(t), _) => {
            let (mut lo, mut hi) = (0.0, plan.max_damping_ratio);
            let mut settles = f64::NAN;
            for _ in 0..plan.bisection_steps {
                let mid = 0.5 * (lo + hi);
                match run(&damped(plan, Arm::Eccentric, mass, mid))? {
                    s if meets(s, t) => {
                        hi = mid;
                        settles = s.unwrap_or(f64::NAN);
                    }
                    _ => lo = mid,
                }
            }
            if settles.is_nan() {
                // no step met it: the answer is the bracket's upper end, run first
                settles = runs
                    .iter()
                    .find(|r| r.case == damped(plan, Arm::Eccentric, mass, hi))
                    .and_then(ee_settling)
                    .unwrap_or(f64::NAN);
            }
            Need::Ratio(hi, settles)
        }
    };
    Ok((
        Required {
            mass,
            target,
            undamped,
            need,
        },
        runs,
    ))
}

fn need_text(n: &Need, max: f64) -> String {
    match n {
        Need::NoTarget => "no target: the centred payload does not settle within the record".into(),
        Need::None => "0 (already settles as soon as centred)".into(),
        Need::Ratio(z, t) => format!(
            "{} (settles after {} s)",
            num(Some(*z), 3),
            num(Some(*t), 3)
        ),
        Need::AboveMax => format!("above {max}"),
    }
}

/// Section 4: figures 24 to 26 and their claims.
pub fn section(w: &mut Writer, required: &[Required]) -> Result<(), CliError> {
    w.md.heading(2, "4. Structural damping, thesis figures 24 to 26");
    let plan = w.plan;
    let m = plan.showcase_mass;
    let i = plan.masses.iter().position(|x| *x == m).unwrap_or(0);
    let rr = w.res.get(&case(plan, Arm::Rigid, m))?;
    let e = w.res.get(&case(plan, Arm::Eccentric, m))?;
    let d = w.res.get(&showcase_case(plan))?;
    let col = payload_color(i);
    let z = SHOWCASE_ZETA;
    let mut charts = Vec::new();
    for j in 0..2 {
        charts.push(
            Chart::new(
                format!("theta{} - theta{}(RR), {m} kg eccentric", j + 1, j + 1),
                "time t (s)",
                "difference (mrad)",
            )
            .with(difference(e, rr, "undamped", 1e3, |s| s.theta[j]).color(col))
            .with(
                difference(d, rr, &format!("zeta = {z}"), 1e3, |s| s.theta[j])
                    .color(2)
                    .dashed(true),
            ),
        );
    }
    let (du, dd) = (joint_disturbance(e, rr, 1), joint_disturbance(d, rr, 1));
    let caption = format!(
        "Figure 24. Joint histories of the {m} kg eccentric payload relative to model RR, \
         undamped and with structural damping ratio {z} on every elastic coordinate. After the \
         move joint 2 departs from RR by up to {} mrad undamped and {} mrad damped (joint 1: {} \
         and {} mrad).",
        num(du.map(|x| 1e3 * x), 3),
        num(dd.map(|x| 1e3 * x), 3),
        num(joint_disturbance(e, rr, 0).map(|x| 1e3 * x), 3),
        num(joint_disturbance(d, rr, 0).map(|x| 1e3 * x), 3),
    );
    w.figure(
        "fig24_damping_joints",
        "",
        &charts,
        1,
        &caption,
        &[e, d, rr],
    )?;
    w.claims.push(Claim::new(
        "Structural damping gives a definite improvement in the joint transients (line 710)",
        format!("{m} kg eccentric, zeta = {z}: joint-2 disturbance after the move {} mrad, against {} mrad undamped", num(dd.map(|x| 1e3 * x), 3), num(du.map(|x| 1e3 * x), 3)),
        Verdict::from_bool(dd < du),
        "the joint disturbance comes from the servo's response to the vibration; damping of the elastic coordinates alone need not reduce it",
    ));
    let chart = Chart::new(
        format!("End-effector vibration after the move, {m} kg eccentric"),
        "time t (s)",
        "v (mm)",
    )
    .with(vibration_mm(e, "undamped", e.move_end).color(col))
    .with(
        vibration_mm(d, &format!("zeta = {z}"), d.move_end)
            .color(2)
            .dashed(true),
    );
    let (ru, rd) = (ee_residual_rms(e), ee_residual_rms(d));
    let caption = format!(
        "Figure 25. End-effector vibration of the {m} kg eccentric payload after the move, \
         undamped and with zeta = {z}. The RMS vibration after the move falls from {} mm to {} \
         mm; it stays within 1 mm after: {} damped, {} undamped.",
        num(ru.map(|x| 1e3 * x), 3),
        num(rd.map(|x| 1e3 * x), 3),
        super::measures::settle_text(d, plan.end_time),
        super::measures::settle_text(e, plan.end_time),
    );
    w.figure(
        "fig25_damping_vibration",
        "",
        &[chart],
        1,
        &caption,
        &[e, d],
    )?;
    w.claims.push(Claim::new(
        "Damping reduces the severity of the bending-torsion vibration at the end effector (line 710)",
        format!("{m} kg eccentric: RMS vibration after the move {} mm with zeta = {z}, {} mm without", num(rd.map(|x| 1e3 * x), 3), num(ru.map(|x| 1e3 * x), 3)),
        Verdict::from_bool(rd < ru),
        "",
    ));
    // Figure 26.
    let found: Vec<(f64, f64)> = required
        .iter()
        .filter_map(|r| match r.need {
            Need::Ratio(z, _) => Some((r.mass, z)),
            Need::None => Some((r.mass, 0.0)),
            _ => None,
        })
        .collect();
    let chart = Chart::new(
        "Damping ratio required against payload mass",
        "payload mass (kg)",
        "required zeta (-)",
    )
    .with(
        Series::new(
            "eccentric, to settle as the centred payload does",
            found.clone(),
        )
        .color(1),
    );
    let rises = found.windows(2).filter(|p| p[1].1 >= p[0].1).count();
    let pairs = found.len().saturating_sub(1);
    let resolution = plan.max_damping_ratio / f64::powi(2.0, plan.bisection_steps as i32);
    let caption = format!(
        "Figure 26. The smallest damping ratio (all elastic coordinates) for which the eccentric \
         payload's end-effector vibration stays within 1 mm no later after the move than the \
         centred, undamped payload's; bisection on [0, {}] to a resolution of {}, assuming the \
         settling time falls as zeta grows. Payloads whose centred vibration never settles \
         within the record have no target and are left out. The required ratio does not \
         decrease from one payload to the next in {rises} of {pairs} steps.",
        plan.max_damping_ratio,
        num(Some(resolution), 2),
    );
    let used: Vec<&crate::study::runner::CaseResult> = required
        .iter()
        .filter_map(|r| match r.need {
            Need::Ratio(z, _) => w.res.get(&damped(plan, Arm::Eccentric, r.mass, z)).ok(),
            _ => None,
        })
        .collect();
    w.figure("fig26_required_damping", "", &[chart], 1, &caption, &used)?;
    let rows: Vec<Vec<String>> = required
        .iter()
        .map(|r| {
            vec![
                format!("{}", r.mass),
                num(r.target, 3),
                num(r.undamped, 3),
                need_text(&r.need, plan.max_damping_ratio),
            ]
        })
        .collect();
    w.md.table(
        &[
            "payload (kg)",
            "centred settling (s)",
            "eccentric undamped settling (s)",
            "required zeta",
        ],
        &rows,
    );
    w.claims.push(Claim::new(
        "The damping ratio required increases with the payload mass (line 710, figure 26)",
        format!(
            "required zeta for {}: {}",
            found.iter().map(|p| format!("{} kg", p.0)).collect::<Vec<_>>().join(", "),
            found.iter().map(|p| num(Some(p.1), 3)).collect::<Vec<_>>().join(", ")
        ),
        if pairs == 0 { Verdict::Undecided } else { Verdict::from_count(rises, pairs) },
        "the settling time is a threshold crossing: a payload whose undamped vibration dips under 1 mm early needs little damping whatever its mass; the thesis does not state its criterion",
    ));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::runner::run_case;

    #[test]
    fn bisection_finds_a_ratio_that_meets_the_criterion_and_one_step_less_does_not() {
        let plan = Plan {
            masses: vec![3.0],
            end_time: 5.0,
            bisection_steps: 4,
            max_damping_ratio: 0.2,
            showcase_mass: 3.0,
        };
        let ticks = std::sync::atomic::AtomicUsize::new(0);
        let tick = || {
            ticks.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        };
        let (req, runs) = required_ratio(&plan, 3.0, &tick).unwrap();
        let target = req.target.expect("3 kg centred settles within 5 s");
        assert!(req.undamped.unwrap() > target, "{req:?}");
        let Need::Ratio(z, t) = req.need else {
            panic!("{req:?}")
        };
        assert!(t <= target, "{t} > {target}");
        // Resolution 0.2 / 2^4: one resolution step less damping misses the target.
        let less = z - 0.2 / 16.0;
        assert!(less >= 0.0);
        let r = run_case(&damped(&plan, Arm::Eccentric, 3.0, less)).unwrap();
        assert!(
            ee_settling(&r).is_none_or(|s| s > target),
            "zeta {less} already meets"
        );
        // Centred, eccentric, the bracket's upper end and four steps, one run each.
        assert_eq!(runs.len(), 7);
        assert_eq!(ticks.into_inner(), 7);
    }
}
