//! `flexarm study thesis`: chapter 5 of Hinds (1988) reproduced as `report.md` with
//! figures, on the thesis preset (shortened link 1, chapter 5's arm).
//!
//! The study runs in three batches: the payload sweep with its comparison runs
//! ([`cases`]), then the bisection for the damping ratio each payload needs
//! ([`damping`]), all in parallel. Its sections are written by [`payload_study`]
//! (figures 11 to 23), [`damping`] (24 to 26), [`control_study`] (27 and bang-bang
//! against ramp), [`solvers`] (chapter 4's finding) and [`claims`] (the verdict table).

pub mod cases;
pub mod claims;
pub mod control_study;
pub mod damping;
pub mod end_effector_study;
pub mod measures;
pub mod payload_study;
pub mod report;
pub mod solvers;

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Instant;

use cases::{Arm, Plan};

use crate::error::CliError;
use crate::output::OutputFolder;
use crate::study::runner::{run_cases, Case, CaseResult};

/// How to run the thesis study.
#[derive(Clone, Debug)]
pub struct Options {
    /// Output folder (replaced when the report is complete).
    pub out: PathBuf,
    /// The reduced set of `--quick`.
    pub quick: bool,
    /// Parallel runs.
    pub jobs: usize,
    /// No progress bar or summary line.
    pub quiet: bool,
}

/// Every run of the study, by case name.
#[derive(Debug, Default)]
pub struct Results {
    runs: BTreeMap<String, CaseResult>,
}

impl Results {
    /// Adds finished runs (a later run of the same name replaces an earlier one).
    pub fn extend(&mut self, rs: Vec<CaseResult>) {
        for r in rs {
            self.runs.insert(r.case.name.clone(), r);
        }
    }

    /// The run of `case`; an error if it was never run.
    pub fn get(&self, case: &Case) -> Result<&CaseResult, CliError> {
        self.runs
            .get(&case.name)
            .ok_or_else(|| CliError::failure(format!("study: case {} was not run", case.name)))
    }

    /// All runs, in name order.
    pub fn all(&self) -> impl Iterator<Item = &CaseResult> {
        self.runs.values()
    }
}

/// Wall time of each batch (s), for the report's timing section.
#[derive(Clone, Debug, Default)]
pub struct Timing {
    /// (what, runs, seconds).
    pub batches: Vec<(String, usize, f64)>,
}

impl Timing {
    /// Runs `cases` as one timed batch named `what` and stores the results.
    pub fn batch(
        &mut self,
        what: &str,
        cases: &[Case],
        o: &Options,
        results: &mut Results,
    ) -> Result<(), CliError> {
        let t = Instant::now();
        let rs = run_cases(cases, o.jobs, o.quiet)?;
        self.batches
            .push((what.to_string(), cases.len(), t.elapsed().as_secs_f64()));
        results.extend(rs);
        Ok(())
    }
}

/// The first batch: every payload on RR, TFTFEL centred and eccentric, and the
/// eccentric payload under nonlinear feedback; the showcase payload damped, with
/// bang-bang moves, and integrated by every method.
pub fn first_batch(plan: &Plan) -> Vec<Case> {
    let mut v = Vec::new();
    for &m in &plan.masses {
        for arm in [Arm::Rigid, Arm::Centred, Arm::Eccentric] {
            v.push(cases::case(plan, arm, m));
        }
        v.push(cases::with_law(plan, Arm::Eccentric, m, "nonlinear"));
    }
    v.push(damping::showcase_case(plan));
    v.extend(control_study::profile_cases(plan));
    v.extend(solvers::cases(plan));
    v
}

/// Runs the thesis study and writes the report.
pub fn run(o: &Options) -> Result<(), CliError> {
    let started = Instant::now();
    let plan = if o.quick { Plan::quick() } else { Plan::full() };
    let folder = OutputFolder::prepare(&o.out)?;
    let mut results = Results::default();
    let mut timing = Timing::default();
    timing.batch(
        "payload sweep and comparisons",
        &first_batch(&plan),
        o,
        &mut results,
    )?;
    let required = damping::required_ratios(&plan, o, &mut results, &mut timing)?;
    let written = report::write(
        folder.staging(),
        &plan,
        o,
        &results,
        &required,
        &timing,
        started,
    )?;
    let out = folder.target().to_path_buf();
    folder.commit()?;
    if !o.quiet {
        println!(
            "flexarm study thesis{}: {} runs, {} figures, {:.1} s; report: {}",
            if o.quick { " --quick" } else { "" },
            results.all().count(),
            written.figures,
            started.elapsed().as_secs_f64(),
            out.join(report::REPORT).display()
        );
    }
    Ok(())
}
