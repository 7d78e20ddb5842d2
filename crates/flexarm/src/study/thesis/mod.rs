//! `flexarm study thesis`: chapter 5 of Hinds (1988) reproduced as `report.md` with
//! figures, on the thesis preset (shortened link 1, chapter 5's arm).
//!
//! The study runs every case at once on its threads: the payload sweep with its comparison
//! runs ([`cases`]) beside the bisection for the damping ratio each payload needs
//! ([`damping`]), one chain of dependent runs per payload. Its sections are written by [`payload_study`]
//! (figures 11 to 23), [`damping`] (24 to 26), [`control_study`] (27 and bang-bang
//! against ramp), [`solvers`] (chapter 4's finding), [`twist_study`] (model TT's initial twist,
//! chapter 1) and [`claims`] (the verdict table).

pub mod cases;
pub mod claims;
pub mod control_study;
pub mod damping;
pub mod end_effector_study;
pub mod measures;
pub mod payload_study;
pub mod report;
pub mod results;
pub mod solvers;
pub mod twist_study;
pub mod writer;

use std::time::Instant;

use cases::{Arm, Plan};

use crate::error::CliError;
use crate::output::OutputFolder;
use crate::study::runner::{self, Case};
pub use results::{Options, Results, Timing};

/// The first batch: every payload on RR, TFTFEL centred and eccentric, and the
/// eccentric payload under nonlinear feedback; the showcase payload damped, with
/// bang-bang moves, and integrated by every method; model TT after an initial twist.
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
    v.push(twist_study::case());
    v
}

/// Runs every case of the study on `o.jobs` threads at once: the payloads' damping
/// bisections (each a chain of runs that depend on the one before, [`damping::required_ratio`])
/// first, and the independent runs of [`first_batch`] beside them, so that no thread waits
/// at the end of a batch or a bisection step. Each run is deterministic, so the results are
/// those of running the batches one after the other.
fn run_all(
    plan: &Plan,
    o: &Options,
    results: &mut Results,
    timing: &mut Timing,
) -> Result<Vec<damping::Required>, CliError> {
    use rayon::prelude::*;
    let started = Instant::now();
    let chained: Vec<Case> = plan
        .masses
        .iter()
        .flat_map(|&m| {
            [
                cases::case(plan, Arm::Centred, m),
                cases::case(plan, Arm::Eccentric, m),
            ]
        })
        .collect();
    let rest: Vec<Case> = first_batch(plan)
        .into_iter()
        .filter(|c| !chained.contains(c))
        .collect();
    // at most: the centred and eccentric runs, the bracket's end and every step per payload
    let most = rest.len() + plan.masses.len() * (3 + plan.bisection_steps);
    let jobs = o.jobs.clamp(1, most);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| CliError::failure(format!("cannot start {jobs} threads: {e}")))?;
    let bar = crate::progress::runs_bar(most, o.quiet);
    let tick = || bar.inc(1);
    let (chains, others) = pool.install(|| {
        rayon::join(
            || {
                plan.masses
                    .par_iter()
                    .map(|&m| damping::required_ratio(plan, m, &tick))
                    .collect::<Result<Vec<_>, _>>()
            },
            || {
                rest.par_iter()
                    .map(|c| {
                        let r = runner::run_case(c);
                        tick();
                        r
                    })
                    .collect::<Result<Vec<_>, _>>()
            },
        )
    });
    bar.finish_and_clear();
    let (chains, others) = (chains?, others?);
    let mut required = Vec::with_capacity(chains.len());
    let mut n = others.len();
    results.extend(others);
    for (r, runs) in chains {
        n += runs.len();
        results.extend(runs);
        required.push(r);
    }
    timing.batches.push((
        "every run (payload sweep, comparisons and the damping bisections, side by side)"
            .to_string(),
        n,
        started.elapsed().as_secs_f64(),
    ));
    Ok(required)
}

/// Runs the thesis study and writes the report.
pub fn run(o: &Options) -> Result<(), CliError> {
    let started = Instant::now();
    let plan = if o.quick { Plan::quick() } else { Plan::full() };
    let folder = OutputFolder::prepare(&o.out)?;
    let mut results = Results::default();
    let mut timing = Timing::default();
    let required = run_all(&plan, o, &mut results, &mut timing)?;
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
