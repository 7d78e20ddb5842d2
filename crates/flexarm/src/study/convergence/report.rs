//! Writing the convergence study: `report.md` (tables of every quantity against the mode
//! count, figures, the computed verdict), `figures/`, `scenarios/` and `summary.json`.
//! Nothing in it depends on wall time, so it is reproducible bit for bit.

use std::path::Path;

use super::cases::{Plan, FAMILIES, METHOD, RTOL};
use super::measures::{changes, one_mode_error, shrinking, Measured, ENOUGH, QUANTITIES};
use crate::error::CliError;
use crate::plot::{Chart, Series};
use crate::study::figures::{payload_color, FigureSet};
use crate::study::markdown::{num, Markdown};
use crate::study::runner::CaseResult;
use crate::study::study_files::{io, write_scenarios, write_summary, SummaryHeader};

/// The report's file name.
pub const REPORT: &str = "report.md";

/// Relative change treated as solver noise when judging whether changes shrink (the runs'
/// relative tolerance is 1e-6; 0.01 % is above the noise it leaves in a maximum over the
/// record and far below any change that matters).
pub const NOISE: f64 = 1e-4;

/// The verdict on one quantity for one payload and family.
#[derive(Clone, Debug, PartialEq)]
pub struct Judged {
    /// Payload mass (kg).
    pub mass: f64,
    /// Mode family.
    pub family: String,
    /// Quantity name with unit.
    pub quantity: &'static str,
    /// Relative difference of the one-mode value from the value with the most modes.
    pub one_mode_error: Option<f64>,
    /// Successive relative changes, mode count n to n + 1.
    pub changes: Vec<Option<f64>>,
    /// Whether the changes shrink with n.
    pub converging: bool,
}

impl Judged {
    /// One mode is enough: within [`ENOUGH`] of the most modes.
    pub fn one_mode_enough(&self) -> bool {
        self.one_mode_error.is_some_and(|e| e < ENOUGH)
    }
}

/// The runs of one payload and family, by ascending mode count.
pub fn series<'a>(all: &'a [Measured], mass: f64, family: &str) -> Vec<&'a Measured> {
    let mut v: Vec<&Measured> = all
        .iter()
        .filter(|m| m.mass == mass && m.family == family)
        .collect();
    v.sort_by_key(|m| m.modes);
    v
}

/// Judges every quantity for every payload and family.
pub fn judge(plan: &Plan, all: &[Measured]) -> Vec<Judged> {
    let mut out = Vec::new();
    for &mass in &plan.masses {
        for family in FAMILIES {
            let s = series(all, mass, family);
            for q in &QUANTITIES {
                let ch = changes(&s, q);
                out.push(Judged {
                    mass,
                    family: family.to_string(),
                    quantity: q.0,
                    one_mode_error: one_mode_error(&s, q),
                    converging: shrinking(&ch, NOISE),
                    changes: ch,
                });
            }
        }
    }
    out
}

fn pct(x: Option<f64>) -> String {
    num(x.map(|e| 100.0 * e), 3)
}

fn tables(md: &mut Markdown, plan: &Plan, all: &[Measured]) {
    for &mass in &plan.masses {
        for family in FAMILIES {
            let s = series(all, mass, family);
            md.heading(3, &format!("{mass} kg eccentric, {family} shapes"));
            let mut header = vec!["quantity"];
            let names: Vec<String> = s.iter().map(|m| format!("{} mode(s)", m.modes)).collect();
            header.extend(names.iter().map(String::as_str));
            let rows: Vec<Vec<String>> = QUANTITIES
                .iter()
                .map(|q| {
                    let mut r = vec![q.0.to_string()];
                    r.extend(s.iter().map(|m| num((q.1)(m), 6)));
                    r
                })
                .collect();
            md.table(&header, &rows);
        }
    }
}

fn figures(
    md: &mut Markdown,
    figs: &mut FigureSet,
    plan: &Plan,
    all: &[Measured],
) -> Result<(), CliError> {
    let panels: [(&str, &[usize]); 4] = [
        ("tip deflections: max abs w1_tip, w2_tip (mm)", &[0, 1]),
        ("max end-effector deviation (mm)", &[4]),
        ("joint disturbance (mrad)", &[5, 6]),
        ("lowest locked frequencies (Hz)", &[7, 8]),
    ];
    for (k, &mass) in plan.masses.iter().enumerate() {
        let charts: Vec<Chart> = panels
            .iter()
            .map(|(title, qs)| {
                let mut c = Chart::new(format!("{mass} kg: {title}"), "modes per field", "");
                for (fi, family) in FAMILIES.iter().enumerate() {
                    for &qi in qs.iter() {
                        let q = &QUANTITIES[qi];
                        let pts = series(all, mass, family)
                            .iter()
                            .filter_map(|m| (q.1)(m).map(|v| (m.modes as f64, v)))
                            .collect();
                        let label = format!("{} {family}", q.0.split(" (").next().unwrap_or(q.0));
                        c = c.with(
                            Series::new(label, pts)
                                .color(payload_color(2 * (qi % 2) + fi))
                                .dashed(fi == 0),
                        );
                    }
                }
                c
            })
            .collect();
        let name = format!(
            "convergence_{}",
            crate::study::thesis::cases::mass_tag(mass)
        );
        let file = figs.draw(&name, "", &charts, 2)?;
        md.figure(
            &file,
            &name,
            &format!(
                "Figure {}. The thesis move with {mass} kg eccentric against the number of \
                 modes per field: clamped-free shapes dashed, clamped-loaded solid.",
                k + 1
            ),
        );
    }
    Ok(())
}

fn verdict(md: &mut Markdown, plan: &Plan, judged: &[Judged]) {
    let nmax = plan.modes.last().copied().unwrap_or(1);
    md.heading(2, "Verdict");
    md.para(&format!(
        "Computed from the tables: one mode per field (the thesis's choice) is enough for a \
         quantity when its one-mode value is within {} % of the value with {nmax} modes; the \
         results converge when each change from n to n + 1 modes is no larger than the one \
         before (or below {} %, the solvers' noise).",
        100.0 * ENOUGH,
        100.0 * NOISE
    ));
    let rows: Vec<Vec<String>> = judged
        .iter()
        .map(|j| {
            vec![
                format!("{} kg", j.mass),
                j.family.clone(),
                j.quantity.to_string(),
                pct(j.one_mode_error),
                j.changes
                    .iter()
                    .map(|c| pct(*c))
                    .collect::<Vec<_>>()
                    .join(" / "),
                (if j.one_mode_enough() { "yes" } else { "no" }).into(),
                (if j.converging { "yes" } else { "no" }).into(),
            ]
        })
        .collect();
    md.table(
        &[
            "payload",
            "shapes",
            "quantity",
            &format!("1 mode vs {nmax} (%)"),
            "change n to n+1 (%)",
            "1 mode enough",
            "converging",
        ],
        &rows,
    );
    let mut items = Vec::new();
    for &mass in &plan.masses {
        for family in FAMILIES {
            let of: Vec<&Judged> = judged
                .iter()
                .filter(|j| j.mass == mass && j.family == family)
                .collect();
            let not: Vec<&str> = of
                .iter()
                .filter(|j| !j.one_mode_enough())
                .map(|j| j.quantity)
                .collect();
            let conv = of.iter().filter(|j| j.converging).count();
            let which = if not.is_empty() {
                " (all)".to_string()
            } else {
                format!(", not for: {}", not.join(", "))
            };
            items.push(format!(
                "{mass} kg, {family}: one mode is enough for {} of {} quantities{which}; \
                 {conv} of {} converge monotonically",
                of.len() - not.len(),
                of.len(),
                of.len()
            ));
        }
    }
    md.bullets(&items);
}

/// Writes report, figures, scenarios and summary into `dir`; returns the figure count.
pub fn write(
    dir: &Path,
    plan: &Plan,
    quick: bool,
    runs: &[CaseResult],
    all: &[Measured],
) -> Result<usize, CliError> {
    let mut md = Markdown::new();
    let mut figs = FigureSet::new(dir)?;
    md.heading(1, "Mode convergence of the thesis move");
    md.para(&format!(
        "flexarm {} — `flexarm study convergence{}`. The whole report, every figure and \
         every file in `scenarios/` is reproducible bit for bit; `flexarm run \
         scenarios/NAME.toml` reproduces any single run.",
        env!("CARGO_PKG_VERSION"),
        if quick { " --quick" } else { "" }
    ));
    md.para(&format!(
        "The thesis move (the built-in default scenario: thesis preset, model TFTFEL, ramp \
         from 15 / 15 to 45 / 45 deg in 1 s under individual joint control) carrying the \
         eccentric payload of {} kg, with {} modes per field in each family, {} s simulated by \
         {METHOD} at rtol {RTOL:e}. The tip values are maxima of the absolute value over the \
         record; the end-effector deviation is the largest |pc - pc_rigid|; the joint \
         disturbance is the largest difference of each joint angle from the rigid arm's \
         (model RR, same payload, same control) over the record; the locked frequencies are \
         those of `flexarm modes` (joints locked, linearized at the start), the k-th lowest \
         for each mode count: with more modes per field, modes missing from the one-mode \
         model can enter among the lowest four.",
        plan.masses
            .iter()
            .map(|m| m.to_string())
            .collect::<Vec<_>>()
            .join(" and "),
        plan.modes
            .iter()
            .map(|m| m.to_string())
            .collect::<Vec<_>>()
            .join(", "),
        plan.end_time,
    ));
    let incomplete: Vec<&str> = runs
        .iter()
        .filter(|r| !r.complete())
        .map(|r| r.case.name.as_str())
        .collect();
    if !incomplete.is_empty() {
        md.para(&format!(
            "Runs that did not reach their end time (their values cover the part computed): {}.",
            incomplete.join(", ")
        ));
    }
    let judged = judge(plan, all);
    verdict(&mut md, plan, &judged);
    md.heading(2, "Results against the mode count");
    figures(&mut md, &mut figs, plan, all)?;
    tables(&mut md, plan, all);
    write_scenarios(dir, runs)?;
    let p = dir.join(REPORT);
    std::fs::write(&p, md.as_str()).map_err(io(&p))?;
    let head = SummaryHeader {
        study: "convergence",
        quick,
        jobs: None,
        started: None,
        runs_wall_time_s: None,
    };
    write_summary(dir, &head, runs)?;
    Ok(figs.files().len())
}
