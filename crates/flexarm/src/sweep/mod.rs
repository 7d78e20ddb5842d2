//! `flexarm sweep`: run a scenario at every point of a grid of key values, in parallel,
//! into `DIR/results.csv` (one row per run) and `DIR/plots/` (one plot per metric).
//! Rerunning the same command resumes. See `docs/sweep.md`.
//!
//! The steps, in order; nothing is written before step 5, so bad input writes nothing:
//!
//! 1. parse `--jobs` and every `--vary` (`spec`) and check the grid (`grid`);
//! 2. load and hash the base scenario, then load and prepare every point;
//! 3. check the `--out` folder and its `sweep.json` (`identity`);
//! 4. open, lock and check an existing `results.csv` (`store`);
//! 5. create the folder, write `sweep.json`, the header or the repair of a cut line;
//! 6. run the points not yet present in parallel, appending each row (`execute`);
//! 7. rewrite `results.csv` sorted in grid order, draw the plots (`plots`), report.

mod columns;
mod csv;
mod execute;
mod grid;
mod identity;
pub mod memory;
mod plots;
mod spec;
mod store;

use std::collections::HashSet;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::error::CliError;
use grid::Grid;
use identity::{Identity, SWEEP_JSON};
use store::RESULTS;

/// Output folder of `flexarm sweep` without `--out`.
pub const SWEEP_OUT: &str = "flexarm-out/sweep";

/// Largest `--jobs` accepted.
pub const MAX_JOBS: usize = 1024;

/// Failed points named in the final message (the rest are counted).
const MAX_NAMED_FAILURES: usize = 10;

/// Arguments of `flexarm sweep`.
#[derive(clap::Args, Debug)]
pub struct SweepArgs {
    /// Scenario file (TOML); default: the built-in default scenario.
    pub scenario: Option<PathBuf>,
    /// A swept key and its values: a comma-separated list of TOML values (1,3,5 or rk,bdf)
    /// or an inclusive range START:STOP:STEP (repeatable; the first key varies slowest).
    #[arg(long = "vary", value_name = "KEY=SPEC")]
    pub vary: Vec<String>,
    /// Override one key for every run by its dotted path with a TOML value (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Runs in parallel (1 to 1024); default: the number of available cores.
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
    /// Sweep folder (results.csv, sweep.json, plots/); default: flexarm-out/sweep.
    /// An existing sweep folder is resumed.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print nothing but errors (no progress, no summary).
    #[arg(long)]
    pub quiet: bool,
}

/// `--jobs`, checked; default: the available cores.
pub fn jobs(arg: Option<usize>) -> Result<usize, CliError> {
    match arg {
        None => Ok(std::thread::available_parallelism().map_or(1, |n| n.get())),
        Some(n) if (1..=MAX_JOBS).contains(&n) => Ok(n),
        Some(n) => Err(CliError::input(format!(
            "--jobs {n}: allowed are 1 to {MAX_JOBS} (runs in parallel)"
        ))),
    }
}

/// Runs `flexarm sweep`.
pub fn run(args: &SweepArgs) -> Result<(), CliError> {
    let started = Instant::now();
    let jobs = jobs(args.jobs)?;
    let varies = args
        .vary
        .iter()
        .map(|v| spec::parse_vary(v))
        .collect::<Result<Vec<_>, _>>()
        .map_err(CliError::input)?;
    let grid = Grid::new(varies, &args.sets)?;
    let out = args.out.clone().unwrap_or_else(|| PathBuf::from(SWEEP_OUT));
    if out.as_os_str().is_empty() {
        return Err(CliError::input("--out \"\": must name a folder"));
    }
    let file = args.scenario.as_deref();
    let threads = jobs.min(grid.len());
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .thread_name(|i| format!("flexarm-sweep-{i}"))
        .build()
        .map_err(|e| CliError::failure(format!("cannot start {threads} worker threads: {e}")))?;
    let base = identity::base(file, &args.sets)?;
    let checked = (base.loaded.label.as_str(), base.error.as_deref());
    pool.install(|| grid::check_points(&grid, file, &args.sets, checked))?;
    let id = Identity::new(&base, &args.sets, &grid);
    identity::check_folder(&out, &id)?;
    let header = columns::header(&grid.keys());
    let existing = store::inspect(&out, &header)?;
    // Every check passed: from here on, files are written.
    let opened = store::open(&out, existing, &header, (SWEEP_JSON, &id.to_json()))?;
    let nk = grid.varies.len();
    let present: HashSet<Vec<String>> = opened.rows.iter().map(|r| r[..nk].to_vec()).collect();
    let pending: Vec<grid::Point> = (0..grid.len())
        .map(|i| grid.point(i, &args.sets))
        .filter(|p| !present.contains(&p.values))
        .collect();
    let skipped = grid.len() - pending.len();
    let ran = pending.len();
    let report = pool.install(|| execute::run_points(file, pending, &opened.results, args.quiet));
    if let Some(e) = report.write_error {
        return Err(CliError::failure(format!(
            "{e}; the sweep stopped after {} of {ran} runs (rerun the command to resume)",
            report.rows.len()
        )));
    }
    let mut rows = opened.rows;
    rows.extend(report.rows);
    grid.sort_rows(&mut rows);
    opened.results.rewrite(&header, &rows)?;
    drop(opened.results);
    let plotted = if base.loaded.scenario.outputs.plots {
        Some(pool.install(|| plots::write_plots(&out, &grid, &header, &rows))?)
    } else {
        None
    };
    let failed = failures(&grid, &rows);
    let counts = Counts {
        points: grid.len(),
        ran,
        skipped,
        failed_now: report.failed,
        repaired: opened.repaired_bytes,
        rows: rows.len(),
        plotted,
    };
    if !args.quiet {
        print!("{}", summary(&grid, &out, &counts, &failed, started));
    }
    if failed.is_empty() {
        return Ok(());
    }
    let mut msg = format!(
        "{} of {} runs in {} failed: ",
        failed.len(),
        rows.len(),
        out.join(RESULTS).display()
    );
    let named: Vec<&str> = failed
        .iter()
        .take(MAX_NAMED_FAILURES)
        .map(|(label, _)| label.as_str())
        .collect();
    msg += &named.join("; ");
    if failed.len() > MAX_NAMED_FAILURES {
        let _ = write!(msg, "; and {} more", failed.len() - MAX_NAMED_FAILURES);
    }
    Err(CliError::failure(msg))
}

/// The failed rows: their point label (`key = value, ...`) and reason.
fn failures(grid: &Grid, rows: &[Vec<String>]) -> Vec<(String, String)> {
    let nk = grid.varies.len();
    let names = columns::columns();
    let at = |n: &str| nk + names.iter().position(|c| c.name == n).unwrap_or(0);
    let (status, reason) = (at("status"), at("failure_reason"));
    rows.iter()
        .filter(|r| r[status] != "complete")
        .map(|r| (grid.label(&r[..nk]), r[reason].clone()))
        .collect()
}

/// Numbers for the final summary.
struct Counts {
    points: usize,
    ran: usize,
    skipped: usize,
    failed_now: usize,
    repaired: u64,
    rows: usize,
    plotted: Option<usize>,
}

/// The summary printed on stdout at the end.
fn summary(
    grid: &Grid,
    out: &Path,
    c: &Counts,
    failed: &[(String, String)],
    started: Instant,
) -> String {
    let sizes: Vec<String> = grid
        .varies
        .iter()
        .map(|v| format!("{} ({} values)", v.key, v.values.len()))
        .collect();
    let mut t = format!(
        "flexarm sweep: {} points over {}: {} run, {} skipped (already in {RESULTS}), \
         {} failed; wall time {:.2} s\n",
        c.points,
        sizes.join(" x "),
        c.ran,
        c.skipped,
        c.failed_now,
        started.elapsed().as_secs_f64()
    );
    if c.repaired > 0 {
        let _ = writeln!(
            t,
            "  discarded a cut last line of {RESULTS} ({} bytes) left by an interrupted run",
            c.repaired
        );
    }
    let _ = write!(
        t,
        "  results: {} ({} rows)",
        out.join(RESULTS).display(),
        c.rows
    );
    match c.plotted {
        Some(n) => {
            let _ = writeln!(
                t,
                ", plots: {} ({n} files)",
                out.join(plots::PLOTS).display()
            );
        }
        None => t += ", no plots (outputs.plots = false)\n",
    }
    if !failed.is_empty() {
        let _ = writeln!(t, "  {} failed runs in {RESULTS}:", failed.len());
        for (label, why) in failed.iter().take(MAX_NAMED_FAILURES) {
            let _ = writeln!(t, "    {label}: {why}");
        }
        if failed.len() > MAX_NAMED_FAILURES {
            let _ = writeln!(t, "    ... and {} more", failed.len() - MAX_NAMED_FAILURES);
        }
    }
    t
}
