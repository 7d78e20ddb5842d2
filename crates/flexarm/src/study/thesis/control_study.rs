//! Sections 5 and 6: nonlinear feedback of the Coriolis, centripetal and gravity torques
//! against plain individual joint control (thesis figure 27), and bang-bang against
//! ramped moves on the flexible arm.

use super::cases::{case, with_law, with_profile, Arm, Plan};
use super::claims::{Claim, Verdict};
use super::measures::{ee_peak, ee_residual_rms, overshoot, settling};
use super::writer::Writer;
use crate::error::CliError;
use crate::plot::{Chart, Series};
use crate::study::figures::{payload_color, points, vibration_mm};
use crate::study::markdown::num;
use crate::study::runner::{Case, CaseResult};
use crate::study::vibration::high_frequency_rms;

/// Width of the moving average that separates "high-frequency" vibration (s): 20 ms,
/// i.e. content above about 50 Hz; link 2's first bending mode is below 12 Hz.
pub const HF_WINDOW: f64 = 0.02;

/// A metric (None where it does not exist) against payload mass (kg).
type ByMass = Vec<(f64, Option<f64>)>;

/// The payloads of the profile comparison: the lightest and the showcase payload.
fn profile_masses(plan: &Plan) -> Vec<f64> {
    let mut v = vec![plan.masses[0]];
    if plan.showcase_mass != plan.masses[0] {
        v.push(plan.showcase_mass);
    }
    v
}

/// Bang-bang runs of the eccentric payloads compared in section 6 (the ramped runs are
/// the payload sweep's).
pub fn profile_cases(plan: &Plan) -> Vec<Case> {
    profile_masses(plan)
        .into_iter()
        .map(|m| with_profile(plan, Arm::Eccentric, m, "bang-bang"))
        .collect()
}

/// Section 5: figure 27.
pub fn feedback_section(w: &mut Writer) -> Result<(), CliError> {
    w.md.heading(
        2,
        "5. Nonlinear feedback against individual joint control, thesis figure 27",
    );
    w.md.para(
        "The nonlinear law adds to each joint's ijc servo loop the Coriolis, centripetal and \
         gravity torques of the rigid model, computed from the measured joint angles and rates \
         and fed forward through the amplifier (docs/control.md). Both laws move the eccentric \
         payloads.",
    );
    let plan = w.plan;
    let mut data: [[ByMass; 4]; 2] = Default::default();
    let mut used = Vec::new();
    let mut rows = Vec::new();
    let (mut less_os, mut more_os, mut less_ts) = (0, 0, 0);
    for &m in &plan.masses {
        let ijc = w.res.get(&case(plan, Arm::Eccentric, m))?;
        let nl = w.res.get(&with_law(plan, Arm::Eccentric, m, "nonlinear"))?;
        for (k, r) in [ijc, nl].into_iter().enumerate() {
            for j in 0..2 {
                data[k][j].push((m, overshoot(r, j)));
                data[k][2 + j].push((m, settling(r, j)));
            }
        }
        for j in 0..2 {
            less_os += usize::from(overshoot(nl, j) < overshoot(ijc, j));
            more_os += usize::from(overshoot(nl, j) > overshoot(ijc, j));
            less_ts += usize::from(settling(nl, j) < settling(ijc, j));
        }
        rows.push(vec![
            format!("{m}"),
            format!(
                "{} / {}",
                num(overshoot(ijc, 0), 3),
                num(overshoot(nl, 0), 3)
            ),
            format!(
                "{} / {}",
                num(overshoot(ijc, 1), 3),
                num(overshoot(nl, 1), 3)
            ),
            format!("{} / {}", num(settling(ijc, 0), 4), num(settling(nl, 0), 4)),
            format!("{} / {}", num(settling(ijc, 1), 4), num(settling(nl, 1), 4)),
        ]);
        used.extend([ijc, nl]);
    }
    let titles = [
        ("Percent overshoot, joint 1", "overshoot (%)"),
        ("Percent overshoot, joint 2", "overshoot (%)"),
        ("2 % settling time, joint 1", "settling time (s)"),
        ("2 % settling time, joint 2", "settling time (s)"),
    ];
    let charts: Vec<Chart> = titles
        .iter()
        .enumerate()
        .map(|(k, (t, y))| {
            Chart::new(*t, "payload mass (kg)", *y)
                .with(Series::new("ijc", points(data[0][k].clone())).color(0))
                .with(
                    Series::new("nonlinear feedback", points(data[1][k].clone()))
                        .color(1)
                        .dashed(true),
                )
        })
        .collect();
    let n = plan.masses.len();
    let caption = format!(
        "Figure 27. Overshoot and settling time of each joint with plain ijc and with nonlinear \
         feedback, eccentric payloads. Of the {} joint-payload pairs, nonlinear feedback lowers \
         the overshoot in {less_os} and raises it in {more_os}, and shortens the 2 % settling \
         time in {less_ts}.",
        2 * n
    );
    w.figure("fig27_nonlinear_feedback", "", &charts, 2, &caption, &used)?;
    w.md.table(
        &[
            "payload (kg)",
            "overshoot 1 (%) ijc / nonlinear",
            "overshoot 2 (%) ijc / nonlinear",
            "settling 1 (s) ijc / nonlinear",
            "settling 2 (s) ijc / nonlinear",
        ],
        &rows,
    );
    w.claims.push(Claim::new(
        "Nonlinear feedback of Coriolis, centripetal and gravity torques lowers the peak overshoot (lines 716, 732)",
        format!("overshoot lower in {less_os} and higher in {more_os} of {} joint-payload pairs", 2 * n),
        Verdict::from_count(less_os, 2 * n),
        "the compensation is computed from the rigid model and fed through the amplifier; where ijc does not overshoot at all (joint 1) the added torque can make it overshoot slightly. The thesis compensated only some of the terms (line 716) and does not say which",
    ));
    w.claims.push(Claim::new(
        "Nonlinear feedback shortens the settling time (lines 716, 732)",
        format!("2 % settling shorter in {less_ts} of {} joint-payload pairs", 2 * n),
        Verdict::from_count(less_ts, 2 * n),
        "the 2 % settling time is set by the rigid-body response, which both laws track alike to within a few milliseconds",
    ));
    Ok(())
}

fn early(r: &CaseResult) -> Option<f64> {
    ee_peak(r, 0.0, 0.25)
}

fn high_frequency(r: &CaseResult) -> Option<f64> {
    high_frequency_rms(&r.times(), &r.vibration, HF_WINDOW, 0.0, r.move_end)
}

/// Section 6: bang-bang against ramp.
pub fn profile_section(w: &mut Writer) -> Result<(), CliError> {
    w.md.heading(2, "6. Bang-bang against ramped moves on the flexible arm");
    let plan = w.plan;
    let mut charts = Vec::new();
    let mut used = Vec::new();
    let mut rows = Vec::new();
    let (mut more_hf, mut more_steps, mut count) = (0, 0, 0);
    let mut step_ratios = Vec::new();
    for m in profile_masses(plan) {
        let i = plan.masses.iter().position(|x| *x == m).unwrap_or(0);
        let ramp = w.res.get(&case(plan, Arm::Eccentric, m))?;
        let bb = w
            .res
            .get(&with_profile(plan, Arm::Eccentric, m, "bang-bang"))?;
        charts.push(
            Chart::new(
                format!("End-effector vibration, {m} kg eccentric, first 1.5 s"),
                "time t (s)",
                "v (mm)",
            )
            .with(
                Series::new(
                    "ramp",
                    vibration_mm(ramp, "", 0.0)
                        .points
                        .into_iter()
                        .filter(|p| p.0 <= 1.5)
                        .collect(),
                )
                .color(payload_color(i)),
            )
            .with(
                Series::new(
                    "bang-bang",
                    vibration_mm(bb, "", 0.0)
                        .points
                        .into_iter()
                        .filter(|p| p.0 <= 1.5)
                        .collect(),
                )
                .color(1)
                .dashed(true),
            ),
        );
        count += 1;
        more_hf += usize::from(high_frequency(bb) > high_frequency(ramp));
        more_steps += usize::from(bb.summary.stats.steps > ramp.summary.stats.steps);
        step_ratios.push(bb.summary.stats.steps as f64 / ramp.summary.stats.steps as f64);
        for (name, r) in [("ramp", ramp), ("bang-bang", bb)] {
            rows.push(vec![
                format!("{m}"),
                name.to_string(),
                num(early(r).map(|x| 1e3 * x), 3),
                num(high_frequency(r).map(|x| 1e3 * x), 3),
                num(ee_residual_rms(r).map(|x| 1e3 * x), 3),
                r.summary.stats.steps.to_string(),
            ]);
        }
        used.extend([ramp, bb]);
    }
    let caption =
        format!(
        "Bang-bang against ramped reference (same start, goal and duration), eccentric payloads. \
         The bang-bang profile's step in acceleration at the start, middle and end of the move \
         excites the fast modes: the vibration content above ~50 Hz (v minus its {} ms moving \
         average, RMS over the move) is larger in {more_hf} of {count} cases, and the solver \
         needs more steps in {more_steps} of {count}. During the move v also holds the \
         difference between the static sag at the start and at the goal ({} mm at t = 0 \
         with {} kg).",
        1e3 * HF_WINDOW,
        num(used.last().and_then(|r| r.vibration.first()).map(|v| 1e3 * v), 3),
        profile_masses(plan).last().copied().unwrap_or(0.0),
    );
    w.figure("fig_bang_bang_vs_ramp", "", &charts, 1, &caption, &used)?;
    w.md.table(
        &[
            "payload (kg)",
            "profile",
            "largest v in the first 0.25 s (mm)",
            "v above ~50 Hz, RMS over the move (mm)",
            "RMS v after the move (mm)",
            "solver steps",
        ],
        &rows,
    );
    w.claims.push(Claim::new(
        "A bang-bang (step acceleration) input induces high-frequency structural vibration early in the motion (line 684)",
        format!("high-frequency vibration larger with bang-bang in {more_hf} of {count} cases (table above)"),
        Verdict::from_count(more_hf, count),
        "",
    ));
    w.claims.push(Claim::new(
        "Bang-bang moves make the integration far more time consuming (line 684)",
        format!(
            "bang-bang / ramp solver steps: {}",
            step_ratios.iter().map(|r| num(Some(*r), 3)).collect::<Vec<_>>().join(", ")
        ),
        // "Far more": at least 1.5 times the steps counts as agreement; more, as partial.
        if step_ratios.iter().all(|r| *r >= 1.5) {
            Verdict::Agrees
        } else if more_steps > 0 {
            Verdict::Partly
        } else {
            Verdict::Disagrees
        },
        "the eccentric runs' cost is set by the fast modes that ring through the whole record whatever the profile; the step in acceleration adds little to it. The thesis's Gear code may also have restarted at each discontinuity of the profile",
    ));
    Ok(())
}
