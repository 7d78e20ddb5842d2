//! Figures 22 and 23 (end of section 3): the end-effector vibration after the move and
//! the mean dynamic error, eccentric payloads against centred ones.

use super::cases::{case, Arm};
use super::claims::{Claim, Verdict};
use super::measures::*;
use super::writer::Writer;
use crate::error::CliError;
use crate::plot::{Chart, Series};
use crate::study::figures::{payload_color, points, vibration_mm, REFERENCE_COLOR};
use crate::study::markdown::num;

const T: &str = "time t (s)";

/// Figures 22 and 23: end-effector vibration and mean dynamic error, eccentric against centred.
pub fn end_effector(w: &mut Writer) -> Result<(), CliError> {
    let masses = w.plan.masses.clone();
    let shown = [masses[0], masses[masses.len() - 1]];
    let mut charts = Vec::new();
    let mut used = Vec::new();
    for m in shown {
        let i = masses.iter().position(|x| *x == m).unwrap_or(0);
        let e = w.res.get(&case(w.plan, Arm::Eccentric, m))?;
        let c = w.res.get(&case(w.plan, Arm::Centred, m))?;
        charts.push(
            Chart::new(
                format!("End-effector vibration after the move, {m} kg"),
                T,
                "v (mm)",
            )
            .with(vibration_mm(e, "eccentric", e.move_end).color(payload_color(i)))
            .with(
                vibration_mm(c, "centred", c.move_end)
                    .color(REFERENCE_COLOR)
                    .dashed(true),
            ),
        );
        used.extend([e, c]);
    }
    let mut rows = Vec::new();
    let (mut longer, mut larger, mut bigger_mde) = (0, 0, 0);
    let (mut mde_e, mut mde_c) = (Vec::new(), Vec::new());
    for &m in &masses {
        let e = w.res.get(&case(w.plan, Arm::Eccentric, m))?;
        let c = w.res.get(&case(w.plan, Arm::Centred, m))?;
        let (se, sc) = (ee_settling(e), ee_settling(c));
        let later = match (se, sc) {
            (Some(a), Some(b)) => a > b,
            (None, Some(_)) => true,
            _ => false,
        };
        longer += usize::from(later);
        larger += usize::from(ee_residual_rms(e) > ee_residual_rms(c));
        bigger_mde += usize::from(mean_dynamic_error(e) > mean_dynamic_error(c));
        mde_e.push((m, mean_dynamic_error(e).map(|x| 1e3 * x)));
        mde_c.push((m, mean_dynamic_error(c).map(|x| 1e3 * x)));
        rows.push(vec![
            format!("{m}"),
            format!(
                "{} / {}",
                settle_text(e, w.plan.end_time),
                settle_text(c, w.plan.end_time)
            ),
            format!(
                "{} / {}",
                num(ee_residual_rms(e).map(|x| 1e3 * x), 3),
                num(ee_residual_rms(c).map(|x| 1e3 * x), 3)
            ),
            format!(
                "{} / {}",
                num(mean_dynamic_error(e).map(|x| 1e3 * x), 3),
                num(mean_dynamic_error(c).map(|x| 1e3 * x), 3)
            ),
        ]);
    }
    let n = masses.len();
    let e_heavy = w.res.get(&case(w.plan, Arm::Eccentric, shown[1]))?;
    let caption = format!(
        "Figure 22. End-effector vibration v about the resting shape at the goal after the \
         move, eccentric (solid) against centred (dashed). With the eccentric payload its RMS is larger for {larger} of {n} payloads and it takes longer to \
         stay within 1 mm for {longer} of {n}. With {} kg eccentric the vibration is still {} mm \
         at the end of the {} s record.",
        shown[1],
        num(e_heavy.vibration.last().map(|x| 1e3 * x), 3),
        w.plan.end_time,
    );
    w.figure(
        "fig22_end_effector_vibration",
        "",
        &charts,
        2,
        &caption,
        &used,
    )?;
    let chart = Chart::new(
        "Mean dynamic error of the end effector over the move",
        "payload mass (kg)",
        "mean |pc - pc_rigid| (mm)",
    )
    .with(Series::new("eccentric", points(mde_e.clone())).color(1))
    .with(
        Series::new("centred", points(mde_c.clone()))
            .color(0)
            .dashed(true),
    );
    let rel: Vec<f64> = mde_e
        .iter()
        .zip(&mde_c)
        .filter_map(|(a, b)| Some(100.0 * (a.1? / b.1? - 1.0)))
        .collect();
    let caption = format!(
        "Figure 23. Mean dynamic error, the time mean of |pc - pc_rigid| over the move \
         (summary metric end_effector.mean_dynamic_error_m), against payload mass: from {} mm \
         ({} kg) to {} mm ({} kg) eccentric. The eccentric payload's is larger for \
         {bigger_mde} of {n} payloads, by {} to {} %.",
        num(mde_e[0].1, 3),
        masses[0],
        num(mde_e[n - 1].1, 3),
        masses[n - 1],
        num(rel.iter().copied().reduce(f64::min), 2),
        num(rel.iter().copied().reduce(f64::max), 2),
    );
    w.figure("fig23_mean_dynamic_error", "", &[chart], 1, &caption, &used)?;
    w.md.table(
        &[
            "payload (kg)",
            "v within 1 mm after the move: ecc / centred",
            "RMS v after the move (mm): ecc / centred",
            "mean dynamic error (mm): ecc / centred",
        ],
        &rows,
    );
    w.claims.push(Claim::new(
        "Eccentric payloads give end-effector vibration of higher amplitude than centred ones, taking longer to settle (lines 704, 728)",
        format!("RMS vibration after the move larger for {larger} of {n} payloads; 1 mm settling later for {longer} of {n}"),
        Verdict::from_count(larger.min(longer), n),
        "the planar bending of link 2 dominates the vibration in both cases; the eccentric load's torsion adds to it but little, since link 2's torsion frequency is far above its bending frequency",
    ));
    w.claims.push(Claim::new(
        "With 14 kg eccentric, over ten seconds pass before the end-effector vibrations cease (line 704)",
        format!("{} kg eccentric: v still {} mm at {} s; stays within 1 mm after the move's end: {}", shown[1], num(e_heavy.vibration.last().map(|x| 1e3 * x), 3), w.plan.end_time, settle_text(e_heavy, w.plan.end_time)),
        match ee_settling(e_heavy) {
            _ if shown[1] != 14.0 => Verdict::Undecided,
            Some(t) => Verdict::from_bool(t + e_heavy.move_end > 10.0),
            None if w.plan.end_time >= 10.0 => Verdict::Agrees,
            None => Verdict::Undecided,
        },
        "the vibration settles sooner in flexarm",
    ));
    w.claims.push(Claim::new(
        "The mean dynamic error of the end effector is generally larger with an eccentric payload (line 704)",
        format!("larger for {bigger_mde} of {n} payloads"),
        Verdict::from_count(bigger_mde, n),
        "the error is dominated by link 2's planar bending, which both payloads excite alike",
    ));
    Ok(())
}
