//! Writing the thesis study: `report.md`, `figures/`, `scenarios/` (the resolved scenario
//! of every run) and `summary.json` (every run's status and solver work).

use std::path::Path;
use std::time::Instant;

use super::cases::Plan;
use super::claims;
use super::damping::{self, Required};
use super::results::{Options, Results, Timing};
use super::writer::Writer;
use super::{control_study, end_effector_study, payload_study, solvers, twist_study};
use crate::error::CliError;
use crate::study::figures::FigureSet;
use crate::study::markdown::Markdown;
use crate::study::study_files::{io, write_scenarios, write_summary, SummaryHeader};

/// The report's file name.
pub const REPORT: &str = "report.md";

/// The heading of the final, not reproducible, section.
pub const TIMING_HEADING: &str = "Timing (not reproducible)";

/// What was written.
pub struct Written {
    /// Number of figures.
    pub figures: usize,
}

fn header(md: &mut Markdown, plan: &Plan, o: &Options) {
    md.heading(1, "Hinds (1988), chapter 5, reproduced by flexarm");
    md.para(&format!(
        "flexarm {} — `flexarm study thesis{}`. Everything above the section \"{TIMING_HEADING}\", \
         every figure and every file in `scenarios/` is reproducible bit for bit by the same \
         command; `flexarm run scenarios/NAME.toml` reproduces any single run.",
        env!("CARGO_PKG_VERSION"),
        if o.quick { " --quick" } else { "" }
    ));
    md.para(&format!(
        "All runs start from the built-in default scenario (`flexarm scenario` prints it): the \
         thesis preset with the shortened, strengthened link 1 that chapter 5 uses (0.5 m, \
         100 x 3 mm tube; link 2: 1 m, 38 x 1.5 mm tube, aluminium 2014-T6), model TFTFEL with \
         one clamped-loaded mode per field, DC servos with the thesis's gears 400 / 175 (its rule \
         sqrt(J_L / J_m) gives 397 / 176 for this arm), \
         individual joint control designed for a double pole at P = 100 rad/s, and a ramped \
         move from 15 / 15 to 45 / 45 deg in 1 s, released from the static equilibrium. Each \
         run changes only what its name says; it is simulated for {} s{}. Parameters and their \
         sources: docs/parameters.md; the control laws: docs/control.md.",
        plan.end_time,
        if plan.masses.len() < 8 {
            format!(
                " (--quick: payloads {} kg, {} bisection steps)",
                plan.masses
                    .iter()
                    .map(|m| m.to_string())
                    .collect::<Vec<_>>()
                    .join(", "),
                plan.bisection_steps
            )
        } else {
            String::new()
        }
    ));
    md.para(
        "Definitions. Percent overshoot and the 2 % settling time (from the start of the move) \
         are those of `flexarm run`'s summary (docs/control.md). The end-effector vibration v(t) \
         is the elastic displacement of the payload's centre of mass, pc - pc_rigid, minus its \
         value in the static equilibrium at the goal: the vibration about the resting position \
         that the thesis's figures 13 and 22 show, without the static sag under gravity. Its \
         settling time is the time after the move until v stays within 1 mm for the rest of the \
         record.",
    );
}

fn runs_appendix(md: &mut Markdown, res: &Results) {
    md.heading(2, "Runs");
    md.para(
        "Every run of the study with its overrides of the default scenario, in name order \
         (each also sets payload.inertia: the preset payload's, scaled with the mass); \
         `scenarios/NAME.toml` holds its resolved scenario.",
    );
    let rows: Vec<Vec<String>> = res
        .all()
        .map(|r| {
            vec![
                format!("`{}`", r.case.name),
                r.case
                    .sets
                    .iter()
                    .filter(|s| !s.starts_with("payload.inertia="))
                    .cloned()
                    .collect::<Vec<_>>()
                    .join(" "),
                r.summary.status.clone(),
                r.summary.solver.method.clone(),
                r.summary.stats.steps.to_string(),
            ]
        })
        .collect();
    md.table(&["run", "--set", "status", "method", "steps"], &rows);
}

fn timing(md: &mut Markdown, timing: &Timing, res: &Results, o: &Options, started: Instant) {
    md.heading(2, TIMING_HEADING);
    let mut items: Vec<String> = timing
        .batches
        .iter()
        .map(|(what, n, s)| format!("{what}: {n} runs in {s:.1} s"))
        .collect();
    items.push(solvers::timing_line(res));
    items.push(format!(
        "integration time summed over all {} runs: {:.1} s on {} threads",
        res.all().count(),
        res.all().map(|r| r.summary.stats.wall_time_s).sum::<f64>(),
        o.jobs
    ));
    items.push(format!(
        "whole study, report and figures included: {:.1} s",
        started.elapsed().as_secs_f64()
    ));
    md.bullets(&items);
}

/// Writes the report, figures, scenarios and summary into `dir`.
pub fn write(
    dir: &Path,
    plan: &Plan,
    o: &Options,
    res: &Results,
    required: &[Required],
    timing_info: &Timing,
    started: Instant,
) -> Result<Written, CliError> {
    let mut w = Writer {
        plan,
        res,
        md: Markdown::new(),
        figs: FigureSet::new(dir)?,
        claims: Vec::new(),
    };
    payload_study::rigid_reference(&mut w)?;
    payload_study::centred_payload(&mut w)?;
    payload_study::eccentric_payloads(&mut w)?;
    end_effector_study::end_effector(&mut w)?;
    damping::section(&mut w, required)?;
    control_study::feedback_section(&mut w)?;
    control_study::profile_section(&mut w)?;
    solvers::section(&mut w)?;
    twist_study::section(&mut w)?;
    claims::section(&mut w.md, &w.claims);
    runs_appendix(&mut w.md, res);
    // The header goes first but summarizes the verdicts, so it is written last.
    let mut top = Markdown::new();
    header(&mut top, plan, o);
    top.para(&claims::tally(&w.claims));
    w.md = top.then(w.md);
    write_scenarios(dir, res.all())?;
    timing(&mut w.md, timing_info, res, o, started);
    let figures = w.figs.files().len();
    let p = dir.join(REPORT);
    std::fs::write(&p, w.md.as_str()).map_err(io(&p))?;
    // report.html embeds the viewer of the heaviest eccentric payload's run.
    let heavy = plan.masses.iter().copied().fold(0.0, f64::max);
    let showcase = super::cases::case(plan, super::cases::Arm::Eccentric, heavy);
    crate::study::html::write(dir, "flexarm study thesis", w.md.as_str(), &showcase, "4. ")?;
    let head = SummaryHeader {
        study: "thesis",
        quick: o.quick,
        jobs: Some(o.jobs),
        started: Some(started),
        runs_wall_time_s: None,
    };
    write_summary(dir, &head, res.all())?;
    Ok(Written { figures })
}
