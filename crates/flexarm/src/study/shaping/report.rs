//! Writing the shaping study: `report.md` and `report.html`, `figures/`, `results.json`
//! (every number and verdict, for tools and tests), `scenarios/` (the resolved scenario of
//! every run) — all reproducible bit for bit — and `summary.json`, every run's status and
//! solver work with the wall times, the only file that differs from one invocation to the
//! next (and the marker that makes the folder a flexarm output).

use std::path::Path;
use std::time::Instant;

use super::cases::{nominal, Plan};
use super::measures::{reduction, RunMeasures};
use super::modes::ModeInfo;
use super::verdicts::{robustness_points, BAR};
use super::{Options, Results};
use crate::error::CliError;
use crate::plot::Chart;
use crate::study::figures::{payload_color, vibration_mm, FigureSet};
use crate::study::markdown::{num, Markdown};
use crate::study::runner::CaseResult;
use crate::study::study_files::{self, io, write_scenarios, SummaryHeader};

/// The report's file name.
pub const REPORT: &str = "report.md";

/// The machine-readable results.
pub const RESULTS: &str = "results.json";

fn mm(x: Option<f64>) -> String {
    num(x.map(|v| 1e3 * v), 3)
}

fn header(md: &mut Markdown, plan: &Plan, o: &Options) {
    md.heading(1, "Input shaping on the thesis move");
    md.para(&format!(
        "flexarm {} — `flexarm study shaping{}`. Every file of this folder but `summary.json` \
         (wall times) is reproducible bit for bit by the same command; `flexarm run scenarios/NAME.toml` \
         reproduces any single run.",
        env!("CARGO_PKG_VERSION"),
        if o.quick { " --quick" } else { "" }
    ));
    md.para(&format!(
        "Every run is the built-in default scenario (`flexarm scenario`: thesis preset with \
         the shortened link 1, TFTFEL, individual joint control of the servos at P = 100 \
         rad/s, ramp from 15 / 15 to 45 / 45 deg in 1 s) with the payload gripped 8 cm \
         off-centre (CG at (8, 0, 8) cm, the preset's inertia scaled with the mass), \
         structural damping ratio {} on every elastic coordinate, simulated for {} s. A \
         shaper (`trajectory.shaper`) convolves the reference with its impulses, designed \
         for the lowest lightly damped mode of flexarm's closed-loop linear model at the goal \
         (`flexarm linearize --loop closed --at goal`); the move lasts longer by the \
         shaper's length.{}",
        plan.damping_ratio,
        plan.end_time,
        if o.quick {
            " --quick: fewer payloads and shapers, shorter runs."
        } else {
            ""
        }
    ));
    md.para(
        "Definitions (those of `flexarm study thesis`). The end-effector vibration v(t) is \
         the elastic displacement of the payload's centre of mass, pc - pc_rigid, minus its \
         value in the static equilibrium at the goal. Residual peak and RMS are taken from the \
         end of the (shaped) move to the end of the record; the settling time is the time \
         after the move's end until v stays within 1 mm. The reduction is 1 - shaped / \
         unshaped residual peak at the same payload. The residual is split into the \
         closed-loop modes by a least-squares fit of free damped oscillations at their \
         frequencies and damping ratios (`share`: of the squared amplitudes; `explained`: of \
         the residual's variance).",
    );
}

fn modes_section(md: &mut Markdown, res: &Results) {
    md.heading(2, "1. Closed-loop modes at the goal");
    let rows: Vec<Vec<String>> = res
        .payload_modes
        .iter()
        .map(|p| {
            let list =
                |f: fn(&ModeInfo) -> String| p.modes.iter().map(f).collect::<Vec<_>>().join(", ");
            vec![
                format!("{} kg", p.mass_kg),
                list(|m| format!("{:.3}", m.frequency_hz)),
                list(|m| format!("{:.3}", m.damping_ratio)),
                list(|m| m.dominant.clone()),
                list(|m| format!("{:.2}", m.end_effector_share)),
            ]
        })
        .collect();
    md.para(
        "The lightly damped (damping ratio < 0.3) oscillatory modes of the closed-loop linear \
         model at the goal, lowest first; the first is the design mode. `at ee`: the mode's \
         end-effector deflection relative to its largest output.",
    );
    md.table(&["payload", "f (Hz)", "zeta", "mostly", "at ee"], &rows);
}

fn row(r: &RunMeasures, none: Option<&RunMeasures>) -> Vec<String> {
    let red = none.and_then(|n| reduction(r.residual_peak_m, n.residual_peak_m));
    let split = r
        .modal
        .parts
        .iter()
        .map(|p| format!("{:.0} %", 100.0 * p.share))
        .collect::<Vec<_>>()
        .join(" / ");
    vec![
        format!("{} kg", r.mass_kg),
        r.shaper.clone(),
        mm(r.residual_peak_m),
        mm(r.residual_rms_m),
        num(r.settling_1mm_s, 3),
        red.map_or("-".into(), |x| format!("{:.1} %", 100.0 * x)),
        num(Some(r.move_time_s), 4),
        format!(
            "{} / {}",
            num(Some(r.peak_torque_n_m[0]), 3),
            num(Some(r.peak_torque_n_m[1]), 3)
        ),
        format!("{split} ({:.0} %)", 100.0 * r.modal.explained),
    ]
}

const HEAD: [&str; 9] = [
    "payload",
    "shaper",
    "residual peak (mm)",
    "residual RMS (mm)",
    "1 mm settling (s)",
    "reduction",
    "move ends (s)",
    "peak torque 1 / 2 (N m)",
    "modal shares (explained)",
];

fn table_of(md: &mut Markdown, runs: &[RunMeasures]) {
    let rows: Vec<Vec<String>> = runs
        .iter()
        .map(|r| {
            let none = runs
                .iter()
                .find(|n| n.shaper == "none" && n.mass_kg == r.mass_kg);
            row(r, none)
        })
        .collect();
    md.table(&HEAD, &rows);
}

fn nominal_section(
    md: &mut Markdown,
    figs: &mut FigureSet,
    plan: &Plan,
    res: &Results,
    runs: &[CaseResult],
) -> Result<(), CliError> {
    md.heading(2, "2. Each payload with shapers designed at that payload");
    table_of(md, &res.nominal);
    let charts: Vec<Chart> = plan
        .masses
        .iter()
        .map(|&m| {
            let mut c = Chart::new(
                format!("{m} kg eccentric"),
                "time t (s)",
                "vibration v (mm)",
            );
            for (i, s) in plan.shapers.iter().enumerate() {
                let name = nominal(plan, m, s).name;
                if let Some(r) = runs.iter().find(|r| r.case.name == name) {
                    c = c.with(vibration_mm(r, s, 0.0).color(payload_color(i)));
                }
            }
            c
        })
        .collect();
    let f = figs.draw(
        "fig_residual",
        "End-effector vibration about the rest shape, unshaped and shaped",
        &charts,
        1,
    )?;
    md.figure(
        &f,
        "vibration against time",
        "End-effector vibration v(t) of each payload, one line per shaper; each shaped move \
         ends later by the shaper's length (column `move ends`).",
    );
    Ok(())
}

fn robustness_section(
    md: &mut Markdown,
    figs: &mut FigureSet,
    plan: &Plan,
    res: &Results,
) -> Result<(), CliError> {
    md.heading(
        2,
        &format!(
            "3. Robustness: shapers designed at {} kg on other payloads",
            res.design_mass_kg
        ),
    );
    md.para(&format!(
        "Each shaper is designed for the {} kg payload's design mode ({}) and applied \
         unchanged; the frequency error is that payload's design frequency over the design \
         payload's, minus 1.",
        res.design_mass_kg,
        res.modes_of(res.design_mass_kg)
            .and_then(|p| p.design())
            .map_or_else(|| "none".into(), ModeInfo::describe)
    ));
    table_of(md, &res.robustness);
    let mut by_mass = Chart::new(
        "reduction against payload",
        "payload mass (kg)",
        "residual reduction (%)",
    );
    let mut by_err = Chart::new(
        "reduction against frequency error",
        "frequency error (%)",
        "residual reduction (%)",
    );
    for (i, s) in plan.robust_shapers.iter().enumerate().skip(1) {
        let pts = robustness_points(res, s);
        let pick = |x: fn(&(f64, f64, Option<f64>)) -> f64| {
            pts.iter()
                .filter_map(|p| p.2.map(|r| (x(p), 100.0 * r)))
                .collect::<Vec<_>>()
        };
        by_mass = by_mass.with(crate::plot::Series::new(*s, pick(|p| p.0)).color(payload_color(i)));
        by_err = by_err
            .with(crate::plot::Series::new(*s, pick(|p| 100.0 * p.1)).color(payload_color(i)));
    }
    let bar = |c: Chart, x: (f64, f64)| {
        c.with(
            crate::plot::Series::new("90 % bar", vec![(x.0, 100.0 * BAR), (x.1, 100.0 * BAR)])
                .color(crate::study::figures::REFERENCE_COLOR)
                .dashed(true),
        )
    };
    let (lo, hi) = (
        plan.robust_masses.first().copied().unwrap_or(0.0),
        plan.robust_masses.last().copied().unwrap_or(1.0),
    );
    let errs: Vec<f64> = robustness_points(res, plan.robust_shapers.last().unwrap_or(&"zv"))
        .iter()
        .map(|p| 100.0 * p.1)
        .collect();
    let (elo, ehi) = errs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &e| {
            (l.min(e), h.max(e))
        });
    let charts = vec![
        bar(by_mass, (lo, hi)),
        bar(by_err, if elo <= ehi { (elo, ehi) } else { (-1.0, 1.0) }),
    ];
    let f = figs.draw(
        "fig_robustness",
        &format!("Shapers designed at {} kg", res.design_mass_kg),
        &charts,
        2,
    )?;
    md.figure(
        &f,
        "reduction against payload",
        "Reduction of the residual peak against the unshaped move of the same payload, for \
         shapers designed at the design payload; dashed: the 90 % bar.",
    );
    Ok(())
}

fn small_section(md: &mut Markdown, res: &Results) {
    md.heading(2, "4. Controls: a small move, and no move");
    md.para(&format!(
        "The same payload and controller, the move a tenth as large (15 / 15 to 18 / 18 deg \
         in 1 s), each shaper designed from the linear model at its own goal ({}). Forces \
         quadratic in the joint rates are a hundredth of the large move's, so what a shaper \
         leaves here is what the linear model does not predict apart from the move's size.",
        res.small_modes
            .design()
            .map_or_else(|| "none".into(), ModeInfo::describe)
    ));
    table_of(md, &res.small_move);
    md.para(
        "And each payload held at the start pose without any move (goal = start): the \
         vibration of the arm's release from its static equilibrium onto the servos alone, \
         after 1 s.",
    );
    table_of(md, &res.hold);
}

fn verdict_section(md: &mut Markdown, res: &Results) {
    md.heading(2, "5. Findings");
    let rows: Vec<Vec<String>> = res
        .verdicts
        .iter()
        .map(|v| vec![v.claim.clone(), v.measured.clone(), v.verdict.clone()])
        .collect();
    md.table(&["claim", "measured", "verdict"], &rows);
}

/// Writes report, figures, results and scenarios into `dir`; returns the figure count.
pub fn write(
    dir: &Path,
    plan: &Plan,
    o: &Options,
    res: &Results,
    runs: &[CaseResult],
) -> Result<usize, CliError> {
    let mut md = Markdown::new();
    header(&mut md, plan, o);
    let mut figs = FigureSet::new(dir)?;
    modes_section(&mut md, res);
    nominal_section(&mut md, &mut figs, plan, res, runs)?;
    robustness_section(&mut md, &mut figs, plan, res)?;
    small_section(&mut md, res);
    verdict_section(&mut md, res);
    let p = dir.join(REPORT);
    std::fs::write(&p, md.as_str()).map_err(io(&p))?;
    let showcase = nominal(plan, plan.design_mass, "zvd");
    crate::study::html::write(dir, "flexarm study shaping", md.as_str(), &showcase, "5. ")?;
    let json = serde_json::to_string_pretty(res)
        .map_err(|e| CliError::failure(format!("{RESULTS}: {e}")))?;
    let p = dir.join(RESULTS);
    std::fs::write(&p, json + "\n").map_err(io(&p))?;
    write_scenarios(dir, runs)?;
    Ok(figs.files().len())
}

/// Writes `summary.json`: every run's overrides, scenario hash, status and solver work,
/// and the wall times of the runs and of the whole study (s).
pub fn write_summary(
    dir: &Path,
    runs: &[CaseResult],
    runs_wall: f64,
    o: &Options,
    started: Instant,
) -> Result<(), CliError> {
    let head = SummaryHeader {
        study: "shaping",
        quick: o.quick,
        jobs: Some(o.jobs),
        started: Some(started),
        runs_wall_time_s: Some(runs_wall),
    };
    study_files::write_summary(dir, &head, runs)
}
