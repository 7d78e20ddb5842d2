//! Sweeps held in memory, for front ends that keep the rows themselves (the Python
//! package): the grid, the checks, the scenarios and the columns of `flexarm sweep`, with
//! no folder.
//!
//! [`plan`] checks the grid and every point exactly as `flexarm sweep` does (bad input,
//! nothing run) and gives each point's resolved scenario text; [`run_text`] simulates one
//! such text into its `results.csv` row, wherever it runs (another thread, process or
//! machine with the same flexarm); [`run_all`] runs a plan in parallel and returns the rows
//! in grid order. Every point runs from its resolved text, so a row does not depend on
//! where it was computed; the text reproduces the run of the file and `--set`s bit for bit.

use rayon::prelude::*;
use toml::Value;

use super::columns;
use super::csv::line;
use super::execute::run_loaded;
use super::grid::{check_points_with, Grid};
use super::spec::parse_vary;
use crate::embed::source::{self, Source};
use crate::error::CliError;
use crate::run::prepare;

/// One point of a planned sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannedPoint {
    /// Canonical value of each swept key (the key cells of its row).
    pub values: Vec<String>,
    /// Its resolved scenario (what `flexarm run` writes as `scenario.toml`).
    pub text: String,
}

/// A checked sweep, ready to run.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// The `results.csv` header: the swept keys, then the fixed columns.
    pub header: Vec<String>,
    /// The points in grid order (the first key varies slowest).
    pub points: Vec<PlannedPoint>,
}

/// A pool of `jobs` threads (default: the available cores; 1 to [`super::MAX_JOBS`]).
fn pool(jobs: Option<usize>, points: usize) -> Result<rayon::ThreadPool, CliError> {
    let threads = super::jobs(jobs)?.min(points.max(1));
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .thread_name(|i| format!("flexarm-sweep-{i}"))
        .build()
        .map_err(|e| CliError::failure(format!("cannot start {threads} worker threads: {e}")))
}

/// Checks the sweep of `source` with `sets` over `grid` (each key with its values, the
/// first varying slowest) and resolves every point's scenario. The values are those a
/// `--vary KEY=V1,V2,...` would give, with the same messages for bad input.
pub fn plan(
    source: &Source,
    sets: &[String],
    grid: &[(String, Vec<Value>)],
    jobs: Option<usize>,
) -> Result<Plan, CliError> {
    let varies = grid
        .iter()
        .map(|(key, values)| {
            let texts: Vec<String> = values.iter().map(Value::to_string).collect();
            parse_vary(&format!("{key}={}", texts.join(",")))
        })
        .collect::<Result<Vec<_>, _>>()
        .map_err(CliError::input)?;
    let grid = Grid::new(varies, sets)?;
    let pool = pool(jobs, grid.len())?;
    let base = source::load(source, sets)?;
    let base_error = prepare(base.clone()).err().map(|e| e.message);
    let checked = (base.label.as_str(), base_error.as_deref());
    let load = |s: &[String]| source::load(source, s);
    pool.install(|| check_points_with(&grid, &load, sets, checked))?;
    let points = pool.install(|| {
        (0..grid.len())
            .into_par_iter()
            .map(|i| {
                let p = grid.point(i, sets);
                let text = prepare(source::load(source, &p.sets)?)?.text;
                Ok(PlannedPoint {
                    values: p.values,
                    text,
                })
            })
            .collect::<Result<Vec<_>, CliError>>()
    })?;
    Ok(Plan {
        header: columns::header(&grid.keys()),
        points,
    })
}

/// Simulates one point from its resolved scenario `text` into its `results.csv` row
/// (key cells `values` first). A failed or panicking run gives a `failed` row, as in
/// `flexarm sweep`.
pub fn run_text(text: &str, values: &[String]) -> Vec<String> {
    let src = Source::Text(text.to_string());
    run_loaded(|| source::load(&src, &[]), values).0
}

/// Runs every point of `plan` on `jobs` threads (default: the available cores) and
/// returns the rows in grid order.
pub fn run_all(plan: &Plan, jobs: Option<usize>) -> Result<Vec<Vec<String>>, CliError> {
    let pool = pool(jobs, plan.points.len())?;
    Ok(pool.install(|| {
        plan.points
            .par_iter()
            .map(|p| run_text(&p.text, &p.values))
            .collect()
    }))
}

/// `header` and `rows` as the text of a `results.csv`.
pub fn csv_text(header: &[String], rows: &[Vec<String>]) -> String {
    let mut s = line(header);
    for r in rows {
        s += &line(r);
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sets() -> Vec<String> {
        vec![
            "model.kind=rr".into(),
            "simulation.end_time=0.05".into(),
            "outputs.plots=false".into(),
        ]
    }

    #[test]
    fn planned_rows_match_rows_of_the_file_and_sets() {
        let grid = vec![(
            "payload.mass".to_string(),
            vec![Value::Integer(1), Value::Float(2.5)],
        )];
        let plan = plan(&Source::Default, &sets(), &grid, Some(2)).unwrap();
        assert_eq!(plan.header[0], "payload.mass");
        assert_eq!(plan.points.len(), 2);
        assert_eq!(plan.points[1].values, ["2.5"]);
        let rows = run_all(&plan, Some(2)).unwrap();
        let hash = plan
            .header
            .iter()
            .position(|c| c == "scenario_sha256")
            .unwrap();
        let status = plan.header.iter().position(|c| c == "status").unwrap();
        for (i, m) in ["1", "2.5"].iter().enumerate() {
            let mut s = sets();
            s.push(format!("payload.mass={m}"));
            let p = prepare(crate::scenario::load(None, &s).unwrap()).unwrap();
            assert_eq!(rows[i][hash], p.hash);
            assert_eq!(rows[i][status], "complete");
            assert_eq!(rows[i][0], *m);
        }
        let text = csv_text(&plan.header, &rows);
        assert_eq!(text.lines().count(), 3);
    }

    #[test]
    fn bad_values_are_named_as_the_command_line_names_them() {
        let grid = vec![("payload.mass".to_string(), vec![Value::Integer(-1)])];
        let e = plan(&Source::Default, &sets(), &grid, None).unwrap_err();
        assert_eq!(e.code, 2);
        assert!(
            e.message.contains("--vary payload.mass=-1"),
            "{}",
            e.message
        );
        let twice = vec![("payload.mass".to_string(), vec![Value::Integer(1); 2])];
        let e = plan(&Source::Default, &sets(), &twice, None).unwrap_err();
        assert!(e.message.contains("listed twice"), "{}", e.message);
        let e = plan(&Source::Default, &sets(), &[], None).unwrap_err();
        assert!(e.message.contains("at least one"), "{}", e.message);
        let e = plan(&Source::Default, &sets(), &grid, Some(0)).unwrap_err();
        assert!(e.message.contains("--jobs 0"), "{}", e.message);
    }
}
