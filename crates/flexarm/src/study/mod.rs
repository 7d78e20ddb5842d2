//! `flexarm study NAME`: a published case study reproduced as a report with figures.
//!
//! A study is a list of cases (scenarios, each the built-in default with `--set`s), run
//! in parallel ([`runner`]), reduced to the numbers and curves the report needs
//! ([`vibration`] measures the end-effector's vibration about its resting shape), drawn
//! ([`figures`]) and written as markdown ([`markdown`]). The studies: `thesis`, chapter 5
//! of Hinds (1988), in [`thesis`]; `shaping`, input shaping on the thesis move, in
//! [`shaping`]; `convergence`, the thesis move against the number of assumed modes, in
//! [`convergence`].
//!
//! Everything in `report.md` above its final "Timing" section, every figure and every
//! case's `scenarios/*.toml` is reproducible bit for bit: the runs are deterministic and
//! are collected in a fixed order whatever the number of threads.

pub mod convergence;
pub mod figures;
pub mod html;
pub mod markdown;
pub mod ringing;
pub mod runner;
pub mod shaping;
pub mod study_files;
pub mod thesis;
pub mod vibration;

use std::path::PathBuf;

use crate::error::CliError;

/// Output folder of `flexarm study thesis` without `--out`.
pub const STUDY_OUT: &str = "flexarm-out/study-thesis";

/// Output folder of `flexarm study shaping` without `--out`.
pub const SHAPING_OUT: &str = "flexarm-out/study-shaping";

/// Arguments of `flexarm study`.
#[derive(clap::Args, Debug)]
pub struct StudyArgs {
    /// The study to run: thesis (Hinds 1988, chapter 5), shaping (input shaping on the
    /// thesis move) or convergence (the thesis move against the number of modes per field).
    pub name: String,
    /// Output folder (replaced when the report is written); default:
    /// flexarm-out/study-NAME.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// A reduced set, well under a minute (thesis: four payloads, fewer bisection steps,
    /// shorter runs; convergence: 1 kg, 1 to 3 modes, 2 s).
    #[arg(long)]
    pub quick: bool,
    /// Parallel runs (1 to 1024, at most one per run); default: the number of available cores.
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
    /// Print nothing but errors.
    #[arg(long)]
    pub quiet: bool,
}

/// Names accepted by `flexarm study`.
pub const STUDIES: &[&str] = &["thesis", "shaping", "convergence"];

/// Runs `flexarm study`.
pub fn run(args: &StudyArgs) -> Result<(), CliError> {
    if !STUDIES.contains(&args.name.as_str()) {
        return Err(CliError::input(format!(
            "study {:?}: unknown study (allowed: {})",
            args.name,
            STUDIES.join(", ")
        )));
    }
    let max = crate::sweep::MAX_JOBS;
    let jobs = match args.jobs {
        Some(n) if (1..=max).contains(&n) => n,
        Some(n) => {
            return Err(CliError::input(format!(
                "--jobs {n}: allowed are 1 to {max} (runs in parallel; more than the study's \
                 runs are not started)"
            )))
        }
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let default_out = match args.name.as_str() {
        "shaping" => SHAPING_OUT,
        "convergence" => convergence::OUT,
        _ => STUDY_OUT,
    };
    let opts = runner::Options {
        out: args
            .out
            .clone()
            .unwrap_or_else(|| PathBuf::from(default_out)),
        quick: args.quick,
        jobs,
        quiet: args.quiet,
    };
    match args.name.as_str() {
        "shaping" => shaping::run(&opts),
        "convergence" => convergence::run(&opts),
        _ => thesis::run(&opts),
    }
}
