//! Sections 1 to 3: the rigid reference (figure 11), the centred payload (12, 13) and
//! the eccentric payloads of 1 to 14 kg (14 to 23).

use super::cases::{case, mass_tag, Arm};
use super::claims::{Claim, Verdict};
use super::measures::*;
use super::writer::Writer;
use crate::error::CliError;
use crate::plot::{Chart, Series};
use crate::study::figures::{
    difference, over_time, payload_color, points, vibration_mm, REFERENCE_COLOR,
};
use crate::study::markdown::num;

const DEG: f64 = 180.0 / std::f64::consts::PI;
const T: &str = "time t (s)";

/// Section 1: model RR on the move with every payload (figure 11).
pub fn rigid_reference(w: &mut Writer) -> Result<(), CliError> {
    w.md.heading(2, "1. The rigid arm (model RR), thesis figure 11");
    let mut chart = Chart::new("Joint angles of model RR", T, "angle (deg)");
    let mut rows = Vec::new();
    let mut used = Vec::new();
    for (i, &m) in w.plan.masses.iter().enumerate() {
        let r = w.res.get(&case(w.plan, Arm::Rigid, m))?;
        chart = chart
            .with(
                over_time(r, &format!("theta1, {m} kg"), 0.0, DEG, |s| s.theta[0])
                    .color(payload_color(i)),
            )
            .with(
                over_time(r, &format!("theta2, {m} kg"), 0.0, DEG, |s| s.theta[1])
                    .color(payload_color(i))
                    .dashed(true),
            );
        rows.push(vec![
            format!("{m}"),
            num(overshoot(r, 0), 3),
            num(overshoot(r, 1), 3),
            num(settling(r, 0), 4),
            num(settling(r, 1), 4),
            num(lag(r, 0).map(|x| 1e3 * x), 3),
            num(lag(r, 1).map(|x| 1e3 * x), 3),
            num(peak_voltage(r, 0), 3),
            num(peak_voltage(r, 1), 3),
        ]);
        used.push(r);
    }
    let (first, last) = (used[0], used[used.len() - 1]);
    // The largest joint-2 overshoot and its payload.
    let (os_max, os_mass) = used
        .iter()
        .zip(&w.plan.masses)
        .filter_map(|(r, m)| Some((overshoot(r, 1)?, *m)))
        .fold(
            (f64::NEG_INFINITY, f64::NAN),
            |a, b| if b.0 > a.0 { b } else { a },
        );
    let range = |j: usize| {
        let v: Vec<f64> = used.iter().filter_map(|r| settling(r, j)).collect();
        (
            v.iter().copied().reduce(f64::min),
            v.iter().copied().reduce(f64::max),
        )
    };
    let (s_lo, s_hi) = (range(1).0, range(0).1);
    let caption = format!(
        "Figure 11. Model RR moving from 15 / 15 to 45 / 45 deg in 1 s (ramp, individual joint \
         control of the servos, P = 100 rad/s) with each eccentric payload; solid theta1, dashed \
         theta2. Both joints reach the goal smoothly: overshoot at most {} % (joint 2, {os_mass} \
         kg), 2 % settling {} to {} s after the start. Joint 2 lags its reference by {} ms ({} \
         kg) down to {} ms ({} kg): the designed loop lags a ramp by c r / (J P^2) \
         (docs/control.md), and the back-EMF damping c is fixed while the joint inertia J \
         grows with the payload.",
        num(Some(os_max), 3),
        num(s_lo, 3),
        num(s_hi, 3),
        num(lag(first, 1).map(|x| 1e3 * x), 3),
        w.plan.masses[0],
        num(lag(last, 1).map(|x| 1e3 * x), 3),
        w.plan.masses[w.plan.masses.len() - 1],
    );
    w.figure("fig11_rigid_joints", "", &[chart], 1, &caption, &used)?;
    w.md.table(
        &[
            "payload (kg)",
            "overshoot 1 (%)",
            "overshoot 2 (%)",
            "settling 1 (s)",
            "settling 2 (s)",
            "lag 1 (ms)",
            "lag 2 (ms)",
            "peak V1 (V)",
            "peak V2 (V)",
        ],
        &rows,
    );
    Ok(())
}

/// Section 2: TFTFEL with a centred payload (figures 12 and 13).
pub fn centred_payload(w: &mut Writer) -> Result<(), CliError> {
    w.md.heading(
        2,
        "2. TFTFEL with a centred payload, thesis figures 12 and 13",
    );
    let m = w.plan.masses[0];
    let r = w.res.get(&case(w.plan, Arm::Centred, m))?;
    let end = r.move_end;
    let s0 = r.samples[0];
    let during = |f: &dyn Fn(&flexarm_core::sim::Sample) -> f64| {
        let v: Vec<f64> = r.samples.iter().filter(|s| s.t <= end).map(f).collect();
        (
            v.iter().copied().fold(f64::INFINITY, f64::min),
            v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        )
    };
    let (w1_lo, w1_hi) = during(&|s| s.w_tip[0] - s0.w_tip[0]);
    let (w2_lo, w2_hi) = during(&|s| s.w_tip[1] - s0.w_tip[1]);
    let tips = Chart::new(
        format!("Tip deflections during the move, {m} kg centred"),
        T,
        "w - w(0) (mm)",
    )
    .with(
        over_time(r, "link 1 tip, w1 - w1(0)", 0.0, 1e3, |s| {
            s.w_tip[0] - s0.w_tip[0]
        })
        .color(0),
    )
    .with(
        over_time(r, "link 2 tip, w2 - w2(0)", 0.0, 1e3, |s| {
            s.w_tip[1] - s0.w_tip[1]
        })
        .color(1),
    );
    let link1 = Chart::new("Link 1 tip alone", T, "w1 - w1(0) (mm)")
        .with(over_time(r, "link 1 tip", 0.0, 1e3, |s| s.w_tip[0] - s0.w_tip[0]).color(0));
    let caption = format!(
        "Figure 12. Link flexure of TFTFEL carrying a centred {m} kg payload through the move \
         (w is along each link's z axis, positive in the direction of motion, measured from \
         the static sag at the start). Link 2 first bends back against the motion, by {} mm, \
         then forward by {} mm as the move decelerates; link 1's tip moves by {} to +{} mm.",
        num(Some(-1e3 * w2_lo), 3),
        num(Some(1e3 * w2_hi), 3),
        num(Some(1e3 * w1_lo), 2),
        num(Some(1e3 * w1_hi), 2),
    );
    w.figure(
        "fig12_centred_flexure",
        "",
        &[tips, link1],
        2,
        &caption,
        &[r],
    )?;
    w.claims.push(Claim::new(
        "With a centred payload, link 1's tip moves by hundredths of a millimetre (line 696)",
        format!("{m} kg centred: link-1 tip {} to +{} mm during the move", num(Some(1e3 * w1_lo), 2), num(Some(1e3 * w1_hi), 2)),
        Verdict::from_bool(w1_hi.abs().max(w1_lo.abs()) < 1e-3 && w1_hi.abs().max(w1_lo.abs()) > 5e-6),
        "link 1 is a reconstruction (100 x 3 mm tube, 0.5 m): the thesis gives neither its section nor its length",
    ));
    w.claims.push(Claim::new(
        "Link 2 flexes downward (against the motion) during the move (line 696)",
        format!("{m} kg centred: w2 - w2(0) reaches {} mm (back) and +{} mm (forward, while braking)", num(Some(1e3 * w2_lo), 3), num(Some(1e3 * w2_hi), 3)),
        Verdict::from_bool(w2_lo < 0.0),
        "the forward swing while braking is as large as the backward one; the thesis describes only the first",
    ));
    // Figure 13: residual vibration after the move, every centred payload.
    let mut vib = Chart::new(
        "End-effector vibration after the move, centred payloads",
        T,
        "v (mm)",
    );
    let mut tip2 = Chart::new("Link 2 tip deflection after the move", T, "w2 (mm)");
    let mut used = Vec::new();
    let mut rows = Vec::new();
    let n = w.plan.masses.len();
    for (i, &m) in w.plan.masses.iter().enumerate() {
        let r = w.res.get(&case(w.plan, Arm::Centred, m))?;
        if i == 0 || i == n / 2 || i == n - 1 {
            vib = vib.with(vibration_mm(r, &format!("{m} kg"), r.move_end).color(payload_color(i)));
            tip2 = tip2.with(
                over_time(r, &format!("{m} kg"), r.move_end, 1e3, |s| s.w_tip[1])
                    .color(payload_color(i)),
            );
        }
        rows.push(vec![
            format!("{m}"),
            num(ee_residual(r).map(|x| 1e3 * x), 3),
            num(ee_residual_rms(r).map(|x| 1e3 * x), 3),
            settle_text(r, w.plan.end_time),
        ]);
        used.push(r);
    }
    let light = used[0];
    let heavy = used[used.len() - 1];
    let caption = format!(
        "Figure 13 (three of the payloads drawn, all in the table). After the move the end of link 2 vibrates about its resting shape and the \
         vibration dies out through the servo loops (there is no structural damping here). v is \
         the end-effector's elastic displacement minus its static value at the goal. With {} kg \
         it stays within 1 mm {} (largest {} mm); with {} kg, {} (largest {} mm).",
        w.plan.masses[0],
        settle_phrase(light),
        num(ee_residual(light).map(|x| 1e3 * x), 3),
        w.plan.masses[w.plan.masses.len() - 1],
        settle_phrase(heavy),
        num(ee_residual(heavy).map(|x| 1e3 * x), 3),
    );
    w.figure(
        "fig13_centred_residual",
        "",
        &[vib, tip2],
        1,
        &caption,
        &used,
    )?;
    w.md.table(
        &[
            "payload (kg)",
            "largest v after the move (mm)",
            "RMS v after the move (mm)",
            "v within 1 mm after",
        ],
        &rows,
    );
    Ok(())
}

fn settle_phrase(r: &CaseResult) -> String {
    match ee_settling(r) {
        Some(0.0) => "from the end of the move on".into(),
        Some(t) => format!("from {} s after the move on", num(Some(t), 3)),
        None => "not within the record".into(),
    }
}

use crate::study::runner::CaseResult;

/// The joint-history figures 14 to 17 and their payloads, as far as the plan has them:
/// the thesis's 1 kg (figure 14), 3 kg (15) and 14 kg (17), and 7 kg for figure 16 (the
/// thesis text does not say which payload its figure 16 carries).
fn history_masses(masses: &[f64]) -> Vec<(usize, f64)> {
    [(14, 1.0), (15, 3.0), (16, 7.0), (17, 14.0)]
        .into_iter()
        .filter(|(_, m)| masses.contains(m))
        .collect()
}

/// Section 3: eccentric payloads (figures 14 to 23).
pub fn eccentric_payloads(w: &mut Writer) -> Result<(), CliError> {
    w.md.heading(
        2,
        "3. TFTFEL with eccentric payloads (e = 8 cm), thesis figures 14 to 23",
    );
    w.md.para(&format!(
        "The payload's centre of mass sits at (e, 0, e) = (8, 0, 8) cm in the end-effector frame \
         (thesis lines 355 and 698), its inertia scaled with its mass; the centred runs put the \
         same body at the end-effector origin. Masses: {} kg.",
        w.plan
            .masses
            .iter()
            .map(|m| m.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    ));
    let masses = w.plan.masses.clone();
    for (fig, m) in history_masses(&masses) {
        let i = masses.iter().position(|x| *x == m).unwrap_or(0);
        let rr = w.res.get(&case(w.plan, Arm::Rigid, m))?;
        let e = w.res.get(&case(w.plan, Arm::Eccentric, m))?;
        let c = w.res.get(&case(w.plan, Arm::Centred, m))?;
        let col = payload_color(i);
        let angles = Chart::new(format!("Joint angles, {m} kg"), T, "angle (deg)")
            .with(over_time(e, "theta1 TFTFEL eccentric", 0.0, DEG, |s| s.theta[0]).color(col))
            .with(
                over_time(rr, "theta1 RR", 0.0, DEG, |s| s.theta[0])
                    .color(col)
                    .dashed(true),
            )
            .with(
                over_time(e, "theta2 TFTFEL eccentric", 0.0, DEG, |s| s.theta[1])
                    .color(REFERENCE_COLOR),
            )
            .with(
                over_time(rr, "theta2 RR", 0.0, DEG, |s| s.theta[1])
                    .color(REFERENCE_COLOR)
                    .dashed(true),
            );
        let d1 = Chart::new("theta1 - theta1(RR)", T, "difference (mrad)")
            .with(difference(e, rr, "eccentric", 1e3, |s| s.theta[0]).color(col))
            .with(
                difference(c, rr, "centred", 1e3, |s| s.theta[0])
                    .color(col)
                    .dashed(true),
            );
        let d2 = Chart::new("theta2 - theta2(RR)", T, "difference (mrad)")
            .with(difference(e, rr, "eccentric", 1e3, |s| s.theta[1]).color(col))
            .with(
                difference(c, rr, "centred", 1e3, |s| s.theta[1])
                    .color(col)
                    .dashed(true),
            );
        let caption = format!(
            "Figure {fig}. Joint histories with a {m} kg eccentric payload against model RR. The \
             angles are indistinguishable at this scale; the differences show the disturbance. \
             After the move theta2 departs from RR by up to {} mrad eccentric against {} mrad \
             centred (theta1: {} against {} mrad); overshoot of joint 2 is {} % eccentric, {} % \
             centred and {} % rigid.",
            num(joint_disturbance(e, rr, 1).map(|x| 1e3 * x), 3),
            num(joint_disturbance(c, rr, 1).map(|x| 1e3 * x), 3),
            num(joint_disturbance(e, rr, 0).map(|x| 1e3 * x), 3),
            num(joint_disturbance(c, rr, 0).map(|x| 1e3 * x), 3),
            num(overshoot(e, 1), 3),
            num(overshoot(c, 1), 3),
            num(overshoot(rr, 1), 3),
        );
        w.figure(
            &format!("fig{fig}_joints_{}", mass_tag(m)),
            "",
            &[angles, d1, d2],
            1,
            &caption,
            &[e, c, rr],
        )?;
    }
    trends(w)
}

/// Figures 18 to 21: overshoot and settling-time increase against payload mass.
fn trends(w: &mut Writer) -> Result<(), CliError> {
    let mut os = [Vec::new(), Vec::new(), Vec::new()];
    let mut ts = [Vec::new(), Vec::new()];
    let mut used = Vec::new();
    let mut rows = Vec::new();
    let (mut more_os, mut more_ts, mut more_lag) = (0, 0, 0);
    let masses = w.plan.masses.clone();
    for &m in &masses {
        let rr = w.res.get(&case(w.plan, Arm::Rigid, m))?;
        let e = w.res.get(&case(w.plan, Arm::Eccentric, m))?;
        let c = w.res.get(&case(w.plan, Arm::Centred, m))?;
        let inc = |r: &CaseResult, j: usize| Some(1e3 * (settling(r, j)? - settling(rr, j)?));
        for j in 0..2 {
            os[0].push((m, j, overshoot(e, j)));
            os[1].push((m, j, overshoot(c, j)));
            os[2].push((m, j, overshoot(rr, j)));
            ts[0].push((m, j, inc(e, j)));
            ts[1].push((m, j, inc(c, j)));
        }
        more_os += usize::from(overshoot(e, 1) > overshoot(rr, 1));
        more_ts += usize::from(inc(e, 0).unwrap_or(0.0) > 0.0 || inc(e, 1).unwrap_or(0.0) > 0.0);
        more_lag += usize::from(lag(e, 1).unwrap_or(0.0) > lag(rr, 1).unwrap_or(0.0) + 1e-3);
        rows.push(vec![
            format!("{m}"),
            format!(
                "{} / {} / {}",
                num(overshoot(e, 0), 3),
                num(overshoot(c, 0), 3),
                num(overshoot(rr, 0), 3)
            ),
            format!(
                "{} / {} / {}",
                num(overshoot(e, 1), 3),
                num(overshoot(c, 1), 3),
                num(overshoot(rr, 1), 3)
            ),
            format!("{} / {}", num(inc(e, 0), 3), num(inc(c, 0), 3)),
            format!("{} / {}", num(inc(e, 1), 3), num(inc(c, 1), 3)),
            format!(
                "{} / {}",
                num(lag(e, 1).map(|x| 1e3 * x), 4),
                num(lag(rr, 1).map(|x| 1e3 * x), 4)
            ),
        ]);
        used.extend([e, c, rr]);
    }
    let pick = |v: &[(f64, usize, Option<f64>)], j: usize| {
        points(v.iter().filter(|x| x.1 == j).map(|x| (x.0, x.2)))
    };
    let mut charts = Vec::new();
    for j in 0..2 {
        charts.push(
            Chart::new(
                format!("Percent overshoot, joint {}", j + 1),
                "payload mass (kg)",
                "overshoot (%)",
            )
            .with(Series::new("TFTFEL eccentric", pick(&os[0], j)).color(1))
            .with(Series::new("TFTFEL centred", pick(&os[1], j)).color(0))
            .with(
                Series::new("RR", pick(&os[2], j))
                    .color(REFERENCE_COLOR)
                    .dashed(true),
            ),
        );
    }
    for j in 0..2 {
        charts.push(
            Chart::new(
                format!("2 % settling-time increase over RR, joint {}", j + 1),
                "payload mass (kg)",
                "increase (ms)",
            )
            .with(Series::new("TFTFEL eccentric", pick(&ts[0], j)).color(1))
            .with(Series::new("TFTFEL centred", pick(&ts[1], j)).color(0)),
        );
    }
    let n = masses.len();
    let caption = format!(
        "Figures 18 to 21. Percent overshoot of each joint (top) and the increase of its 2 % \
         settling time over model RR (bottom) against payload mass. The eccentric payload raises \
         joint 2's overshoot above RR's for {more_os} of {n} payloads; overshoots stay at or \
         below {} %, and the settling times differ from RR's by {} to {} ms.",
        num(
            os[0]
                .iter()
                .chain(&os[1])
                .filter_map(|x| x.2)
                .reduce(f64::max),
            2
        ),
        num(
            ts[0]
                .iter()
                .chain(&ts[1])
                .filter_map(|x| x.2)
                .reduce(f64::min),
            2
        ),
        num(
            ts[0]
                .iter()
                .chain(&ts[1])
                .filter_map(|x| x.2)
                .reduce(f64::max),
            2
        ),
    );
    w.figure(
        "fig18-21_overshoot_settling",
        "",
        &charts,
        2,
        &caption,
        &used,
    )?;
    w.md.table(
        &[
            "payload (kg)",
            "overshoot 1 (%) ecc / centred / RR",
            "overshoot 2 (%) ecc / centred / RR",
            "settling increase 1 (ms) ecc / centred",
            "settling increase 2 (ms) ecc / centred",
            "lag 2 (ms) ecc / RR",
        ],
        &rows,
    );
    w.claims.push(Claim::new(
        "Eccentric payloads increase the joints' peak overshoot, more so the heavier the payload (lines 698, 700)",
        format!("joint 2 overshoot above RR's for {more_os} of {n} payloads; largest {} % (RR {} %)", num(os[0].iter().filter(|x| x.1 == 1).filter_map(|x| x.2).reduce(f64::max), 3), num(os[2].iter().filter(|x| x.1 == 1).filter_map(|x| x.2).reduce(f64::max), 3)),
        Verdict::from_count(more_os, n),
        "the increase is real but small: the servo loops of section 1 are overdamped, so there is little overshoot to increase",
    ));
    w.claims.push(Claim::new(
        "Eccentric payloads increase the joints' settling time (lines 698, 700)",
        format!(
            "2 % settling later than RR for {more_ts} of {n} payloads; differences {} to {} ms",
            num(ts[0].iter().filter_map(|x| x.2).reduce(f64::min), 2),
            num(ts[0].iter().filter_map(|x| x.2).reduce(f64::max), 2)
        ),
        Verdict::from_count(more_ts, n),
        "with the 2 % band the joints settle on the rigid-body response before the elastic ringing, which is a fraction of a milliradian (figures 14 to 17), could delay them; the thesis does not state its band",
    ));
    w.claims.push(Claim::new(
        "A noticeable increased lag in joint 2's response (lines 698, 728)",
        format!("joint 2 lag more than 1 ms above RR's for {more_lag} of {n} payloads"),
        Verdict::from_count(more_lag, n),
        "flexarm's lag is the time shift that best aligns response and reference; it is set by the servo design and is the same for RR and TFTFEL to within 0.1 ms. The thesis's hesitation may come from its tuning or from its appendix-B equations, which cannot be checked",
    ));
    Ok(())
}
